#pragma once
// The fixed-capacity pool of scene features: each slot is free, active (seen in the last frame) or
// inactive (lost, kept a few frames in case it comes back). Slots are reused; nothing allocates
// after configure().
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "estimation/filters/point_feature_ekf.hpp"
#include "estimation/scene_reconstruction/guided_matcher.hpp"

namespace robot::scene {

enum class FeatureState : std::uint8_t { Free, Active, Inactive };

struct SceneFeature {
  FeatureState state = FeatureState::Free;
  std::uint32_t id = 0;            // unique over the run
  std::uint32_t born_frame = 0;
  std::uint32_t last_seen_frame = 0;
  int updates = 0;                 // EKF iterations so far (0 = just initialised)
  int lost_frames = 0;
  bool updated_this_frame = false;
  bool born_this_frame = false;
  bool mapped = false;             // already handed to the obstacle map
  Eigen::Vector2f px{0, 0};        // distorted pixel, last seen (or where it was born)
  Eigen::Vector2f born_px{0, 0};
  Eigen::Vector3d born_cam_m = Eigen::Vector3d::Zero();  // the camera's centre (world) at the birth
  filters::PointFeatureEkf ekf;
  Patch patch{};                   // appearance at the last sighting
};

class FeaturePool {
 public:
  void configure(int capacity) {
    slots_.assign(static_cast<std::size_t>(capacity), SceneFeature{});
    next_id_ = 1;
  }
  void reset() {
    for (SceneFeature& f : slots_) f.state = FeatureState::Free;
    next_id_ = 1;
  }
  // A free slot made ready for a new feature, or nullptr when the pool is full.
  SceneFeature* acquire(std::uint32_t frame) {
    for (SceneFeature& f : slots_)
      if (f.state == FeatureState::Free) {
        f = SceneFeature{};
        f.state = FeatureState::Active;
        f.id = next_id_++;
        f.born_frame = f.last_seen_frame = frame;
        f.born_this_frame = true;
        return &f;
      }
    return nullptr;
  }
  std::span<SceneFeature> all() { return slots_; }
  std::span<const SceneFeature> all() const { return slots_; }
  int count(FeatureState s) const {
    int n = 0;
    for (const SceneFeature& f : slots_) n += f.state == s ? 1 : 0;
    return n;
  }

 private:
  std::vector<SceneFeature> slots_;
  std::uint32_t next_id_ = 1;
};

}  // namespace robot::scene
