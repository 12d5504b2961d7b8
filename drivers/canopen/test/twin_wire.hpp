#pragma once
// The drive twin on a socketpair, driven with raw struct can_frame records typed in by the test
// (not by our master's encoders), on a simulated clock: what a third-party master would send.
#include <gtest/gtest.h>
#include <linux/can.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstring>
#include <initializer_list>
#include <memory>
#include <optional>
#include <vector>

#include "hal_sim/twins/cia402_drive_twin.hpp"

namespace robot::test {

struct TwinWire {
  int fd = -1;
  std::unique_ptr<sim::Cia402DriveTwin> twin;
  hal::timestamp_ns now = 1'000'000'000;
  std::vector<can_frame> got;  // what the twins sent since the last clear()

  explicit TwinWire(std::vector<std::uint8_t> nodes = {1}) {
    int fds[2];
    EXPECT_EQ(socketpair(AF_UNIX, SOCK_SEQPACKET, 0, fds), 0);
    fd = fds[0];
    twin = std::make_unique<sim::Cia402DriveTwin>(fds[1], nodes);
    step(1);
  }
  ~TwinWire() { ::close(fd); }

  void send(std::uint32_t id, std::initializer_list<std::uint8_t> d, std::uint8_t dlc = 0xFF) {
    can_frame f{};
    f.can_id = id;
    f.can_dlc = dlc == 0xFF ? static_cast<std::uint8_t>(d.size()) : dlc;
    std::copy(d.begin(), d.end(), f.data);
    ASSERT_EQ(::send(fd, &f, sizeof f, 0), static_cast<ssize_t>(sizeof f));
  }
  void step(int ms = 10) {
    now += ms * hal::kNsPerMs;
    twin->step(now);
    can_frame f{};
    while (::recv(fd, &f, sizeof f, MSG_DONTWAIT) == static_cast<ssize_t>(sizeof f)) got.push_back(f);
  }
  void clear() { got.clear(); }
  std::vector<can_frame> frames(std::uint32_t id) const {
    std::vector<can_frame> out;
    for (const can_frame& f : got)
      if (f.can_id == id) out.push_back(f);
    return out;
  }
  void nmt(std::uint8_t command, std::uint8_t node) {
    send(0x000, {command, node});
    step(1);
  }
  void sync() {
    send(0x080, {});
    step(1);
  }
  // One SDO request (8 bytes unless dlc says otherwise) and the answer, if any.
  std::optional<can_frame> sdo(std::uint8_t node, std::initializer_list<std::uint8_t> d, std::uint8_t dlc = 8) {
    clear();
    can_frame f{};
    f.can_id = 0x600u + node;
    f.can_dlc = dlc;
    std::copy(d.begin(), d.end(), f.data);
    EXPECT_EQ(::send(fd, &f, sizeof f, 0), static_cast<ssize_t>(sizeof f));
    step(1);
    const auto r = frames(0x580u + node);
    if (r.empty()) return std::nullopt;
    return r.front();
  }
  static std::uint32_t u32(const can_frame& f, int at = 4) {
    std::uint32_t v;
    std::memcpy(&v, f.data + at, 4);
    return v;
  }
  // Expedited upload: 0 and the value, or the abort code; ~0u when nothing answered.
  std::uint32_t read(std::uint8_t node, std::uint16_t index, std::uint8_t sub, std::uint32_t* value = nullptr) {
    const auto r = sdo(node, {0x40, static_cast<std::uint8_t>(index), static_cast<std::uint8_t>(index >> 8), sub});
    if (!r) return ~0u;
    if (r->data[0] == 0x80) return u32(*r);
    if (value) *value = u32(*r);
    return 0;
  }
  // Expedited download with the size indicated: 0, the abort code, or ~0u when nothing answered.
  std::uint32_t write(std::uint8_t node, std::uint16_t index, std::uint8_t sub, std::uint32_t v, std::uint8_t size) {
    const auto cmd = static_cast<std::uint8_t>(0x23 | (4 - size) << 2);
    const auto r = sdo(node, {cmd, static_cast<std::uint8_t>(index), static_cast<std::uint8_t>(index >> 8), sub,
                              static_cast<std::uint8_t>(v), static_cast<std::uint8_t>(v >> 8), static_cast<std::uint8_t>(v >> 16),
                              static_cast<std::uint8_t>(v >> 24)});
    if (!r) return ~0u;
    if (r->data[0] == 0x80) return u32(*r);
    EXPECT_EQ(r->data[0], 0x60);
    return 0;
  }
  std::uint16_t statusword(std::uint8_t node) {
    std::uint32_t v = 0;
    EXPECT_EQ(read(node, 0x6041, 0, &v), 0u);
    return static_cast<std::uint16_t>(v);
  }
};

}  // namespace robot::test
