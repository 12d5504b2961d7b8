#include "drivers/canopen/wheel_drives.hpp"

#include <time.h>

#include <cmath>
#include <cstring>

namespace robot::drivers::canopen {

namespace {
constexpr double kTwoPi = 6.283185307179586;
constexpr std::uint8_t kNmtStart = 0x01, kNmtStop = 0x02, kNmtPreOperational = 0x80;
constexpr std::uint8_t kStateBootUp = 0x00, kStateOperational = 0x05, kStatePreOperational = 0x7F;
}  // namespace

WheelDrives::WheelDrives(const WheelDriveParams& p, socketcan::CanSocket& bus, const hal::Clock& clock)
    : p_(p), bus_(bus), clock_(clock), sdo_left_(bus, p.left_node), sdo_right_(bus, p.right_node),
      setup_(p, sdo_left_, sdo_right_) {
  drives_[0].node = p.left_node;
  drives_[0].sign = p.left_sign;
  drives_[1].node = p.right_node;
  drives_[1].sign = p.right_sign;
}

hal::Status WheelDrives::configure() noexcept {
  if (p_.left_node == 0 || p_.right_node == 0 || p_.left_node > 127 || p_.right_node > 127 || p_.left_node == p_.right_node ||
      p_.master_node == 0 || p_.master_node > 127 || p_.master_node == p_.left_node || p_.master_node == p_.right_node ||
      p_.counts_per_motor_rev <= 0 || p_.gear_ratio <= 0 || !(p_.master_heartbeat_period_s > 0) ||
      // The drives must hear at least two of our heartbeats within their consumer time.
      p_.master_heartbeat_timeout_s < 2 * p_.master_heartbeat_period_s)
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
  fault_ = false;
  resetup_pending_ = false;
  next_heartbeat_ = now;
  for (Drive& d : drives_) d.have_position = false;
  begin_setup(now);
}

void WheelDrives::begin_setup(hal::timestamp_ns now) noexcept {
  for (Drive& d : drives_) {
    d.last_heartbeat = now;
    d.missed = 0;
    d.psm = PowerStateMachine{};
    d.first_status = true;
  }
  phase_ = Phase::Configuring;
  retry_at_ = 0;
  setup_.start();
  send_nmt(kNmtPreOperational);  // SDO set-up; PDOs stop
  await_state(Await::PreOperational, now);
  send_heartbeat(now);
  configure_step(now);
}

void WheelDrives::await_state(Await what, hal::timestamp_ns now) noexcept {
  // A node takes its time over an NMT command (and a stopped node answers no SDO): go on when its
  // heartbeat shows the new state, or after a heartbeat timeout (a drive whose heartbeat is off
  // by default, or one not booted yet, whose SDO timeouts then say so).
  await_ = what;
  await_until_ = now + hal::from_seconds(p_.heartbeat_timeout_s);
  for (Drive& d : drives_) d.reported = false;
}

void WheelDrives::enter_running(hal::timestamp_ns now) noexcept {
  phase_ = Phase::Running;
  for (Drive& d : drives_) {
    d.last_heartbeat = now;
    d.nmt_state = kStateOperational;  // until the drive's own heartbeat says otherwise
    d.missed = 0;
    d.tpdo_seen = true;
  }
}

void WheelDrives::on_deactivate() noexcept {
  // A controlled stop: quick stop (the drives brake), and once both stand still (or after half a
  // second), disable voltage. The drives are then left switched off, never in quick stop: a drive
  // that robotd finds in quick stop or fault at its next start stopped by itself (robotd died) and
  // waits for the operator. Not real time: this runs once, after the loops have stopped.
  for (int i = 0; i < 50; ++i) {
    for (const Drive& d : drives_) send_rpdo(d, controlword::kQuickStop, 0);
    socketcan::CanFrame sync;
    sync.id = 0x080;
    bus_.write(sync);
    send_heartbeat(clock_.now());
    const timespec ts{0, 10'000'000};
    nanosleep(&ts, nullptr);
    socketcan::CanFrame f;
    while (bus_.read(f) == hal::Status::Ok)
      for (Drive& d : drives_)
        if (f.id == 0x280u + d.node && f.dlc >= 4) std::memcpy(&d.velocity, f.data, 4);
    if (i >= 2 && drives_[0].velocity == 0 && drives_[1].velocity == 0) break;
  }
  for (const Drive& d : drives_) send_rpdo(d, controlword::kDisableVoltage, 0);
  send_nmt(kNmtStop);
}

void WheelDrives::send_nmt(std::uint8_t command) noexcept {
  // Addressed to our nodes one by one: a broadcast (node 0) would stop every device on the bus.
  for (const Drive& d : drives_) {
    socketcan::CanFrame nmt;
    nmt.id = 0x000;
    nmt.dlc = 2;
    nmt.data[0] = command;
    nmt.data[1] = d.node;
    bus_.write(nmt);
  }
}

void WheelDrives::send_heartbeat(hal::timestamp_ns now) noexcept {
  if (now < next_heartbeat_) return;
  socketcan::CanFrame hb;
  hb.id = 0x700u + p_.master_node;
  hb.dlc = 1;
  hb.data[0] = kStateOperational;
  bus_.write(hb);
  next_heartbeat_ = now + hal::from_seconds(p_.master_heartbeat_period_s);
}

void WheelDrives::configure_step(hal::timestamp_ns now) noexcept {
  // One SDO request per drive at a time; both drives in step.
  if (now < retry_at_) return;
  if (await_ != Await::None) {
    if (!(drives_[0].reported && drives_[1].reported) && now < await_until_) return;
    const Await done = await_;
    await_ = Await::None;
    if (done == Await::Operational) return enter_running(now);
  }
  switch (setup_.step(now)) {
    case DriveSetup::Result::Busy: return;
    case DriveSetup::Result::SdoFailed:
      // A refused or unanswered set-up request (a drive still booting, say): count it, keep the
      // abort code, start over later. Nothing latches: the drives are not enabled until it works.
      counters_.increment(Counter::SdoErrors);
      if (setup_.abort_code() != 0) sdo_abort_ = setup_.abort_code();
      retry_at_ = now + hal::from_seconds(p_.startup_retry_s);
      return;
    case DriveSetup::Result::ModeNotTaken:  // 0x6061 never showed profile velocity: try again later
      counters_.increment(Counter::ModeMismatch);
      retry_at_ = now + hal::from_seconds(p_.startup_retry_s);
      return;
    case DriveSetup::Result::WrongDevice:  // another device at our node ID: never drive it
      counters_.increment(Counter::WrongDevice);
      phase_ = Phase::Refused;
      refused_.store(true, std::memory_order_release);
      return;
    case DriveSetup::Result::Done:
      send_nmt(kNmtStart);  // operational: PDOs flow
      await_state(Await::Operational, now);
      return;
  }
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
  if (why == Counter::HeartbeatTimeouts || why == Counter::BusOff) counters_.increment(why);
}

bool WheelDrives::enabled() const {
  return decode_statusword(drives_[0].statusword) == DriveState::OperationEnabled &&
         decode_statusword(drives_[1].statusword) == DriveState::OperationEnabled;
}

hal::Status WheelDrives::write(const hal::BaseCommand& cmd) noexcept {
  if (!active()) return hal::Status::NotConfigured;
  const hal::timestamp_ns now = clock_.now();
  send_heartbeat(now);
  if (cmd.fault_reset != last_fault_reset_) {
    last_fault_reset_ = cmd.fault_reset;
    if (!request_recovery()) counters_.increment(Counter::RecoveriesRefused);
  }
  if (phase_ == Phase::Refused) return hal::Status::Ok;  // nothing is ever commanded to a foreign device
  if (phase_ == Phase::Configuring) {
    configure_step(now);
    return hal::Status::Ok;
  }
  if (resetup_pending_ && (!enabled() || now >= resetup_at_)) {
    // Both drives stopped (or given their time): set both up again from the start.
    resetup_pending_ = false;
    begin_setup(now);
    return hal::Status::Ok;
  }
  want_enable_ = cmd.enable && !fault_;
  for (int i = 0; i < 2; ++i) {
    Drive& d = drives_[i];
    const DriveState s = decode_statusword(d.statusword);
    // Nothing is commanded until the drive has told us its state: any command would move a drive
    // out of the quick stop robotd's death left it in, and a restart must see that.
    if (d.first_status) continue;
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
      latch(Counter::TpdoMissed);
    }
    d.tpdo_seen = false;
  }
  return hal::Status::Ok;
}

void WheelDrives::on_heartbeat(Drive& d, const socketcan::CanFrame& f, hal::timestamp_ns now) noexcept {
  d.last_heartbeat = now;
  if (f.dlc < 1) return;
  const std::uint8_t state = f.data[0] & 0x7F;
  const bool was_operational = d.nmt_state == kStateOperational;
  d.nmt_state = state;
  // A boot-up message is no answer: it may be from before our command (the node still stopped).
  if ((await_ == Await::PreOperational && state == kStatePreOperational) ||
      (await_ == Await::Operational && state == kStateOperational))
    d.reported = true;
  // A node that boots while we set it up has lost what we wrote so far: start the set-up again.
  if (phase_ == Phase::Configuring && state == kStateBootUp && await_ != Await::PreOperational) {
    begin_setup(now);
    return;
  }
  // A node that booted (0x00) or fell out of operational while we run has lost its set-up (PDO
  // mapping, fail-safe timers): stop, latch, and set it up again; the operator resets the latch.
  if (phase_ == Phase::Running && !resetup_pending_ && (state == kStateBootUp || (was_operational && state != kStateOperational))) {
    counters_.increment(Counter::NodeReboots);
    latch(Counter::NodeReboots);
    d.have_position = false;  // its encoder count restarted
    resetup_pending_ = true;
    resetup_at_ = now + hal::from_seconds(0.5);
  }
}

void WheelDrives::on_emcy(const socketcan::CanFrame& f) noexcept {
  if (f.dlc < 3) return;
  const auto code = static_cast<std::uint16_t>(f.data[0] | (f.data[1] << 8));
  if (code == 0) return;  // "error reset / no error"
  emcy_code_ = code;
  emcy_register_ = f.data[2];
  // CiA 301 error register bit 0 (generic error) is set while any error is present; an EMCY
  // without it is a warning (temperature high, say) that leaves the drive running.
  if (emcy_register_ & 0x01) {
    counters_.increment(Counter::Emcy);
    // During the set-up the drives are not enabled; what state a fault left them in shows in
    // their statusword once they run (Fault or quick stop latch then), so an EMCY from before
    // (the communication loss robotd's own death caused, say) does not block the start.
    if (phase_ == Phase::Running) latch(Counter::Emcy);
  } else {
    counters_.increment(Counter::EmcyWarnings);
  }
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
        // A new fault latches at once; one that outlasts a recovery's fault reset latches again.
        const DriveState state = decode_statusword(d.statusword);
        const bool in_fault = state == DriveState::Fault || state == DriveState::FaultReactionActive;
        if (in_fault && (!d.in_fault || now >= fault_grace_until_)) latch(Counter::Faults);
        d.in_fault = in_fault;
        // Found in quick stop at start-up: it stopped itself when its master fell silent (robotd
        // crashed or was killed). A restarted robotd must not drive off again by itself.
        if (d.first_status && phase_ == Phase::Running && state == DriveState::QuickStopActive) {
          counters_.increment(Counter::FoundStopped);
          latch(Counter::FoundStopped);
        }
        if (phase_ == Phase::Running) d.first_status = false;
      } else if (f.id == 0x280u + d.node && f.dlc >= 4) {
        std::memcpy(&d.velocity, f.data, 4);
      } else if (f.id == 0x700u + d.node) {
        on_heartbeat(d, f, now);
      } else if (f.id == 0x080u + d.node) {
        on_emcy(f);
      }
    }
  }
  if (s == hal::Status::Unavailable || bus_.bus_state() == socketcan::BusState::BusOff) latch(Counter::BusOff);
  if (phase_ == Phase::Running)  // while set-up runs, a silent drive is one still booting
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
  // A drive still in Fault while its reset is under way is a fault too: nothing above may enable
  // the base until both drives are out of it.
  out.fault = fault_ || drives_[0].in_fault || drives_[1].in_fault;
  return hal::Status::Ok;
}

bool WheelDrives::request_recovery() noexcept {
  if (!fault_) return true;
  if (phase_ != Phase::Running || resetup_pending_) return false;  // a node is being set up again
  const hal::timestamp_ns now = clock_.now();
  for (const Drive& d : drives_) {
    if (now - d.last_heartbeat > hal::from_seconds(p_.heartbeat_timeout_s)) return false;  // still lost
    if (d.nmt_state != kStateOperational) return false;
  }
  if (bus_.bus_state() == socketcan::BusState::BusOff) return false;
  fault_ = false;
  fault_grace_until_ = now + hal::from_seconds(0.5);  // the power state machines reset the drives' faults
  for (Drive& d : drives_) d.missed = 0;
  counters_.increment(Counter::Recoveries);
  return true;
}

}  // namespace robot::drivers::canopen
