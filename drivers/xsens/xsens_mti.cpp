#include "drivers/xsens/xsens_mti.hpp"

#include <algorithm>
#include <cstring>

namespace robot::drivers::xsens {

// A sample older than the data timeout on arrival is not trusted to the lock (sample_time.cpp).
XsensMti::XsensMti(const MtiParams& p, const hal::Clock& clock)
    : p_(p), clock_(clock), time_(200.0, hal::from_seconds(p.data_timeout_s)) {}

hal::Status XsensMti::configure() noexcept {
  if (!serial::SerialPort::baud_supported(p_.baud) || !(p_.data_timeout_s > 0)) return hal::Status::InvalidArgument;
  if (p_.protocol == MtiParams::Protocol::LegacyMtData) {
    // One rate for everything, in the frames and formats the 2008 MTi has.
    if (p_.orientation_rate_hz != 0 && p_.orientation_rate_hz != p_.rate_hz) return hal::Status::InvalidArgument;
    legacy_ = make_legacy_configuration(p_.rate_hz, p_.number_format, p_.coordinates);
    if (legacy_.period == 0) return hal::Status::InvalidArgument;
  } else {
    // Rates the device would change (it outputs at divisors of 400 Hz) are refused here, not
    // found out as a mismatching ack on the robot.
    const int orientation = p_.orientation_rate_hz ? p_.orientation_rate_hz : p_.rate_hz;
    if (!mtdata2_rate_supported(p_.rate_hz) || !mtdata2_rate_supported(orientation) || orientation > p_.rate_hz)
      return hal::Status::InvalidArgument;
    output_request_ = make_output_request(p_.rate_hz, orientation, p_.number_format, p_.coordinates);
  }
  return configured();
}

void XsensMti::on_activate() noexcept {
  next_open_ = clock_.now();
  enter(State::Closed);
  poll();
}

void XsensMti::on_deactivate() noexcept {
  if (port_.is_open()) send(kGoToConfig);  // leave the device quiet
  port_.close();
  enter(State::Closed);
}

void XsensMti::send16(std::uint8_t mid, std::uint16_t v) noexcept {
  const std::uint8_t d[2] = {static_cast<std::uint8_t>(v >> 8), static_cast<std::uint8_t>(v & 0xFF)};
  send(mid, d, 2);
}

void XsensMti::send(std::uint8_t mid, const std::uint8_t* data, std::uint16_t len) noexcept {
  std::uint8_t frame[64];
  const std::size_t n = xbus_encode(mid, data, len, frame, sizeof frame);
  if (n && port_.write(frame, n) == hal::Status::Unavailable) counters_.increment(Counter::Disconnects);
}

void XsensMti::enter(State s) noexcept {
  state_ = s;
  state_since_ = clock_.now();
  attempts_ = 0;
  // Every way into configuration (data timeout, restart, reopen) may follow a power cycle of the
  // device, whose SampleTimeFine then restarts from 0: the old offset would date every later
  // sample at the old power-up.
  if (s == State::GoToConfig) restart_time();
  if (s != State::Closed && s != State::Measuring) request_for(s);
  if (s == State::Measuring) {
    last_data_ = clock_.now();
    have_counter_ = false;
  }
}

void XsensMti::request_for(State s) noexcept {
  ++attempts_;
  state_since_ = clock_.now();
  switch (s) {
    case State::GoToConfig: send(kGoToConfig); break;
    case State::ReqDid: send(kReqDid); break;
    case State::ReqProductCode: send(kReqProductCode); break;
    case State::SetOutput: send(kSetOutputConfiguration, output_request_.bytes, static_cast<std::uint16_t>(output_request_.size())); break;
    case State::SetPeriod: send16(kSetPeriod, legacy_.period); break;
    case State::SetSkipFactor: send16(kSetOutputSkipFactor, legacy_.skip); break;
    case State::SetOutputMode: send16(kSetOutputMode, legacy_.layout.mode); break;
    case State::SetOutputSettings: {
      const std::uint32_t v = legacy_.layout.settings;
      const std::uint8_t d[4] = {static_cast<std::uint8_t>(v >> 24), static_cast<std::uint8_t>(v >> 16),
                                 static_cast<std::uint8_t>(v >> 8), static_cast<std::uint8_t>(v)};
      send(kSetOutputSettings, d, 4);
      break;
    }
    case State::ReqConfiguration: send(kReqConfiguration); break;
    case State::GoToMeasurement: send(kGoToMeasurement); break;
    default: break;
  }
}

void XsensMti::restart_time() noexcept {
  if (time_.reset()) counters_.increment(Counter::TimeResets);
}

void XsensMti::restart() noexcept {
  counters_.increment(Counter::Restarts);
  port_.close();
  restart_time();
  parser_.reset();
  next_open_ = clock_.now() + hal::from_seconds(p_.reopen_interval_s);
  enter(State::Closed);
}

void XsensMti::poll() noexcept {
  if (!active()) return;
  const hal::timestamp_ns now = clock_.now();
  if (state_ == State::Closed) {
    if (now < next_open_) return;
    if (port_.open(p_.port, p_.baud) != hal::Status::Ok) {
      next_open_ = now + hal::from_seconds(p_.reopen_interval_s);
      return;
    }
    enter(State::GoToConfig);
  }
  std::uint8_t buf[512];
  for (int rounds = 0; rounds < 8; ++rounds) {  // bounded work per poll
    std::size_t n = 0;
    const hal::Status s = port_.read(buf, sizeof buf, n, 0);
    if (s == hal::Status::Unavailable) {
      counters_.increment(Counter::Disconnects);
      restart();
      return;
    }
    if (s != hal::Status::Ok) break;
    XbusMessage m;
    for (std::size_t i = 0; i < n; ++i)
      if (parser_.push(buf[i], m)) handle(m);
    if (n < sizeof buf) break;
  }
  if (parser_.counters().bad_checksums != checksum_seen_) {
    counters_.increment(Counter::ChecksumErrors, parser_.counters().bad_checksums - checksum_seen_);
    checksum_seen_ = parser_.counters().bad_checksums;
  }
  if (state_ == State::Measuring) {
    if (now - last_data_ > hal::from_seconds(p_.data_timeout_s)) {
      counters_.increment(Counter::Timeouts);
      enter(State::GoToConfig);  // reconfigure: the device may have been power-cycled
    }
  } else if (state_ != State::Closed && now - state_since_ > hal::from_seconds(p_.reply_timeout_s)) {
    counters_.increment(Counter::Timeouts);
    failed_attempt();
  }
}

void XsensMti::failed_attempt() noexcept {
  if (attempts_ >= p_.retries) {
    restart();
  } else {
    request_for(state_);
  }
}

void XsensMti::handle(const XbusMessage& m) noexcept {
  if (m.mid == kWakeUp) {
    // The device has just booted (power-up or Reset). Acknowledged at once it stays in config
    // instead of streaming whatever configuration it stored; its clock restarted.
    send(kWakeUpAck);
    counters_.increment(Counter::WakeUps);
    enter(State::GoToConfig);
    return;
  }
  if (m.mid == kError) {
    counters_.increment(Counter::DeviceErrors);
    // A refusal of a configuration request: try again (as after a timeout), then start over.
    if (state_ != State::Measuring && state_ != State::Closed && state_ != State::GoToConfig) failed_attempt();
    return;
  }
  if (m.mid == kMtData2 || m.mid == kMtData) {
    // Only the configuration robotd made is decoded: before it measures, a device streams what
    // it stored (another layout, maybe another protocol).
    if (state_ == State::Measuring) on_data(m);
    return;
  }
  switch (state_) {
    case State::GoToConfig:
      if (m.mid == kGoToConfigAck) enter(State::ReqDid);
      break;
    case State::ReqDid:
      if (m.mid == kDeviceId && m.length >= 4) {
        device_serial_ = (static_cast<std::uint32_t>(m.data[0]) << 24) | (static_cast<std::uint32_t>(m.data[1]) << 16) |
                         (static_cast<std::uint32_t>(m.data[2]) << 8) | m.data[3];
        enter(State::ReqProductCode);
      }
      break;
    case State::ReqProductCode:
      if (m.mid == kProductCode) {
        std::size_t n = std::min<std::size_t>(m.length, sizeof product_ - 1);
        while (n > 0 && (m.data[n - 1] == ' ' || m.data[n - 1] == '\0')) --n;  // the 2008 MTi pads with spaces
        std::memcpy(product_, m.data, n);
        product_[n] = '\0';
        enter(p_.protocol == MtiParams::Protocol::MtData2 ? State::SetOutput : State::SetPeriod);
      }
      break;
    case State::SetOutput:
      if (m.mid == kSetOutputConfigurationAck) {
        if (output_ack_matches(output_request_, m.data, m.length)) {
          enter(State::GoToMeasurement);
        } else {
          counters_.increment(Counter::ConfigMismatches);
          restart();
        }
      }
      break;
    case State::SetPeriod:
      if (m.mid == kSetPeriodAck) enter(State::SetSkipFactor);
      break;
    case State::SetSkipFactor:
      if (m.mid == kSetOutputSkipFactorAck) enter(State::SetOutputMode);
      break;
    case State::SetOutputMode:
      if (m.mid == kSetOutputModeAck) enter(State::SetOutputSettings);
      break;
    case State::SetOutputSettings:
      if (m.mid == kSetOutputSettingsAck) enter(State::ReqConfiguration);
      break;
    case State::ReqConfiguration:
      if (m.mid == kConfiguration) {
        if (legacy_configuration_matches(legacy_, m.data, m.length)) {
          enter(State::GoToMeasurement);
        } else {
          counters_.increment(Counter::ConfigMismatches);
          restart();
        }
      }
      break;
    case State::GoToMeasurement:
      if (m.mid == kGoToMeasurementAck) enter(State::Measuring);
      break;
    default: break;
  }
}

void XsensMti::on_data(const XbusMessage& m) noexcept {
  MtData2 d;
  const bool legacy = p_.protocol == MtiParams::Protocol::LegacyMtData;
  if ((m.mid == kMtData) != legacy) return;  // the other protocol's data: not what robotd configured
  const bool ok = legacy ? decode_mtdata_legacy(m.data, m.length, legacy_.layout, d) : decode_mtdata2(m.data, m.length, d);
  if (!ok) {
    counters_.increment(Counter::DecodeErrors);
    return;
  }
  last_data_ = clock_.now();  // the device is alive even when a packet carries no sample
  if (!d.has_rate_of_turn || !d.has_acceleration) {
    counters_.increment(Counter::PartialPackets);
    return;
  }
  to_rep103(d);
  const hal::timestamp_ns now = clock_.now();
  last_data_ = now;
  hal::timestamp_ns stamp = now;
  if (d.has_sample_time_fine) {
    bool relocked = false;
    stamp = time_.convert(d.sample_time_fine, now, relocked);
    if (relocked) {
      counters_.increment(Counter::TimeResets);
      counters_.increment(Counter::TimeJumps);
      have_counter_ = false;  // the device restarted its packet counter too: not a gap
    }
  }
  // Stamps leave the driver strictly increasing: the fusion orders its inputs by time and waits
  // for each to reach a time, so one that goes back is processed out of order or dropped. The
  // converter only steps back when it corrects its offset down (a first lock on a late sample).
  if (stamp <= last_stamp_) {
    if (stamp < last_stamp_) counters_.increment(Counter::TimeStepsBack);
    stamp = last_stamp_ + 1;
  }
  last_stamp_ = stamp;
  if (d.has_packet_counter) {
    if (have_counter_) {
      const auto gap = static_cast<std::uint16_t>(d.packet_counter - last_counter_);
      if (gap > 1) counters_.increment(Counter::DroppedPackets, gap - 1u);
    }
    last_counter_ = d.packet_counter;
    have_counter_ = true;
  }
  hal::ImuSample s;
  s.timestamp_ns = stamp;
  s.sequence = ++seq_;
  s.device_id = p_.device_id;
  for (int i = 0; i < 3; ++i) {
    s.rate_of_turn_radps[i] = d.rate_of_turn_radps[i];
    s.acceleration_mps2[i] = d.acceleration_mps2[i];
  }
  if (d.has_quaternion) {
    s.orientation_xyzw[0] = d.quaternion_wxyz[1];
    s.orientation_xyzw[1] = d.quaternion_wxyz[2];
    s.orientation_xyzw[2] = d.quaternion_wxyz[3];
    s.orientation_xyzw[3] = d.quaternion_wxyz[0];
    s.has_orientation = true;
  }
  if (queue_.try_push(s)) {
    counters_.increment(Counter::Samples);
  } else {
    counters_.increment(Counter::QueueOverflows);
  }
}

hal::Status XsensMti::read(hal::ImuSample& out) noexcept {
  if (!active()) return hal::Status::NotConfigured;
  return queue_.try_pop(out) ? hal::Status::Ok : hal::Status::NoData;
}

}  // namespace robot::drivers::xsens
