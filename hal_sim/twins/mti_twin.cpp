#include "hal_sim/twins/mti_twin.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cmath>
#include <cstring>

#include "drivers/xsens/mtdata2.hpp"
#include "drivers/xsens/xbus.hpp"
#include "hal_sim/sim_rng.hpp"

namespace robot::sim {

namespace xs = robot::drivers::xsens;

namespace {
void put_be16(std::vector<std::uint8_t>& v, std::uint16_t x) {
  v.push_back(static_cast<std::uint8_t>(x >> 8));
  v.push_back(static_cast<std::uint8_t>(x));
}
void put_be32(std::vector<std::uint8_t>& v, std::uint32_t x) {
  put_be16(v, static_cast<std::uint16_t>(x >> 16));
  put_be16(v, static_cast<std::uint16_t>(x));
}
void put_f32(std::vector<std::uint8_t>& v, double d) {
  const auto f = static_cast<float>(d);
  std::uint32_t u;
  std::memcpy(&u, &f, 4);
  put_be32(v, u);
}
}  // namespace

MtiTwin::MtiTwin(std::string link_path, std::uint32_t device_serial) : link_(std::move(link_path)), serial_(device_serial) {
  open_pty();
}

MtiTwin::~MtiTwin() {
  if (master_ >= 0) ::close(master_);
  ::unlink(link_.c_str());
}

bool MtiTwin::open_pty() {
  master_ = posix_openpt(O_RDWR | O_NOCTTY | O_NONBLOCK);
  if (master_ < 0 || grantpt(master_) != 0 || unlockpt(master_) != 0) return false;
  const char* slave = ptsname(master_);
  ::unlink(link_.c_str());
  if (!slave || ::symlink(slave, link_.c_str()) != 0) return false;
  measuring_ = false;
  rx_.clear();
  return true;
}

void MtiTwin::unplug() {
  if (master_ >= 0) ::close(master_);
  master_ = -1;
  ::unlink(link_.c_str());
}

void MtiTwin::replug() {
  if (master_ < 0) open_pty();
  power_up_pending_ = true;  // a USB-powered MTi was off while unplugged
  booting_ = false;
}

void MtiTwin::power_cycle(hal::timestamp_ns now, double boot_s) {
  powered_at_ = now;
  power_up_pending_ = false;
  counter_ = 0;
  measuring_ = false;
  booting_ = true;
  boot_done_ = now + hal::from_seconds(boot_s);
}

std::uint32_t MtiTwin::sample_time_fine(hal::timestamp_ns now) const {
  const double uptime_ns = static_cast<double>(now - powered_at_) * (1.0 + clock_error_ppm_ * 1e-6);
  if (uptime_ns <= 0) return 0;  // asked about a time before its power-up
  return static_cast<std::uint32_t>(static_cast<std::uint64_t>(uptime_ns / 100'000.0) & 0xFFFFFFFFu);
}

void MtiTwin::send(std::uint8_t mid, const std::vector<std::uint8_t>& data) {
  if (master_ < 0) return;
  std::uint8_t frame[xs::kMaxPayload + 8];
  const std::size_t n = xs::xbus_encode(mid, data.data(), static_cast<std::uint16_t>(data.size()), frame, sizeof frame);
  if (corrupt_next_ && n > 0) {
    frame[n - 1] = static_cast<std::uint8_t>(frame[n - 1] ^ 0x5A);
    corrupt_next_ = false;
  }
  if (n && ::write(master_, frame, n) == static_cast<ssize_t>(n)) ++frames_sent_;
}

void MtiTwin::inject_garbage(std::size_t bytes, std::uint64_t seed) {
  if (master_ < 0) return;
  SimRng rng(seed);
  std::vector<std::uint8_t> g(bytes);
  for (auto& b : g) b = static_cast<std::uint8_t>(rng.next_u64());
  const ssize_t ignored = ::write(master_, g.data(), g.size());
  (void)ignored;
}

void MtiTwin::handle(std::uint8_t mid, const std::uint8_t* data, std::size_t len) {
  switch (mid) {
    case xs::kGoToConfig:
      measuring_ = false;
      send(xs::kGoToConfigAck, {});
      break;
    case xs::kReqDid: {
      std::vector<std::uint8_t> d;
      put_be32(d, serial_);
      send(xs::kDeviceId, d);
      break;
    }
    case xs::kReqProductCode: {
      const char* code = "MTi-300-2A8G4";
      send(xs::kProductCode, std::vector<std::uint8_t>(code, code + std::strlen(code)));
      break;
    }
    case xs::kSetOutputConfiguration:
      legacy_ = false;
      // Take the rate of the first item with an explicit rate (0xFFFF means "with every packet").
      for (std::size_t i = 0; i + 3 < len; i += 4) {
        const auto rate = static_cast<std::uint16_t>((data[i + 2] << 8) | data[i + 3]);
        if (rate != 0xFFFF && rate > 0) {
          rate_hz_ = rate;
          break;
        }
      }
      send(xs::kSetOutputConfigurationAck, std::vector<std::uint8_t>(data, data + len));
      break;
    case xs::kSetPeriod:
      if (len == 2) {
        const int period = (data[0] << 8) | data[1];
        if (period > 0) rate_hz_ = 115200 / period;
      }
      send(xs::kSetPeriodAck, {});
      break;
    case xs::kSetOutputMode:
      legacy_ = true;
      send(xs::kSetOutputModeAck, {});
      break;
    case xs::kSetOutputSettings:
      legacy_ = true;
      send(xs::kSetOutputSettingsAck, {});
      break;
    case xs::kGoToMeasurement:
      measuring_ = true;
      next_sample_ = 0;
      send(xs::kGoToMeasurementAck, {});
      break;
    default:
      send(xs::kError, {0x04});  // "message not valid"
      break;
  }
}

void MtiTwin::step(hal::timestamp_ns now, const hal::ImuSample& s) {
  if (power_up_pending_) {
    powered_at_ = now;
    counter_ = 0;
    power_up_pending_ = false;
  }
  if (master_ < 0) return;
  std::uint8_t buf[256];
  for (;;) {
    const ssize_t n = ::read(master_, buf, sizeof buf);
    if (n <= 0) break;
    if (!booting_) rx_.insert(rx_.end(), buf, buf + n);  // what arrives while it boots is lost
  }
  if (booting_) {
    if (now < boot_done_) return;
    booting_ = false;
    rx_.clear();
    send(xs::kWakeUp, {});
    measuring_ = true;  // nobody acknowledged the WakeUp: measurement with the stored configuration
    next_sample_ = 0;
  }
  // Parse whole frames from what the driver sent (the master never sends extended lengths).
  std::size_t pos = 0;
  while (rx_.size() - pos >= 5) {
    if (rx_[pos] != xs::kPreamble) {
      ++pos;
      continue;
    }
    const std::size_t len = rx_[pos + 3];
    if (rx_.size() - pos < len + 5) break;
    std::uint8_t sum = 0;
    for (std::size_t i = pos + 1; i < pos + len + 5; ++i) sum = static_cast<std::uint8_t>(sum + rx_[i]);
    if (sum == 0) {
      handle(rx_[pos + 2], rx_.data() + pos + 4, len);
      pos += len + 5;
    } else {
      ++pos;
    }
  }
  rx_.erase(rx_.begin(), rx_.begin() + static_cast<std::ptrdiff_t>(pos));

  if (!measuring_ || now < paused_until_ || now < next_sample_) return;
  next_sample_ = (next_sample_ == 0 ? now : next_sample_) + hal::period_from_rate_hz(rate_hz_);
  std::vector<std::uint8_t> d;
  if (legacy_) {  // acc, gyr, mag, quaternion (w first), sample counter
    for (double v : s.acceleration_mps2) put_f32(d, v);
    for (double v : s.rate_of_turn_radps) put_f32(d, v);
    for (int i = 0; i < 3; ++i) put_f32(d, 0.0);
    put_f32(d, s.orientation_xyzw[3]);
    for (int i = 0; i < 3; ++i) put_f32(d, s.orientation_xyzw[i]);
    put_be16(d, counter_++);
    send(xs::kMtData, d);
    return;
  }
  put_be16(d, xs::kXdiPacketCounter);
  d.push_back(2);
  put_be16(d, counter_++);
  put_be16(d, xs::kXdiSampleTimeFine);
  d.push_back(4);
  put_be32(d, sample_time_fine(now));
  put_be16(d, xs::kXdiQuaternion);
  d.push_back(16);
  put_f32(d, s.orientation_xyzw[3]);
  put_f32(d, s.orientation_xyzw[0]);
  put_f32(d, s.orientation_xyzw[1]);
  put_f32(d, s.orientation_xyzw[2]);
  put_be16(d, xs::kXdiRateOfTurn);
  d.push_back(12);
  for (double v : s.rate_of_turn_radps) put_f32(d, v);
  put_be16(d, xs::kXdiAcceleration);
  d.push_back(12);
  for (double v : s.acceleration_mps2) put_f32(d, v);
  send(xs::kMtData2, d);
}

}  // namespace robot::sim
