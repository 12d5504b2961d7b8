#pragma once
#include <vector>

#include "hal_sim/world/world_spec.hpp"

namespace robot::sim {

struct Light {
  double gain = 1.0;
  double offset = 0.0;
};

// Global illumination at time t: piecewise linear between the keys, constant outside them.
inline Light light_at(const std::vector<LightKey>& keys, double t_s) {
  if (keys.empty()) return {};
  if (t_s <= keys.front().at_s) return {keys.front().gain, keys.front().offset};
  for (std::size_t i = 1; i < keys.size(); ++i) {
    if (t_s <= keys[i].at_s) {
      const LightKey& a = keys[i - 1];
      const LightKey& b = keys[i];
      const double f = b.at_s > a.at_s ? (t_s - a.at_s) / (b.at_s - a.at_s) : 1.0;
      return {a.gain + f * (b.gain - a.gain), a.offset + f * (b.offset - a.offset)};
    }
  }
  return {keys.back().gain, keys.back().offset};
}

}  // namespace robot::sim
