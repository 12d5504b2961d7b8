#include "drivers/xsens/legacy_configuration.hpp"

#include <cmath>

namespace robot::drivers::xsens {

namespace {
constexpr int kTicksPerS = 115200;
constexpr int kMinPeriod = 225, kMaxPeriod = 1152;
constexpr std::size_t kConfigurationBytes = 118;
std::uint32_t be(const std::uint8_t* p, int n) {
  std::uint32_t v = 0;
  for (int i = 0; i < n; ++i) v = (v << 8) | p[i];
  return v;
}
}  // namespace

LegacyConfiguration make_legacy_configuration(int rate_hz, NumberFormat f, CoordinateSystem c) noexcept {
  LegacyConfiguration out;
  if (rate_hz < 1 || rate_hz > kTicksPerS / kMinPeriod || f == NumberFormat::Float64 || c == CoordinateSystem::Enu) return out;
  // The fewest skipped samples that bring the period into range, then the nearest period.
  const double ticks = static_cast<double>(kTicksPerS) / rate_hz;
  const int skip = static_cast<int>(std::ceil(ticks / kMaxPeriod)) - 1;
  const long period = std::lround(ticks / (skip + 1));
  if (period < kMinPeriod || period > kMaxPeriod) return out;
  out.period = static_cast<std::uint16_t>(period);
  out.skip = static_cast<std::uint16_t>(skip);
  out.layout.mode = kLegacyModeCalibrated | kLegacyModeOrientation;
  out.layout.settings = kLegacySettingSampleCounter | kLegacySettingNoMagnetometer |
                        (static_cast<std::uint32_t>(f) << 8) | (c == CoordinateSystem::Ned ? kLegacySettingNed : 0u);
  return out;
}

double legacy_output_rate_hz(const LegacyConfiguration& c) noexcept {
  return c.period ? static_cast<double>(kTicksPerS) / (static_cast<double>(c.period) * (c.skip + 1)) : 0.0;
}

bool legacy_configuration_matches(const LegacyConfiguration& c, const std::uint8_t* p, std::size_t len) noexcept {
  // Master ID (4), period (2), skip (2), SyncIn (2 + 2 + 4), date and time (16), reserved (64),
  // device count (2), device ID (4), data length (2), mode (2), settings (4), reserved (8).
  if (len != kConfigurationBytes) return false;
  return be(p + 4, 2) == c.period && be(p + 6, 2) == c.skip && be(p + 102, 2) == legacy_payload_bytes(c.layout) &&
         be(p + 104, 2) == c.layout.mode && be(p + 106, 4) == c.layout.settings;
}

}  // namespace robot::drivers::xsens
