#include "drivers/canopen/wheel_drives.hpp"

#include <cmath>
#include <cstring>

namespace robot::drivers::canopen {

namespace {
constexpr double kTwoPi = 6.283185307179586;
// Start-up writes per drive: (index, sub, value, size); `plus_node` adds the node ID (COB-IDs).
// PDO mapping follows CiA 301: invalidate the PDO (COB-ID bit 31), clear the mapping count, write
// the entries, set the count, validate the PDO again.
struct SdoWrite {
  std::uint16_t index;
  std::uint8_t sub;
  std::uint32_t value;
  std::uint8_t size;
  bool plus_node = false;
};
constexpr std::uint32_t kPdoInvalid = 0x80000000u;
constexpr SdoWrite kStartup[] = {
    {0x6060, 0, 3, 1},    // modes of operation: profile velocity
    {0x1017, 0, 100, 2},  // heartbeat producer time: 100 ms
    // RPDO1: controlword (0x6040, 16 bit) + target velocity (0x60FF, 32 bit), acted on at once.
    {0x1400, 1, kPdoInvalid | 0x200, 4, true},
    {0x1600, 0, 0, 1},
    {0x1600, 1, 0x60400010, 4},
    {0x1600, 2, 0x60FF0020, 4},
    {0x1600, 0, 2, 1},
    {0x1400, 2, 0xFF, 1},
    {0x1400, 1, 0x200, 4, true},
    // TPDO1: statusword + position actual (0x6064), sent on every SYNC.
    {0x1800, 1, kPdoInvalid | 0x180, 4, true},
    {0x1A00, 0, 0, 1},
    {0x1A00, 1, 0x60410010, 4},
    {0x1A00, 2, 0x60640020, 4},
    {0x1A00, 0, 2, 1},
    {0x1800, 2, 1, 1},
    {0x1800, 1, 0x180, 4, true},
    // TPDO2: velocity actual (0x606C), sent on every SYNC.
    {0x1801, 1, kPdoInvalid | 0x280, 4, true},
    {0x1A01, 0, 0, 1},
    {0x1A01, 1, 0x606C0020, 4},
    {0x1A01, 0, 1, 1},
    {0x1801, 2, 1, 1},
    {0x1801, 1, 0x280, 4, true},
};
constexpr int kStartupSteps = sizeof kStartup / sizeof kStartup[0];
}  // namespace

WheelDrives::WheelDrives(const WheelDriveParams& p, socketcan::CanSocket& bus, const hal::Clock& clock)
    : p_(p), bus_(bus), clock_(clock), sdo_left_(bus, p.left_node), sdo_right_(bus, p.right_node) {
  drives_[0].node = p.left_node;
  drives_[0].sign = p.left_sign;
  drives_[1].node = p.right_node;
  drives_[1].sign = p.right_sign;
}

hal::Status WheelDrives::configure() noexcept {
  if (p_.left_node == 0 || p_.right_node == 0 || p_.left_node > 127 || p_.right_node > 127 || p_.left_node == p_.right_node ||
      p_.counts_per_motor_rev <= 0 || p_.gear_ratio <= 0)
    return hal::Status::InvalidArgument;
  const std::uint32_t ids[] = {0x180u + p_.left_node, 0x180u + p_.right_node, 0x280u + p_.left_node, 0x280u + p_.right_node,
                               0x700u + p_.left_node, 0x700u + p_.right_node, 0x080u + p_.left_node, 0x080u + p_.right_node,
                               0x580u + p_.left_node, 0x580u + p_.right_node};
  bus_.set_filters(ids);
  bus_.enable_error_frames();
  return configured();
}

void WheelDrives::on_activate() noexcept {
  const hal::timestamp_ns now = clock_.now();
  for (Drive& d : drives_) {
    d.last_heartbeat = now;
    d.missed = 0;
  }
  phase_ = Phase::Configuring;
  config_step_ = 0;
  retry_at_ = 0;
  sdo_left_.reset();
  sdo_right_.reset();
  fault_ = false;
  socketcan::CanFrame nmt;  // pre-operational for SDO set-up
  nmt.id = 0x000;
  nmt.dlc = 2;
  nmt.data[0] = 0x80;
  bus_.write(nmt);
  configure_step(now);
}

void WheelDrives::on_deactivate() noexcept {
  for (const Drive& d : drives_) send_rpdo(d, controlword::kQuickStop, 0);
  socketcan::CanFrame nmt;
  nmt.id = 0x000;
  nmt.dlc = 2;
  nmt.data[0] = 0x02;  // stop
  bus_.write(nmt);
}

void WheelDrives::configure_step(hal::timestamp_ns now) noexcept {
  // One SDO write per drive at a time; both drives in step.
  if (now < retry_at_) return;
  for (SdoClient* c : {&sdo_left_, &sdo_right_}) {
    c->poll(now);
    if (c->state() == SdoClient::State::Aborted || c->state() == SdoClient::State::TimedOut || c->state() == SdoClient::State::Failed) {
      // A refused or unanswered set-up write: count it, keep the abort code, start over in a second.
      counters_.increment(Counter::SdoErrors);
      if (c->state() == SdoClient::State::Aborted) sdo_abort_ = c->abort_code();
      latch(Counter::SdoErrors);
      c->reset();
      config_step_ = 0;
      retry_at_ = now + hal::kNsPerS;
      return;
    }
  }
  if (sdo_left_.busy() || sdo_right_.busy()) return;
  if (config_step_ >= kStartupSteps) {
    socketcan::CanFrame nmt;  // operational: PDOs flow
    nmt.id = 0x000;
    nmt.dlc = 2;
    nmt.data[0] = 0x01;
    bus_.write(nmt);
    phase_ = Phase::Running;
    return;
  }
  const SdoWrite& w = kStartup[config_step_++];
  sdo_left_.write(w.index, w.sub, w.value + (w.plus_node ? p_.left_node : 0u), w.size, now);
  sdo_right_.write(w.index, w.sub, w.value + (w.plus_node ? p_.right_node : 0u), w.size, now);
}

std::int32_t WheelDrives::to_counts_per_s(double wheel_radps, int sign) const noexcept {
  const double c = sign * wheel_radps / kTwoPi * p_.gear_ratio * p_.counts_per_motor_rev;
  return static_cast<std::int32_t>(std::lround(std::isfinite(c) ? c : 0.0));
}

void WheelDrives::send_rpdo(const Drive& d, std::uint16_t cw, std::int32_t velocity) noexcept {
  socketcan::CanFrame f;
  f.id = 0x200u + d.node;
  f.dlc = 6;
  std::memcpy(f.data, &cw, 2);
  std::memcpy(f.data + 2, &velocity, 4);
  if (bus_.write(f) == hal::Status::Unavailable) latch(Counter::BusOff);
}

void WheelDrives::latch(Counter why) noexcept {
  // Counted once per latch, by the cause that tripped it; later causes add nothing while latched.
  if (fault_) return;
  fault_ = true;
  counters_.increment(Counter::Faults);
  if (why != Counter::Faults && why != Counter::SdoErrors && why != Counter::Emcy) counters_.increment(why);
}

bool WheelDrives::enabled() const {
  return decode_statusword(drives_[0].statusword) == DriveState::OperationEnabled &&
         decode_statusword(drives_[1].statusword) == DriveState::OperationEnabled;
}

hal::Status WheelDrives::write(const hal::BaseCommand& cmd) noexcept {
  if (!active()) return hal::Status::NotConfigured;
  const hal::timestamp_ns now = clock_.now();
  if (phase_ == Phase::Configuring) {
    configure_step(now);
    return hal::Status::Ok;
  }
  want_enable_ = cmd.enable && !fault_;
  for (int i = 0; i < 2; ++i) {
    Drive& d = drives_[i];
    const DriveState s = decode_statusword(d.statusword);
    if (fault_) {
      send_rpdo(d, controlword::kQuickStop, 0);
      continue;
    }
    const std::uint16_t cw = d.psm.next(s, PowerStateMachine::Target::Enabled);
    const std::int32_t v = want_enable_ && s == DriveState::OperationEnabled ? to_counts_per_s(cmd.wheel_rate_radps[i], d.sign) : 0;
    send_rpdo(d, cw, v);
  }
  socketcan::CanFrame sync;
  sync.id = 0x080;
  sync.dlc = 0;
  if (bus_.write(sync) == hal::Status::Ok) counters_.increment(Counter::SyncSent);
  for (Drive& d : drives_) {  // a drive that answered no SYNC for N cycles is lost
    if (!d.tpdo_seen && ++d.missed > p_.tpdo_missed_limit) {
      counters_.increment(Counter::TpdoMissed);
      latch(Counter::Faults);
    }
    d.tpdo_seen = false;
  }
  return hal::Status::Ok;
}

hal::Status WheelDrives::read(hal::WheelState& out) noexcept {
  if (!active()) return hal::Status::NotConfigured;
  const hal::timestamp_ns now = clock_.now();
  socketcan::CanFrame f;
  bool fresh = false;
  hal::Status s;
  while ((s = bus_.read(f)) == hal::Status::Ok) {
    if (sdo_left_.on_frame(f) || sdo_right_.on_frame(f)) continue;
    for (Drive& d : drives_) {
      if (f.id == 0x180u + d.node && f.dlc >= 6) {
        std::memcpy(&d.statusword, f.data, 2);
        std::int32_t pos;
        std::memcpy(&pos, f.data + 2, 4);
        // Wrap-safe: the difference of two int32 readings, taken modulo 2^32.
        if (d.have_position) d.unwrapped += static_cast<std::int32_t>(static_cast<std::uint32_t>(pos) - static_cast<std::uint32_t>(d.raw_position));
        d.raw_position = pos;
        d.have_position = true;
        d.tpdo_seen = true;
        d.missed = 0;
        fresh = true;
        if (decode_statusword(d.statusword) == DriveState::Fault) latch(Counter::Faults);
      } else if (f.id == 0x280u + d.node && f.dlc >= 4) {
        std::memcpy(&d.velocity, f.data, 4);
      } else if (f.id == 0x700u + d.node) {
        d.last_heartbeat = now;
      } else if (f.id == 0x080u + d.node && f.dlc >= 2) {
        emcy_code_ = static_cast<std::uint16_t>(f.data[0] | (f.data[1] << 8));
        if (emcy_code_ != 0) {  // 0x0000 is "error reset / no error"
          counters_.increment(Counter::Emcy);
          latch(Counter::Emcy);
        }
      }
    }
  }
  if (s == hal::Status::Unavailable || bus_.bus_state() == socketcan::BusState::BusOff) latch(Counter::BusOff);
  for (const Drive& d : drives_)
    if (now - d.last_heartbeat > hal::from_seconds(p_.heartbeat_timeout_s)) latch(Counter::HeartbeatTimeouts);
  if (!fresh) return hal::Status::NoData;
  out.timestamp_ns = now;
  out.sequence = ++seq_;
  out.device_id = p_.device_id;
  const double rad_per_count = kTwoPi / (p_.counts_per_motor_rev * p_.gear_ratio);
  for (int i = 0; i < 2; ++i) {
    out.position_rad[i] = static_cast<double>(drives_[i].unwrapped) * rad_per_count * drives_[i].sign;
    out.velocity_radps[i] = static_cast<double>(drives_[i].velocity) * rad_per_count * drives_[i].sign;
  }
  out.fault = fault_;
  return hal::Status::Ok;
}

bool WheelDrives::request_recovery() noexcept {
  if (!fault_) return true;
  const hal::timestamp_ns now = clock_.now();
  for (const Drive& d : drives_)
    if (now - d.last_heartbeat > hal::from_seconds(p_.heartbeat_timeout_s)) return false;  // still lost
  if (bus_.bus_state() == socketcan::BusState::BusOff) return false;
  fault_ = false;
  for (Drive& d : drives_) d.missed = 0;
  counters_.increment(Counter::Recoveries);
  return true;
}

}  // namespace robot::drivers::canopen
