#pragma once
// A mailbox that one pipeline claims at start-up to feed the core (its steering, its obstacle
// report): a second claimant is refused, and the core knows whether anyone feeds it at all.
#include <string>

#include "drivers/hal/mailbox.hpp"

namespace robot::app {

template <typename T>
class ClaimedMailbox {
 public:
  // Start-up only (before the loops run). Null if another pipeline holds it.
  hal::Mailbox<T>* claim(const char* pipeline) {
    if (!owner_.empty()) return nullptr;
    owner_ = pipeline;
    return &mailbox_;
  }
  bool claimed() const { return !owner_.empty(); }
  const std::string& owner() const { return owner_; }
  hal::Mailbox<T>& mailbox() { return mailbox_; }

 private:
  std::string owner_;
  hal::Mailbox<T> mailbox_;
};

}  // namespace robot::app
