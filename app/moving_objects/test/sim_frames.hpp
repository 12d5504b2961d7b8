#pragma once
// Frames of the `follow` world rendered like the simulated stereo camera's left image (320 x 240,
// 62 deg, grey noise), from camera poses the tests choose, with the object-id mask, for tests of
// the moving-object tools on simulator frames with a known motion.
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "app/config/robot_config.hpp"
#include "estimation/render/renderer.hpp"
#include "hal_sim/world/actors.hpp"
#include "hal_sim/world/world_builder.hpp"

namespace robot::moving_objects::test {

struct SimFrame {
  std::vector<std::uint8_t> grey;
  std::vector<std::uint32_t> ids;
};

class FollowWorld {
 public:
  FollowWorld() : cfg_(load()), scene_(sim::build_world(cfg_.world)), actors_(cfg_.world) {
    k_ = render::CameraIntrinsics::from_hfov(320, 240, 62.0 * M_PI / 180.0);
    renderer_.configure(k_, scene_.rects.size() + actors_.max_rects());
    renderer_.set_outputs(false, false, true);
    dynamic_.reserve(actors_.max_rects());
  }
  const render::CameraIntrinsics& intrinsics() const { return k_; }
  Eigen::Matrix3d K() const {
    Eigen::Matrix3d m;
    m << k_.fx, 0, k_.cx, 0, k_.fy, k_.cy, 0, 0, 1;
    return m;
  }
  // The camera (optical frame) at `position` looking along yaw (from +x, to the left), pitched down.
  static Eigen::Isometry3d camera(const Eigen::Vector3d& position, double yaw, double pitch_down, double roll = 0) {
    Eigen::Matrix3d R;  // optical axes in a level, +x-facing link frame
    R << 0, 0, 1, -1, 0, 0, 0, -1, 0;
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() = position;
    T.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch_down, Eigen::Vector3d::UnitY()) *
                  Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX())).toRotationMatrix() * R;
    return T;
  }
  SimFrame render(const Eigen::Isometry3d& T_world_cam, double t_s, std::uint64_t noise_seed) {
    dynamic_.clear();
    actors_.rects_at(t_s, dynamic_);
    renderer_.render(scene_, dynamic_, T_world_cam);
    SimFrame f;
    f.grey.resize(320 * 240);
    renderer_.to_grey(f.grey.data(), 320, 1.0F, 0.0F, 1.5F, noise_seed);
    f.ids = renderer_.object_id();
    return f;
  }
  // The homography a pure rotation of the camera induces: image of camera a -> image of camera b.
  Eigen::Matrix3d rotation_homography(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) const {
    const Eigen::Matrix3d R_ba = b.linear().transpose() * a.linear();
    const Eigen::Matrix3d H = K() * R_ba * K().inverse();
    return H / H(2, 2);
  }

 private:
  static app::RobotConfig load() {
    app::RobotConfig c = app::load_robot_config(std::string(ROBOT_SOURCE_DIR) + "/app/config/sim.yaml");
    app::apply_scenario(c, std::string(ROBOT_SOURCE_DIR) + "/hal_sim/scenarios/follow.yaml");
    return c;
  }
  app::RobotConfig cfg_;
  render::Scene scene_;
  sim::Actors actors_;
  render::CameraIntrinsics k_;
  render::Renderer renderer_;
  std::vector<render::TexturedRect> dynamic_;
};

}  // namespace robot::moving_objects::test
