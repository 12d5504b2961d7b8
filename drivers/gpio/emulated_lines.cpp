#include "drivers/gpio/emulated_lines.hpp"

namespace robot::drivers::gpio {

EmulatedLines::Line* EmulatedLines::find(const std::string& name) {
  for (Line& l : lines_)
    if (l.name == name) return &l;
  return nullptr;
}

const EmulatedLines::Line* EmulatedLines::find(const std::string& name) const {
  for (const Line& l : lines_)
    if (l.name == name) return &l;
  return nullptr;
}

EmulatedLines::Line* EmulatedLines::at(int handle) {
  if (handle < 0 || static_cast<std::size_t>(handle) >= lines_.size()) return nullptr;
  return &lines_[static_cast<std::size_t>(handle)];
}

int EmulatedLines::index_of(const Line& l) const {
  for (std::size_t i = 0; i < lines_.size(); ++i)
    if (&lines_[i] == &l) return static_cast<int>(i);
  return -1;
}

void EmulatedLines::add_line(const std::string& name, bool level) {
  Line& l = lines_.emplace_back();
  l.name = name;
  l.level.store(level);
}

void EmulatedLines::set_input(const std::string& name, bool level) {
  Line* l = find(name);
  if (!l || l->output.load(std::memory_order_acquire)) return;
  if (l->level.exchange(level, std::memory_order_acq_rel) == level) return;
  if (l->requested.load(std::memory_order_acquire)) l->edges.try_push(level);  // a full queue drops, as the kernel's does
}

bool EmulatedLines::output_level(const std::string& name) const {
  const Line* l = find(name);
  return l && l->level.load(std::memory_order_acquire);
}

hal::Status EmulatedLines::request_input(const char* name, int& handle) noexcept {
  Line* l = find(name);
  if (!l) return hal::Status::Unavailable;
  if (l->requested.load()) return hal::Status::Fault;  // busy, as the kernel says EBUSY
  l->output.store(false);
  l->requested.store(true, std::memory_order_release);
  handle = index_of(*l);
  return hal::Status::Ok;
}

hal::Status EmulatedLines::request_output(const char* name, bool initial, int& handle) noexcept {
  Line* l = find(name);
  if (!l) return hal::Status::Unavailable;
  if (l->requested.load()) return hal::Status::Fault;
  l->output.store(true);
  l->level.store(initial);
  l->requested.store(true, std::memory_order_release);
  handle = index_of(*l);
  return hal::Status::Ok;
}

hal::Status EmulatedLines::get(int handle, bool& level) noexcept {
  Line* l = at(handle);
  if (!l || !l->requested.load(std::memory_order_acquire)) return hal::Status::InvalidArgument;
  level = l->level.load(std::memory_order_acquire);
  return hal::Status::Ok;
}

hal::Status EmulatedLines::set(int handle, bool level) noexcept {
  Line* l = at(handle);
  if (!l || !l->requested.load() || !l->output.load()) return hal::Status::InvalidArgument;
  l->level.store(level, std::memory_order_release);
  return hal::Status::Ok;
}

hal::Status EmulatedLines::next_event(int handle, LineEvent& ev) noexcept {
  Line* l = at(handle);
  if (!l) return hal::Status::InvalidArgument;
  bool rising = false;
  if (!l->edges.try_pop(rising)) return hal::Status::NoData;
  ev.rising = rising;
  return hal::Status::Ok;
}

void EmulatedLines::release_all() noexcept {
  for (Line& l : lines_) {
    l.requested.store(false);
    bool b;
    while (l.edges.try_pop(b)) {
    }
  }
}

}  // namespace robot::drivers::gpio
