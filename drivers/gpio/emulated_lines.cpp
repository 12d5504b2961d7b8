#include "drivers/gpio/emulated_lines.hpp"

namespace robot::drivers::gpio {

EmulatedLines::Line* EmulatedLines::find(const std::string& name) {
  for (Line& l : lines_)
    if (l.name == name) return &l;
  return nullptr;
}

void EmulatedLines::add_line(const std::string& name, bool level) {
  Line l;
  l.name = name;
  l.level = level;
  l.edges.reserve(1024);
  lines_.push_back(std::move(l));
}

void EmulatedLines::set_input(const std::string& name, bool level) {
  Line* l = find(name);
  if (!l || l->output || l->level == level) return;
  l->level = level;
  if (l->requested && l->edges.size() < l->edges.capacity()) l->edges.push_back(level);
}

bool EmulatedLines::output_level(const std::string& name) const {
  for (const Line& l : lines_)
    if (l.name == name) return l.level;
  return false;
}

hal::Status EmulatedLines::request_input(const char* name, int& handle) noexcept {
  Line* l = find(name);
  if (!l) return hal::Status::Unavailable;
  if (l->requested) return hal::Status::Fault;  // busy, as the kernel says EBUSY
  l->requested = true;
  l->output = false;
  handle = static_cast<int>(l - lines_.data());
  return hal::Status::Ok;
}

hal::Status EmulatedLines::request_output(const char* name, bool initial, int& handle) noexcept {
  Line* l = find(name);
  if (!l) return hal::Status::Unavailable;
  if (l->requested) return hal::Status::Fault;
  l->requested = true;
  l->output = true;
  l->level = initial;
  handle = static_cast<int>(l - lines_.data());
  return hal::Status::Ok;
}

hal::Status EmulatedLines::get(int handle, bool& level) noexcept {
  if (handle < 0 || static_cast<std::size_t>(handle) >= lines_.size() || !lines_[static_cast<std::size_t>(handle)].requested)
    return hal::Status::InvalidArgument;
  level = lines_[static_cast<std::size_t>(handle)].level;
  return hal::Status::Ok;
}

hal::Status EmulatedLines::set(int handle, bool level) noexcept {
  if (handle < 0 || static_cast<std::size_t>(handle) >= lines_.size()) return hal::Status::InvalidArgument;
  Line& l = lines_[static_cast<std::size_t>(handle)];
  if (!l.requested || !l.output) return hal::Status::InvalidArgument;
  l.level = level;
  return hal::Status::Ok;
}

hal::Status EmulatedLines::next_event(int handle, LineEvent& ev) noexcept {
  if (handle < 0 || static_cast<std::size_t>(handle) >= lines_.size()) return hal::Status::InvalidArgument;
  Line& l = lines_[static_cast<std::size_t>(handle)];
  if (l.next_edge >= l.edges.size()) {
    l.edges.clear();  // capacity kept: no allocation
    l.next_edge = 0;
    return hal::Status::NoData;
  }
  ev.rising = l.edges[l.next_edge++];
  return hal::Status::Ok;
}

void EmulatedLines::release_all() noexcept {
  for (Line& l : lines_) {
    l.requested = false;
    l.edges.clear();
    l.next_edge = 0;
  }
}

}  // namespace robot::drivers::gpio
