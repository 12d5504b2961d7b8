#pragma once
// A small seeded generator (splitmix64) with uniform and Gaussian draws: the particle filter's
// noise, bit-identical for the same seed on every platform (std::normal_distribution is not).
#include <cmath>
#include <algorithm>
#include <cstdint>

namespace robot::moving_objects {

class SeededRng {
 public:
  explicit SeededRng(std::uint64_t seed = 1) { reseed(seed); }
  void reseed(std::uint64_t seed) {
    state_ = seed * 0x9E3779B97F4A7C15ULL + 0xD1B54A32D192ED03ULL;
    has_spare_ = false;
  }
  std::uint64_t next() noexcept {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
  // Uniform in [0, 1).
  double uniform() noexcept { return static_cast<double>(next() >> 11) * (1.0 / 9007199254740992.0); }
  // Standard normal (Box-Muller, the second value kept for the next call).
  double normal() noexcept {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double u = std::max(uniform(), 1e-300), v = uniform();
    const double r = std::sqrt(-2.0 * std::log(u));
    spare_ = r * std::sin(2.0 * M_PI * v);
    has_spare_ = true;
    return r * std::cos(2.0 * M_PI * v);
  }

 private:
  std::uint64_t state_ = 0;
  double spare_ = 0;
  bool has_spare_ = false;
};

}  // namespace robot::moving_objects
