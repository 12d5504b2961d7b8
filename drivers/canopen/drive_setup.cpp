#include "drivers/canopen/drive_setup.hpp"

#include <cmath>
#include <cstdio>

namespace robot::drivers::canopen {

namespace {
constexpr double kTwoPi = 6.283185307179586;
constexpr std::uint32_t kPdoInvalid = 0x80000000u, kNoRtr = 0x40000000u;
constexpr std::uint8_t kProfileVelocity = 3;
constexpr std::uint16_t kQuickStopOnCommunicationLoss = 3;  // 0x6007: 1 fault, 2 disable voltage, 3 quick stop
// 0x605A: stop on the quick-stop ramp and stay in quick stop active. A drive that stopped itself
// (its master died) must still say so when robotd comes back, not fall to switch on disabled
// as the usual factory setting (2) makes it.
constexpr std::uint16_t kStayInQuickStop = 6;

std::uint16_t to_ms(double s) {
  const double ms = std::lround(s * 1000.0);
  return static_cast<std::uint16_t>(ms < 1 ? 1 : (ms > 65535 ? 65535 : ms));
}

std::uint32_t to_counts_per_s2(const WheelDriveParams& p, double wheel_radps2) {
  const double c = std::fabs(wheel_radps2) / kTwoPi * p.gear_ratio * p.counts_per_motor_rev;
  return std::isfinite(c) && c < 4e9 ? static_cast<std::uint32_t>(std::lround(c)) : 0xFFFFFFFFu;
}
}  // namespace

DriveSetup::DriveSetup(const WheelDriveParams& p, SdoClient& left, SdoClient& right)
    : mode_timeout_s_(p.mode_switch_timeout_s), vendor_id_(p.vendor_id), product_code_(p.product_code),
      drives_{{&left, p.left_node, "left"}, {&right, p.right_node, "right"}} {
  build(p);
}

void DriveSetup::build(const WheelDriveParams& p) noexcept {
  using K = Kind;
  int n = 0;
  auto add = [&](Step s) {
    if (n < static_cast<int>(sizeof steps_ / sizeof steps_[0])) steps_[n++] = s;
  };
  add({K::Identity, 0x1018, 1, 0, 4, false});  // vendor ID
  add({K::Identity, 0x1018, 2, 0, 4, false});  // product code
  add({K::Write, 0x6060, 0, kProfileVelocity, 1, false});
  add({K::Verify, 0x6061, 0, kProfileVelocity, 1, false});  // a drive may take a while, or refuse silently
  add({K::Write, 0x1017, 0, 100, 2, false});  // heartbeat producer time: 100 ms
  // Fail-safe: consume robotd's heartbeat; on its loss (or a missed RPDO deadline) quick stop.
  add({K::Write, 0x1016, 1, static_cast<std::uint32_t>(p.master_node) << 16 | to_ms(p.master_heartbeat_timeout_s), 4, false});
  add({K::Write, 0x6007, 0, kQuickStopOnCommunicationLoss, 2, false});
  add({K::Write, 0x605A, 0, kStayInQuickStop, 2, false});
  add({K::Write, 0x6083, 0, to_counts_per_s2(p, p.profile_accel_radps2), 4, false});
  add({K::Write, 0x6085, 0, to_counts_per_s2(p, p.quick_stop_decel_radps2), 4, false});
  // PDOs robotd does not use go off: an RPDO someone else's frames could reach, TPDOs that load
  // the bus every SYNC.
  for (std::uint16_t index : {0x1401, 0x1402, 0x1403, 0x1802, 0x1803}) {
    add({K::ReadFlags, index, 1, 0, 4, false});
    add({K::Disable, index, 1, 0, 4, false});
  }
  // PDO mapping follows CiA 301: invalidate the PDO (COB-ID bit 31), clear the mapping count,
  // write the entries, set the count, validate the PDO again.
  struct Map {
    std::uint16_t comm;
    std::uint32_t cob_base;
    std::uint8_t transmission;
    std::uint32_t entries[2];
    std::uint8_t count;
  };
  const Map maps[] = {
      // RPDO1: controlword + target velocity, acted on at once, with a reception deadline.
      {0x1400, 0x200, 0xFF, {0x60400010, 0x60FF0020}, 2},
      // TPDO1: statusword + position actual; TPDO2: velocity actual; both on every SYNC.
      {0x1800, 0x180, 1, {0x60410010, 0x60640020}, 2},
      {0x1801, 0x280, 1, {0x606C0020, 0}, 1},
  };
  for (const Map& m : maps) {
    const auto mapping = static_cast<std::uint16_t>(m.comm + 0x200);
    add({K::ReadFlags, m.comm, 1, 0, 4, false});
    add({K::Write, m.comm, 1, kPdoInvalid | m.cob_base, 4, true});
    add({K::Write, mapping, 0, 0, 1, false});
    for (std::uint8_t i = 0; i < m.count; ++i) add({K::Write, mapping, static_cast<std::uint8_t>(i + 1), m.entries[i], 4, false});
    add({K::Write, mapping, 0, m.count, 1, false});
    add({K::Write, m.comm, 2, m.transmission, 1, false});
    if (m.comm == 0x1400) add({K::Write, m.comm, 5, to_ms(p.rpdo_timeout_s), 2, false});
    add({K::Write, m.comm, 1, m.cob_base, 4, true});
  }
  count_ = n;
}

void DriveSetup::start() noexcept {
  at_ = 0;
  in_flight_ = false;
  verify_until_ = -1;
  for (PerDrive& d : drives_) {
    d.sdo->reset();
    d.sent = false;
  }
}

bool DriveSetup::issue(PerDrive& d, const Step& s, hal::timestamp_ns now) noexcept {
  switch (s.kind) {
    case Kind::Write: {
      const std::uint32_t v = s.cob_id ? (s.value + d.node) | (d.flags & kNoRtr) : s.value;
      d.sdo->write(s.index, s.sub, v, s.size, now);
      return true;
    }
    case Kind::Disable:
      if (d.flags & kPdoInvalid) return false;  // off already
      d.sdo->write(s.index, s.sub, d.flags | kPdoInvalid, 4, now);
      return true;
    case Kind::Identity:
    case Kind::ReadFlags:
    case Kind::Verify:
      d.sdo->read(s.index, s.sub, now);
      return true;
  }
  return false;
}

DriveSetup::Result DriveSetup::finish(PerDrive& d, const Step& s) noexcept {
  const std::uint32_t v = d.sdo->value();
  switch (s.kind) {
    case Kind::Identity:
      if (s.sub == 1) {
        d.vendor = v;
        return Result::Busy;
      }
      d.product = v;
      if (d.vendor == vendor_id_ && d.product == product_code_) return Result::Busy;
      std::snprintf(refusal_, sizeof refusal_,
                    "CAN node %u (%s drive) is not the drive the robot file names: its identity (0x1018) is vendor_id 0x%08x "
                    "product_code 0x%08x, the robot file expects vendor_id 0x%08x product_code 0x%08x (canopen.vendor_id, "
                    "canopen.product_code)",
                    d.node, d.name, d.vendor, d.product, vendor_id_, product_code_);
      return Result::WrongDevice;
    case Kind::ReadFlags: d.flags = v; return Result::Busy;
    case Kind::Verify: return v == s.value ? Result::Busy : Result::ModeNotTaken;
    default: return Result::Busy;
  }
}

DriveSetup::Result DriveSetup::step(hal::timestamp_ns now) noexcept {
  for (PerDrive& d : drives_) {
    d.sdo->poll(now);
    const SdoClient::State st = d.sdo->state();
    if (st == SdoClient::State::Aborted || st == SdoClient::State::TimedOut || st == SdoClient::State::Failed) {
      abort_ = st == SdoClient::State::Aborted ? d.sdo->abort_code() : 0;
      start();
      return Result::SdoFailed;
    }
  }
  if (drives_[0].sdo->busy() || drives_[1].sdo->busy()) return Result::Busy;
  if (in_flight_) {
    in_flight_ = false;
    const Step& s = steps_[at_];
    bool again = false;
    for (PerDrive& d : drives_) {
      if (!d.sent) continue;
      const Result r = finish(d, s);
      if (r == Result::WrongDevice) {
        start();
        return r;
      }
      again = again || r == Result::ModeNotTaken;
    }
    if (again) {
      // Read the mode back again until it shows or its time is up.
      if (verify_until_ < 0) verify_until_ = now + hal::from_seconds(mode_timeout_s_);
      if (now >= verify_until_) {
        start();
        return Result::ModeNotTaken;
      }
    } else {
      if (s.kind == Kind::Verify) verify_until_ = -1;
      ++at_;
    }
  }
  if (at_ >= count_) return Result::Done;
  for (PerDrive& d : drives_) d.sent = issue(d, steps_[at_], now);
  in_flight_ = true;
  return Result::Busy;
}

}  // namespace robot::drivers::canopen
