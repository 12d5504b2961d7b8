#include "app/reconstruct/reconstruct_command.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "app/config/config_error.hpp"
#include "app/reconstruct/kitti_sequence.hpp"
#include "app/reconstruct/reconstruct_eval.hpp"
#include "app/reconstruct/reconstruct_outputs.hpp"
#include "app/recording/mcap_reader.hpp"
#include "app/recording/ros_messages.hpp"
#include "app/replay/replay_log.hpp"
#include "app/robotd/sim_config.hpp"
#include "control/wheel_odometry.hpp"
#include "estimation/render/renderer.hpp"
#include "hal_sim/world/world_builder.hpp"

namespace robot::app {

namespace rec = robot::recording;

namespace {

const char* kUsage =
    "usage: robot reconstruct FILE.mcap [--json] [--map MAP.png] [--cloud POINTS.ply] [--scenario NAME]\n"
    "  (--scenario: the world to score against; by default the one the recording names)\n"
    "       robot reconstruct --images DIR --poses FILE --calib FILE [--cloud POINTS.ply] [--json]\n"
    "  hybrid monocular reconstruction (multi-baseline depth + one EKF per feature) on the mono camera\n"
    "  of a recording, against ground truth, beside its two baselines and OpenCV's pyramidal LK;\n"
    "  or on a KITTI-format image folder with its poses (2 % noise added, as odometry) and calibration\n";

Eigen::Isometry3d to_iso(const rec::Pose3& p) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(p.position[0], p.position[1], p.position[2]);
  T.linear() = Eigen::Quaterniond(p.orientation_xyzw[3], p.orientation_xyzw[0], p.orientation_xyzw[1], p.orientation_xyzw[2])
                   .normalized().toRotationMatrix();
  return T;
}

Eigen::Isometry3d planar(double x, double y, double yaw) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(x, y, 0);
  T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return T;
}

struct OdomSample {
  std::int64_t t = 0;
  double x = 0, y = 0, yaw = 0;
};

bool odom_at(const std::vector<OdomSample>& o, std::int64_t t, Eigen::Isometry3d& T) {
  if (o.empty() || t < o.front().t) return false;
  auto it = std::lower_bound(o.begin(), o.end(), t, [](const OdomSample& s, std::int64_t v) { return s.t < v; });
  if (it == o.end()) {
    T = planar(o.back().x, o.back().y, o.back().yaw);
    return true;
  }
  if (it == o.begin() || it->t == t) {
    T = planar(it->x, it->y, it->yaw);
    return true;
  }
  const OdomSample& b = *it;
  const OdomSample& a = *(it - 1);
  const double f = static_cast<double>(t - a.t) / static_cast<double>(b.t - a.t);
  T = planar(a.x + f * (b.x - a.x), a.y + f * (b.y - a.y), a.yaw + f * std::remainder(b.yaw - a.yaw, 2 * M_PI));
  return true;
}

int fail(const std::string& msg) {
  std::fprintf(stderr, "robot reconstruct: %s\n", msg.c_str());
  return 2;
}

int run_mcap(const std::string& path, const std::string& scenario, const std::string& map_png, const std::string& cloud_ply,
             bool json) {
  ReplayLog log;
  std::string err = load_replay_log(path, log);
  if (!err.empty()) return fail(err);
  rec::McapReader reader;
  err = reader.open(path);
  if (!err.empty()) return fail(err);
  render::CameraIntrinsics k;
  bool have_k = false, have_mount = false;
  Eigen::Isometry3d T_bo = Eigen::Isometry3d::Identity();
  std::vector<std::pair<std::int64_t, Eigen::Isometry3d>> cam_truth;
  std::uint64_t images = 0, malformed = 0;
  std::string recorded_scenario;
  err = reader.read([&](const rec::McapMessageView& m) {
    const std::string& topic = m.channel->topic;
    std::int64_t stamp = 0;
    if (topic == "/robotd/run_info") {
      rec::RunInfo info;
      if (rec::decode_run_info(m.data, m.size, stamp, info) && info.simulated) recorded_scenario = info.scenario;
    } else if (topic == "/camera/mono/camera_info") {
      rec::CameraInfo ci;
      if (!rec::decode_camera_info(m.data, m.size, stamp, ci)) return ++malformed, true;
      k.width = static_cast<int>(ci.width);
      k.height = static_cast<int>(ci.height);
      k.fx = ci.fx; k.fy = ci.fy; k.cx = ci.cx; k.cy = ci.cy;
      k.k1 = ci.d[0]; k.k2 = ci.d[1]; k.p1 = ci.d[2]; k.p2 = ci.d[3]; k.k3 = ci.d[4];
      have_k = true;
    } else if (topic == "/calibration/mono_optical" || topic == "/ground_truth/camera/mono/pose") {
      rec::Pose3 p;
      if (!rec::decode_pose_stamped(m.data, m.size, stamp, p)) return ++malformed, true;
      if (topic == "/calibration/mono_optical") {
        T_bo = to_iso(p);
        have_mount = true;
      } else {
        cam_truth.emplace_back(stamp, to_iso(p));
      }
    } else if (topic == "/camera/mono/image") {
      ++images;
    }
    return true;
  });
  if (!err.empty()) return fail(err);
  if (images == 0) return fail(path + ": no mono camera images (/camera/mono/image) in this recording");
  if (!have_k) return fail(path + ": no mono camera intrinsics (/camera/mono/camera_info) in this recording");
  if (!have_mount) return fail(path + ": no mono camera mount (/calibration/mono_optical) in this recording");
  if (log.wheels.size() < 2) return fail(path + ": no wheel readings (/wheels/joint_states) for the odometry");

  // The world to score against: the one the recording names, unless the user says otherwise (a
  // corridor_blocked recording scored against the corridor counted its box as a phantom).
  const std::string world = !scenario.empty() ? scenario : !recorded_scenario.empty() ? recorded_scenario : "corridor";
  if (!scenario.empty() && !recorded_scenario.empty() && scenario != recorded_scenario)
    std::fprintf(stderr, "robot reconstruct: %s was recorded in scenario '%s'; scoring against '%s' as asked\n", path.c_str(),
                 recorded_scenario.c_str(), scenario.c_str());
  RobotConfig world_cfg, robot_cfg;
  try {
    world_cfg = load_sim_config(world);
    robot_cfg = load_sim_config("");
  } catch (const ConfigError& e) {
    return fail(e.what());
  }
  render::Scene scene;
  try {
    scene = sim::build_world(world_cfg.world);
  } catch (const std::exception& e) {
    return fail(std::string("scenario '") + world + "': " + e.what());
  }

  // The odometry with the nominal geometry (the base's true one differs: its systematic errors),
  // started at the true pose.
  control::WheelOdometry odo;
  control::WheelOdometryParams op;
  op.wheel_radius_m = robot_cfg.base.wheel_radius_m;
  op.wheel_separation_m = robot_cfg.base.wheel_separation_m;
  odo.configure(op);
  control::Pose2d start;
  if (!log.truth.empty()) start = {log.truth.front().x_m, log.truth.front().y_m, log.truth.front().yaw_rad};
  odo.reset(start);
  std::vector<OdomSample> odom;
  std::int64_t last_t = log.wheels.front().timestamp_ns;
  for (const hal::WheelState& w : log.wheels) {
    const double dt = 1e-9 * static_cast<double>(w.timestamp_ns - last_t);
    last_t = w.timestamp_ns;
    const control::OdometryEstimate& e = odo.update(w.position_rad[hal::kLeft], w.position_rad[hal::kRight], dt);
    odom.push_back({w.timestamp_ns, e.pose.x_m, e.pose.y_m, e.pose.yaw_rad});
  }

  scene::ReconstructionParams params;
  EvalOptions opt;
  opt.grid.min_x_m = -4;
  opt.grid.min_y_m = -3;
  opt.grid.cols = 480;
  opt.grid.rows = 60;
  ReconstructEval eval(params, k, T_bo, opt);
  std::vector<EvalBox> boxes;
  for (const sim::BoxSpec& b : world_cfg.world.boxes) {
    EvalBox e;
    e.centre = {b.centre_m[0], b.centre_m[1]};
    e.half_size = {0.5 * b.size_m[0], 0.5 * b.size_m[1]};
    e.yaw_rad = b.yaw_rad;
    e.height_m = b.size_m[2];
    boxes.push_back(e);
  }
  eval.set_boxes(boxes);
  std::vector<std::array<double, 4>> walls;
  for (const sim::WallSpec& w : world_cfg.world.walls) walls.push_back({w.from_m[0], w.from_m[1], w.to_m[0], w.to_m[1]});
  eval.set_walls(walls);

  render::Renderer renderer;
  renderer.configure(k, scene.rects.size() + 16);
  renderer.set_outputs(true, false, false);
  std::sort(cam_truth.begin(), cam_truth.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<std::uint8_t> pixels;
  err = reader.read([&](const rec::McapMessageView& m) {
    if (m.channel->topic != "/camera/mono/image") return true;
    std::int64_t stamp = 0;
    std::uint32_t w = 0, h = 0, step = 0;
    std::string enc;
    const std::uint8_t* px = nullptr;
    if (!rec::decode_image(m.data, m.size, stamp, w, h, enc, step, px) || enc != "mono8" || static_cast<int>(w) != k.width ||
        static_cast<int>(h) != k.height)
      return ++malformed, true;
    EvalFrame f;
    f.t_ns = stamp;
    f.pixels = px;
    f.stride = static_cast<int>(step);
    if (!odom_at(odom, stamp, f.T_world_base_odom)) return true;  // before the first wheel reading
    auto it = std::lower_bound(cam_truth.begin(), cam_truth.end(), stamp, [](const auto& a, std::int64_t v) { return a.first < v; });
    if (it != cam_truth.end() && it->first == stamp) {
      f.has_truth = true;
      f.T_world_cam_true = it->second;
      renderer.render(scene, {}, it->second);
      f.true_depth_z = renderer.depth_z_m().data();
    }
    eval.process(f);
    return true;
  });
  if (!err.empty()) return fail(err);
  std::string werr;
  if (!map_png.empty() && !write_obstacle_map_png(map_png, eval.odom_map(), &werr)) return fail(werr);
  if (!cloud_ply.empty() && !write_cloud_ply(cloud_ply, eval.cloud(), &werr)) return fail(werr);
  const std::string j = eval.json();
  if (json) std::printf("%s\n", j.c_str());
  else std::printf("%s\n", j.c_str());
  return 0;
}

}  // namespace

int reconstruct_command(int argc, char** argv) {
  std::string file, images, poses, calib, map_png, cloud_ply, scenario;  // scenario: the recording's by default
  bool json = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](const char* flag) -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "robot reconstruct: %s needs a value\n%s", flag, kUsage);
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--json") json = true;
    else if (a == "--map") map_png = value("--map");
    else if (a == "--cloud") cloud_ply = value("--cloud");
    else if (a == "--scenario") scenario = value("--scenario");
    else if (a == "--images") images = value("--images");
    else if (a == "--poses") poses = value("--poses");
    else if (a == "--calib") calib = value("--calib");
    else if (a == "-h" || a == "--help") {
      std::printf("%s", kUsage);
      return 0;
    } else if (!a.empty() && a[0] == '-') {
      std::fprintf(stderr, "robot reconstruct: unknown option %s\n%s", a.c_str(), kUsage);
      return 2;
    } else if (file.empty()) {
      file = a;
    } else {
      std::fprintf(stderr, "robot reconstruct: unexpected argument %s\n%s", a.c_str(), kUsage);
      return 2;
    }
  }
  if (!images.empty()) {
    if (poses.empty() || calib.empty()) return fail("--images needs --poses and --calib");
    KittiRunResult r;
    const std::string err = run_kitti_sequence(images, poses, calib, KittiRunOptions{}, r);
    if (!err.empty()) return fail(err);
    std::string werr;
    if (!cloud_ply.empty() && !write_cloud_ply(cloud_ply, r.cloud_world, &werr)) return fail(werr);
    std::printf("%s\n", kitti_json(r).c_str());
    (void)json;
    return 0;
  }
  if (file.empty()) {
    std::fprintf(stderr, "%s", kUsage);
    return 2;
  }
  return run_mcap(file, scenario, map_png, cloud_ply, json);
}

}  // namespace robot::app
