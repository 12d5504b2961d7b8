#include "hal_sim/twins/mti_twin.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cmath>

#include "drivers/xsens/xbus.hpp"
#include "hal_sim/sim_rng.hpp"

namespace robot::sim {

namespace xs = robot::drivers::xsens;

MtiTwin::MtiTwin(std::string link_path, MtiTwinOptions o)
    : o_(o), link_(std::move(link_path)), settings_(o.generation) {
  if (o_.device_id == 0) o_.device_id = legacy() ? 0x00300A5C : 0x037003F8;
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
  o_.power_up_at_first_step = true;
}

void MtiTwin::power_cycle(hal::timestamp_ns now, double boot_s) {
  power_up_pending_ = false;
  power_up(now, boot_s);
}

void MtiTwin::power_up(hal::timestamp_ns now, double boot_s) {
  powered_at_ = now;
  counter_ = 0;
  state_ = State::Booting;
  state_until_ = now + hal::from_seconds(boot_s);
}

std::uint64_t MtiTwin::ticks(hal::timestamp_ns now, int per_s) const {
  const double device_s = static_cast<double>(now - powered_at_) * 1e-9 * (1.0 + clock_error_ppm_ * 1e-6);
  return device_s <= 0 ? 0 : static_cast<std::uint64_t>(std::floor(device_s * per_s));
}

int MtiTwin::configured_rate_hz() const {
  if (!legacy()) return output_.fastest_rate_hz();
  const std::uint64_t p = legacy_.output_period_ticks();
  return p ? static_cast<int>(std::lround(static_cast<double>(MtiLegacyOutput::kTicksPerS) / static_cast<double>(p))) : 0;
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

void MtiTwin::reply(const MtiReply& r) {
  if (r.mid == xs::kError) ++errors_;
  send(r.mid, r.data);
}

void MtiTwin::inject_garbage(std::size_t bytes, std::uint64_t seed) {
  if (master_ < 0) return;
  SimRng rng(seed);
  std::vector<std::uint8_t> g(bytes);
  for (auto& b : g) b = static_cast<std::uint8_t>(rng.next_u64());
  const ssize_t ignored = ::write(master_, g.data(), g.size());
  (void)ignored;
}

void MtiTwin::start_measurement(hal::timestamp_ns now) {
  state_ = State::Measurement;
  if (legacy()) {
    const std::uint64_t p = legacy_.output_period_ticks();
    next_tick_ = p ? (ticks(now, MtiLegacyOutput::kTicksPerS) / p + 1) * p : UINT64_MAX;
  } else {
    next_tick_ = output_.next_due(ticks(now, MtiOutputConfiguration::kTicksPerS));
  }
}

void MtiTwin::send_data(std::uint64_t tick, const hal::ImuSample& s, bool everything) {
  if (legacy()) {
    send(xs::kMtData, legacy_.packet(counter_++, s));
  } else {
    send(xs::kMtData2, output_.packet(tick, counter_++, s, everything));
  }
  ++data_frames_;
  if (record_) sent_.push_back(s);
}

void MtiTwin::stream(hal::timestamp_ns now, const hal::ImuSample& s) {
  const int per_s = legacy() ? MtiLegacyOutput::kTicksPerS : MtiOutputConfiguration::kTicksPerS;
  const std::uint64_t now_tick = ticks(now, per_s);
  // Every sample the device took since the last step, each with the latest motion; a step
  // longer than 64 samples (a stalled simulator) loses the oldest, as the device's buffer would.
  for (int n = 0; next_tick_ <= now_tick; ++n) {
    if (n < 64 && now >= paused_until_) send_data(next_tick_, s, false);
    next_tick_ = legacy() ? next_tick_ + legacy_.output_period_ticks() : output_.next_due(next_tick_);
  }
}

void MtiTwin::read_line() {
  std::uint8_t buf[256];
  for (;;) {
    const ssize_t n = ::read(master_, buf, sizeof buf);
    if (n <= 0) break;
    if (state_ != State::Booting) rx_.insert(rx_.end(), buf, buf + n);  // what arrives while it boots is lost
  }
}

void MtiTwin::step(hal::timestamp_ns now, const hal::ImuSample& s) {
  current_ = &s;
  if (power_up_pending_) {
    power_up_pending_ = false;
    if (o_.power_up_at_first_step) {
      power_up(now, o_.boot_s);
    } else {  // powered long before anyone listened: measuring with its stored configuration
      powered_at_ = now;
      start_measurement(now);
    }
  }
  if (master_ < 0) return;
  read_line();
  if (state_ == State::Booting) {
    if (now < state_until_) return;
    rx_.clear();
    send(xs::kWakeUp, {});
    ++wakeups_;
    state_ = State::WakeUpWindow;
    state_until_ = now + hal::from_seconds(o_.wakeup_window_s);
  }
  // Whole frames from the master (BID 0xFF; standard or extended length).
  std::size_t pos = 0;
  while (rx_.size() - pos >= 5) {
    if (rx_[pos] != xs::kPreamble || rx_[pos + 1] != xs::kMasterBid) {
      ++pos;
      continue;
    }
    std::size_t header = 4, len = rx_[pos + 3];
    if (len == 0xFF) {
      if (rx_.size() - pos < 7) break;
      len = (static_cast<std::size_t>(rx_[pos + 4]) << 8) | rx_[pos + 5];
      header = 6;
    }
    if (rx_.size() - pos < header + len + 1) break;
    std::uint8_t sum = 0;
    for (std::size_t i = pos + 1; i < pos + header + len + 1; ++i) sum = static_cast<std::uint8_t>(sum + rx_[i]);
    if (sum == 0) {
      handle(rx_[pos + 2], rx_.data() + pos + header, len, now);
      pos += header + len + 1;
      if (state_ == State::Booting) {  // a Reset: the rest is lost
        pos = rx_.size();
        break;
      }
    } else {
      ++pos;
    }
  }
  rx_.erase(rx_.begin(), rx_.begin() + static_cast<std::ptrdiff_t>(pos));

  if (state_ == State::WakeUpWindow && now >= state_until_) start_measurement(now);  // nobody acknowledged
  if (state_ == State::Measurement) stream(now, s);
}

}  // namespace robot::sim
