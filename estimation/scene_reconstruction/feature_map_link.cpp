#include "estimation/scene_reconstruction/feature_map_link.hpp"

#include <algorithm>

namespace robot::scene {

void FeatureMapLink::configure(int pool_capacity) {
  links_.assign(static_cast<std::size_t>(std::max(0, pool_capacity)), Link{});
  moved_ = 0;
}

void FeatureMapLink::reset() {
  std::fill(links_.begin(), links_.end(), Link{});
  moved_ = 0;
}

int FeatureMapLink::update(std::span<const SceneFeature> features, std::span<const std::int32_t> newly_converged, ObstacleGrid& map,
                           const Eigen::Isometry3d& T_odom_world) {
  const std::size_t n = std::min(features.size(), links_.size());
  for (std::size_t i = 0; i < n; ++i) {
    Link& l = links_[i];
    if (l.id == 0) continue;
    const SceneFeature& f = features[i];
    // Retired, or the slot holds another feature now: the last contribution stays where it is.
    if (f.state == FeatureState::Free || f.id != l.id) {
      l = Link{};
      continue;
    }
    if (!f.updated_this_frame) continue;
    const Eigen::Vector3d x = T_odom_world * f.ekf.position();
    const GridContribution now = map.contribution_of(x);
    if (now == l.c) continue;
    map.remove(l.c);
    l.c = map.add_point(x);
    ++moved_;
  }
  int added = 0;
  for (std::int32_t idx : newly_converged) {
    if (idx < 0 || static_cast<std::size_t>(idx) >= n) continue;
    const SceneFeature& f = features[static_cast<std::size_t>(idx)];
    links_[static_cast<std::size_t>(idx)] = {f.id, map.add_point(T_odom_world * f.ekf.position())};
    ++added;
  }
  return added;
}

int FeatureMapLink::live() const {
  int k = 0;
  for (const Link& l : links_) k += l.id != 0 ? 1 : 0;
  return k;
}

}  // namespace robot::scene
