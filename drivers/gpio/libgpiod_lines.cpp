#include "drivers/gpio/libgpiod_lines.hpp"

#include <gpiod.h>

#include <ctime>

namespace robot::drivers::gpio {

namespace {
constexpr const char* kConsumer = "robotd";
}

gpiod_line* LibgpiodLines::line(int handle) const {
  return handle >= 0 && static_cast<std::size_t>(handle) < lines_.size() ? lines_[static_cast<std::size_t>(handle)] : nullptr;
}

hal::Status LibgpiodLines::keep(gpiod_line* l, int requested, int& handle) noexcept {
  if (requested != 0) {
    gpiod_line_close_chip(l);
    return hal::Status::Fault;  // busy (another consumer holds it) or not permitted
  }
  try {
    lines_.push_back(l);
  } catch (...) {
    gpiod_line_release(l);
    gpiod_line_close_chip(l);
    return hal::Status::Fault;
  }
  handle = static_cast<int>(lines_.size() - 1);
  return hal::Status::Ok;
}

hal::Status LibgpiodLines::request_input(const char* name, int& handle) noexcept {
  gpiod_line* l = gpiod_line_find(name);
  if (!l) return hal::Status::Unavailable;
  return keep(l, gpiod_line_request_both_edges_events(l, kConsumer), handle);
}

hal::Status LibgpiodLines::request_output(const char* name, bool initial, int& handle) noexcept {
  gpiod_line* l = gpiod_line_find(name);
  if (!l) return hal::Status::Unavailable;
  return keep(l, gpiod_line_request_output(l, kConsumer, initial ? 1 : 0), handle);
}

hal::Status LibgpiodLines::get(int handle, bool& level) noexcept {
  gpiod_line* l = line(handle);
  if (!l) return hal::Status::InvalidArgument;
  const int v = gpiod_line_get_value(l);
  if (v < 0) return hal::Status::Fault;
  level = v != 0;
  return hal::Status::Ok;
}

hal::Status LibgpiodLines::set(int handle, bool level) noexcept {
  gpiod_line* l = line(handle);
  if (!l) return hal::Status::InvalidArgument;
  return gpiod_line_set_value(l, level ? 1 : 0) == 0 ? hal::Status::Ok : hal::Status::Fault;
}

hal::Status LibgpiodLines::next_event(int handle, LineEvent& ev) noexcept {
  gpiod_line* l = line(handle);
  if (!l) return hal::Status::InvalidArgument;
  const timespec zero{0, 0};  // poll, never wait
  const int r = gpiod_line_event_wait(l, &zero);
  if (r == 0) return hal::Status::NoData;
  if (r < 0) return hal::Status::Fault;
  gpiod_line_event e{};
  if (gpiod_line_event_read(l, &e) != 0) return hal::Status::Fault;
  ev.rising = e.event_type == GPIOD_LINE_EVENT_RISING_EDGE;
  return hal::Status::Ok;
}

void LibgpiodLines::release_all() noexcept {
  for (gpiod_line* l : lines_) {
    gpiod_line_release(l);
    gpiod_line_close_chip(l);
  }
  lines_.clear();
}

}  // namespace robot::drivers::gpio
