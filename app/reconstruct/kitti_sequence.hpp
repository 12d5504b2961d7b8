#pragma once
// The reconstruction on a folder of images with KITTI-format poses and calibration (a user's own
// recording, or the KITTI sample in ../shared/data): the poses, with 2 % seeded noise on each
// step's translation, stand in for the odometry. When the right images of the rectified pair are
// there too, every feature's depth after a few filter updates is compared with the depth the
// stereo pair gives at the same pixel (SAD block matching along the row).
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace robot::app {

struct KittiRunOptions {
  std::string right_dir;         // the right images (empty: image_1 beside the left folder, if any)
  double odometry_noise = 0.02;  // of each step's translation, 1-sigma
  std::uint64_t seed = 1;
  int compare_at_update = 5;     // the filter iteration at which depths are compared
  double compare_max_depth_m = 20;
  bool multi_baseline = true;    // false: the constant-depth baseline's start, for comparison
};

struct KittiRunResult {
  int frames = 0;
  double fx = 0, baseline_m = 0;
  std::vector<Eigen::Vector3d> cloud_world;  // converged points, world frame of the poses file
  std::vector<double> relative_depth_errors;  // |z - z_stereo| / z_stereo, features nearer than the limit
  double median_relative_depth_error = NAN;
  double ms_per_frame = 0;
  int mean_tracked = 0;
};

// Returns an empty string or what is wrong (naming the file).
std::string run_kitti_sequence(const std::string& images_dir, const std::string& poses_file, const std::string& calib_file,
                               const KittiRunOptions& opt, KittiRunResult& out);
std::string kitti_json(const KittiRunResult& r);

}  // namespace robot::app
