// The MTi twin's answers, by generation. Sizes and contents follow the MT Low-Level
// Communication Protocol documents (MT0101P) of the two generations and what a real MTi-300
// (firmware 1.8.2) returns: a Configuration of 118 bytes, an 11-byte FirmwareRev, a 2-byte
// HardwareVersion and SelftestAck. Messages valid in Config State only are refused with error
// 0x04 while measuring; the request form (no data) of a setting never changes anything.
#include <string>

#include "drivers/xsens/xbus.hpp"
#include "hal_sim/twins/mti_twin.hpp"
#include "hal_sim/twins/mti_wire_numbers.hpp"

namespace robot::sim {

namespace xs = robot::drivers::xsens;
namespace w = mti_wire;

namespace {
enum : std::uint8_t {
  kReqDataLength = 0x0A, kReqConfiguration = 0x0C, kRestoreFactoryDef = 0x0E, kReqFwRev = 0x12,
  kReqHardwareVersion = 0x1E, kSetNoRotation = 0x22, kRunSelftest = 0x24, kReqData = 0x34,
  kReqAvailableFilterProfiles = 0x62, kResetOrientation = 0xA4, kSetOutputSkipFactor = 0xD4,
};

MtiReply ack(std::uint8_t mid, std::vector<std::uint8_t> d = {}) { return {static_cast<std::uint8_t>(mid + 1), 0, std::move(d)}; }
MtiReply error(std::uint8_t code) { return {xs::kError, code, {code}}; }

std::vector<std::uint8_t> text(std::string s, std::size_t pad_to = 0) {
  if (s.size() < pad_to) s.append(pad_to - s.size(), ' ');
  return {s.begin(), s.end()};
}
}  // namespace

void MtiTwin::handle(std::uint8_t mid, const std::uint8_t* d, std::size_t len, hal::timestamp_ns now) {
  if (mid == xs::kWakeUpAck) {  // no reply: it just keeps the device in Config State
    if (state_ == State::WakeUpWindow) {
      state_ = State::Config;
      ++wakeups_acked_;
    }
    return;
  }
  if (handle_common(mid, d, len, now)) return;
  const bool done = legacy() ? handle_legacy(mid, d, len) : handle_mti300(mid, d, len);
  if (!done) reply(error(kMtiErrInvalidMessage));
}

bool MtiTwin::handle_common(std::uint8_t mid, const std::uint8_t* d, std::size_t len, hal::timestamp_ns now) {
  const bool config = state_ != State::Measurement;
  switch (mid) {
    case xs::kGoToConfig:
      state_ = State::Config;
      reply(ack(mid));
      return true;
    case xs::kGoToMeasurement:
      reply(ack(mid));
      if (config) start_measurement(now);
      return true;
    case xs::kReset:
      reply(ack(mid));
      power_up(now, o_.boot_s);
      return true;
    case xs::kReqDid: {
      std::vector<std::uint8_t> v;
      w::be32(v, o_.device_id);
      reply(ack(mid, v));
      return true;
    }
    case xs::kReqProductCode:  // the 2008 MTi pads its code to 20 characters
      reply(ack(mid, legacy() ? text("MTi-28A53G35", 20) : text("MTi-300-2A8G4")));
      return true;
    case kReqFwRev:
      reply(ack(mid, legacy() ? std::vector<std::uint8_t>{2, 5, 1}
                              : std::vector<std::uint8_t>{1, 8, 2, 0, 0, 0, 37, 0, 1, 0x15, 0x34}));
      return true;
    case kReqData:
      if (config) return false;
      send_data(0, *current_, true);
      return true;
    case kResetOrientation:
      reply(len == 2 && d[0] == 0 && d[1] <= 4 ? ack(mid) : error(kMtiErrInvalidParameter));
      return true;
    default: break;
  }
  const bool config_only = mid == kReqConfiguration || mid == kRestoreFactoryDef || settings_.handles(mid);
  if (!config_only) return false;
  if (!config) {
    reply(error(kMtiErrInvalidMessage));
    return true;
  }
  if (mid == kReqConfiguration) {
    reply(ack(mid, configuration()));
  } else if (mid == kRestoreFactoryDef) {
    settings_.restore_defaults();
    output_.restore_defaults();
    legacy_ = MtiLegacyOutput{};
    reply(ack(mid));
  } else {
    reply(settings_.handle(mid, d, len));
  }
  return true;
}

bool MtiTwin::handle_mti300(std::uint8_t mid, const std::uint8_t* d, std::size_t len) {
  const bool config = state_ != State::Measurement;
  switch (mid) {
    case kReqHardwareVersion: reply(ack(mid, {2, 0})); return true;
    case kRunSelftest:
      reply(config ? ack(mid, {0x01, 0xFF}) : error(kMtiErrInvalidMessage));  // all nine sensors pass
      return true;
    case xs::kSetOutputConfiguration: {
      if (!config) {
        reply(error(kMtiErrInvalidMessage));
      } else if (len == 0) {
        reply(ack(mid, output_.encode()));
      } else {
        const std::uint8_t e = output_.set(d, len);
        reply(e ? error(e) : ack(mid, output_.encode()));
      }
      return true;
    }
    case kReqAvailableFilterProfiles: {
      std::vector<std::uint8_t> v;
      const char* labels[] = {"general", "high_mag_dep", "dynamic", "low_mag_dep", "vru_general"};
      for (std::uint8_t i = 0; i < 5; ++i) {
        v.push_back(static_cast<std::uint8_t>(39 + i));
        v.push_back(15);  // version
        const auto l = text(labels[i], 20);
        v.insert(v.end(), l.begin(), l.end());
      }
      reply(ack(mid, v));
      return true;
    }
    case kSetNoRotation:
      reply(!config && len == 2 ? ack(mid) : error(kMtiErrInvalidMessage));
      return true;
    default: return false;
  }
}

bool MtiTwin::handle_legacy(std::uint8_t mid, const std::uint8_t* d, std::size_t len) {
  const bool config = state_ != State::Measurement;
  if (mid == kReqDataLength) {
    std::vector<std::uint8_t> v;
    w::be16(v, static_cast<std::uint16_t>(legacy_.data_length()));
    reply(ack(mid, v));
    return true;
  }
  const bool output_setting = mid == xs::kSetPeriod || mid == kSetOutputSkipFactor || mid == xs::kSetOutputMode ||
                              mid == xs::kSetOutputSettings;
  if (!output_setting) return false;
  if (!config) {
    reply(error(kMtiErrInvalidMessage));
    return true;
  }
  const std::size_t size = mid == xs::kSetOutputSettings ? 4 : 2;
  std::vector<std::uint8_t> current;
  if (size == 4) {
    w::be32(current, legacy_.settings);
  } else {
    w::be16(current, mid == xs::kSetPeriod ? legacy_.period : mid == kSetOutputSkipFactor ? legacy_.skip : legacy_.mode);
  }
  if (len == 0) {
    reply(ack(mid, current));
    return true;
  }
  if (len != size) {
    reply(error(kMtiErrInvalidParameter));
    return true;
  }
  const std::uint32_t v = size == 4 ? (static_cast<std::uint32_t>(d[0]) << 24) | (static_cast<std::uint32_t>(d[1]) << 16) |
                                          (static_cast<std::uint32_t>(d[2]) << 8) | d[3]
                                    : static_cast<std::uint32_t>((d[0] << 8) | d[1]);
  std::uint8_t e = 0;
  if (mid == xs::kSetPeriod) e = MtiLegacyOutput::check_period(static_cast<std::uint16_t>(v));
  if (mid == xs::kSetOutputMode) e = MtiLegacyOutput::check_mode(static_cast<std::uint16_t>(v));
  if (mid == xs::kSetOutputSettings) e = MtiLegacyOutput::check_settings(v);
  if (e) {
    reply(error(e));
    return true;
  }
  if (mid == xs::kSetPeriod) legacy_.period = static_cast<std::uint16_t>(v);
  if (mid == kSetOutputSkipFactor) legacy_.skip = static_cast<std::uint16_t>(v);
  if (mid == xs::kSetOutputMode) legacy_.mode = static_cast<std::uint16_t>(v);
  if (mid == xs::kSetOutputSettings) legacy_.settings = v;
  reply(ack(mid));
  return true;
}

std::vector<std::uint8_t> MtiTwin::configuration() const {
  // Master device ID, sampling period, output skip factor, SyncIn mode, skip factor and offset,
  // date and time (8 + 8), 2 x 32 reserved, number of devices, device ID, MTData length, output
  // mode, output settings, 8 reserved: 118 bytes. An MTi-300 reports 1152 / 0 / mode 0 /
  // settings 1 and no MTData length (it has no legacy output).
  std::vector<std::uint8_t> v;
  w::be32(v, o_.device_id);
  w::be16(v, legacy() ? legacy_.period : 1152);
  w::be16(v, legacy() ? legacy_.skip : 0);
  v.insert(v.end(), 2 + 2 + 4 + 8 + 8 + 64, 0);
  w::be16(v, 1);
  w::be32(v, o_.device_id);
  w::be16(v, legacy() ? static_cast<std::uint16_t>(legacy_.data_length()) : 0);
  w::be16(v, legacy() ? legacy_.mode : 0);
  w::be32(v, legacy() ? legacy_.settings : 1);
  v.insert(v.end(), 8, 0);
  return v;
}

}  // namespace robot::sim
