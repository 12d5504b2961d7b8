#pragma once
// `robot reconstruct`'s measurement: the hybrid reconstruction and the two baselines its authors
// compare (constant 3 m initial depth, ground-plane initialisation) run side by side on the same
// frames, the hybrid's features also tracked by OpenCV's pyramidal Lucas-Kanade for the peer
// comparison, each feature's 3D error against ground truth by filter iteration, and the obstacle
// map from the hybrid's converged points. Offline only (it links OpenCV; robotd does not).
#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "estimation/scene_reconstruction/obstacle_grid.hpp"
#include "estimation/scene_reconstruction/scene_reconstructor.hpp"

namespace robot::app {

inline constexpr int kIterations = 21;  // filter iterations 0..20

struct EvalFrame {
  std::int64_t t_ns = 0;
  const std::uint8_t* pixels = nullptr;
  int stride = 0;
  Eigen::Isometry3d T_world_base_odom = Eigen::Isometry3d::Identity();  // the odometry's, odom frame
  bool has_truth = false;
  Eigen::Isometry3d T_world_cam_true = Eigen::Isometry3d::Identity();   // world frame
  const float* true_depth_z = nullptr;  // per pixel z in the true camera (+inf: nothing), or null
};

struct ErrorByIteration {
  std::array<double, kIterations> sum{}, n{};
  double mean(int i) const { return n[static_cast<std::size_t>(i)] > 0 ? sum[static_cast<std::size_t>(i)] / n[static_cast<std::size_t>(i)] : NAN; }
};

struct EvalOptions {
  double model_error_max_range_m = 5.0;
  bool run_baselines = true;
  bool run_klt = true;
  scene::ObstacleGridParams grid;
};

struct EvalBox {
  Eigen::Vector2d centre;
  Eigen::Vector2d half_size;
  double yaw_rad = 0, height_m = 0;
  bool in_scene = false, detected = false;
  double nearest_m = 1e9;
};

class ReconstructEval {
 public:
  ReconstructEval(const scene::ReconstructionParams& p, const render::CameraIntrinsics& k, const Eigen::Isometry3d& T_base_optical,
                  const EvalOptions& opt);
  ~ReconstructEval();
  void set_boxes(std::vector<EvalBox> boxes) { boxes_ = std::move(boxes); }
  void set_walls(std::vector<std::array<double, 4>> walls) { walls_ = std::move(walls); }
  void process(const EvalFrame& f);
  std::string json() const;

  const scene::ObstacleGrid& odom_map() const { return odom_map_; }
  const scene::SceneReconstructor& hybrid() const { return runs_[0]->rec; }
  // Converged points of the hybrid, in the odom frame (the cloud) and their heights.
  const std::vector<Eigen::Vector3d>& cloud() const { return cloud_; }
  // Evaluation of the map against the boxes and walls (called by json()).
  void score_map(int& phantom, int& free_seen, int& detected, int& in_scene, std::vector<bool>* hits = nullptr) const;

 private:
  struct Run {
    scene::SceneReconstructor rec;
    ErrorByIteration err;
    std::map<std::uint32_t, Eigen::Vector3d> truth_cam;  // feature id -> true point, world frame
  };
  struct Klt;
  void score_run(Run& r, const EvalFrame& f, const scene::FrameResult& fr, bool hybrid);
  void score_attitude(const Eigen::Isometry3d& T_world_cam_est, const EvalFrame& f);

  EvalOptions opt_;
  std::vector<std::unique_ptr<Run>> runs_;
  std::unique_ptr<Klt> klt_;
  scene::ObstacleGrid odom_map_, world_map_;
  std::vector<Eigen::Vector3d> cloud_;
  std::vector<EvalBox> boxes_;
  std::vector<std::array<double, 4>> walls_;
  double track_err_sum_ = 0, klt_err_sum_ = 0;
  Eigen::Vector2d attitude_sq_ = Eigen::Vector2d::Zero(), uncorrected_sq_ = Eigen::Vector2d::Zero();  // (roll, pitch), rad^2
  double attitude_n_ = 0;
  std::uint64_t track_pairs_ = 0;
  std::vector<double> ms_, klt_ms_;
  std::uint64_t frames_ = 0, features_born_ = 0, depth_refused_ = 0;
  double tracked_sum_ = 0;
};

}  // namespace robot::app
