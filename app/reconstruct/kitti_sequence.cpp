#include "app/reconstruct/kitti_sequence.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include <opencv2/imgcodecs.hpp>

#include "app/report/json_writer.hpp"
#include "estimation/scene_reconstruction/scene_reconstructor.hpp"
#include "estimation/vision/patch_sad.hpp"

namespace robot::app {

namespace fs = std::filesystem;

namespace {

bool read_calib(const std::string& path, double P0[12], double P1[12], std::string& err) {
  std::ifstream in(path);
  if (!in) return err = path + ": cannot open the calibration", false;
  std::string line;
  bool h0 = false, h1 = false;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    std::string tag;
    s >> tag;
    double* dst = tag == "P0:" ? P0 : tag == "P1:" ? P1 : nullptr;
    if (!dst) continue;
    for (int i = 0; i < 12; ++i)
      if (!(s >> dst[i])) return err = path + ": " + tag + " needs 12 numbers", false;
    (tag == "P0:" ? h0 : h1) = true;
  }
  if (!h0) return err = path + ": no P0: line (KITTI calibration format)", false;
  if (!h1) P1[3] = 0;
  return true;
}

bool read_poses(const std::string& path, std::vector<Eigen::Isometry3d>& out, std::string& err) {
  std::ifstream in(path);
  if (!in) return err = path + ": cannot open the poses", false;
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    std::istringstream s(line);
    double v[12];
    for (double& x : v)
      if (!(s >> x)) return err = path + ":" + std::to_string(n) + ": a KITTI pose needs 12 numbers", false;
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) T.linear()(r, c) = v[r * 4 + c];
      T.translation()(r) = v[r * 4 + 3];
    }
    out.push_back(T);
  }
  if (out.empty()) return err = path + ": no poses", false;
  return true;
}

// Stereo depth at (x, y) of the left image by SAD along the row of the right one; NAN if unsure.
double stereo_depth(const cv::Mat& L, const cv::Mat& R, int x, int y, double fx, double b) {
  constexpr int h = 5, kMaxDisp = 160;
  if (!vision::window_inside(x, y, h, L.cols, L.rows)) return NAN;
  int best = -1, second = 1 << 30;
  std::vector<int> c(kMaxDisp + 1, 1 << 30);
  for (int d = 1; d <= kMaxDisp && x - d - h >= 0; ++d) c[static_cast<std::size_t>(d)] = vision::patch_sad(L.data, static_cast<int>(L.step), x, y, R.data, static_cast<int>(R.step), x - d, y, h);
  for (int d = 1; d <= kMaxDisp; ++d)
    if (best < 0 || c[static_cast<std::size_t>(d)] < c[static_cast<std::size_t>(best)]) best = d;
  if (best < 2 || best >= kMaxDisp || c[static_cast<std::size_t>(best + 1)] >= (1 << 30)) return NAN;
  for (int d = 1; d <= kMaxDisp; ++d)
    if (std::abs(d - best) > 2) second = std::min(second, c[static_cast<std::size_t>(d)]);
  if (second < 1.15 * c[static_cast<std::size_t>(best)]) return NAN;  // ambiguous: repeated texture or none
  const double cm = c[static_cast<std::size_t>(best - 1)], c0 = c[static_cast<std::size_t>(best)], cp = c[static_cast<std::size_t>(best + 1)];
  const double den = cm - 2 * c0 + cp;
  const double disp = best + (den > 0 ? 0.5 * (cm - cp) / den : 0.0);
  return fx * b / disp;
}

}  // namespace

std::string run_kitti_sequence(const std::string& dir, const std::string& poses_file, const std::string& calib_file,
                               const KittiRunOptions& opt, KittiRunResult& out) {
  out = KittiRunResult{};
  double P0[12], P1[12];
  std::string err;
  if (!read_calib(calib_file, P0, P1, err)) return err;
  std::vector<Eigen::Isometry3d> poses;
  if (!read_poses(poses_file, poses, err)) return err;
  std::vector<fs::path> files;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.path().extension() == ".png") files.push_back(e.path());
  if (ec) return dir + ": " + ec.message();
  std::sort(files.begin(), files.end());
  if (files.empty()) return dir + ": no .png images";
  if (files.size() > poses.size()) return poses_file + ": " + std::to_string(poses.size()) + " poses for " + std::to_string(files.size()) + " images";
  fs::path right_dir = opt.right_dir.empty() ? fs::path(dir).parent_path() / "image_1" : fs::path(opt.right_dir);
  if (fs::path(dir).filename().empty()) right_dir = fs::path(dir).parent_path().parent_path() / "image_1";
  const bool stereo = P1[3] != 0 && fs::is_directory(right_dir);

  const cv::Mat first = cv::imread(files.front().string(), cv::IMREAD_GRAYSCALE);
  if (first.empty()) return files.front().string() + ": not a readable image";
  render::CameraIntrinsics k;
  k.width = first.cols;
  k.height = first.rows;
  k.fx = P0[0]; k.fy = P0[5]; k.cx = P0[2]; k.cy = P0[6];
  out.fx = k.fx;
  out.baseline_m = std::abs(P1[3]) / P1[0];
  // base_link (x forward, z up) over the KITTI camera (z forward, y down); no translation.
  Eigen::Isometry3d T_bo = Eigen::Isometry3d::Identity();
  T_bo.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;

  // A car at 1.2 m per frame: depths to 60 m, the frames right before, faster image motion.
  scene::ReconstructionParams p;
  p.depth.min_depth_m = 2.0;
  p.depth.max_depth_m = 60.0;
  p.depth.frame_stride = 1;
  p.depth.max_frames = 2;
  p.depth.min_baseline_m = 0.3;
  p.depth.hypotheses = 64;
  p.matching.max_image_speed_px = 120;
  p.fast.max_corners = 600;
  p.fast.grid_cols = 24;
  p.fast.grid_rows = 8;
  p.fast.threshold = 20;
  p.attitude.min_translation_m = 0.2;
  // Real optics and 1.2 m between frames: the tracks are not the simulated 0.2 px (robot reconstruct
  // measures those against ground truth; here there is none), so the filter keeps the cautious 1 px.
  p.ekf.pixel_sigma = 1.0;
  if (!opt.multi_baseline) {
    p.init = scene::DepthInit::ConstantDepth;
    p.constant_depth_m = 10.0;
    p.constant_depth_sigma_m = 8.0;
  }
  scene::SceneReconstructor rec;
  rec.configure(p, k, T_bo);

  std::mt19937_64 rng(opt.seed);
  std::normal_distribution<double> n01(0, 1);
  Eigen::Isometry3d odo = poses.front();
  std::vector<double> ms;
  double tracked = 0;
  for (std::size_t i = 0; i < files.size(); ++i) {
    const cv::Mat img = cv::imread(files[i].string(), cv::IMREAD_GRAYSCALE);
    if (img.empty() || img.cols != k.width || img.rows != k.height) return files[i].string() + ": not a readable image of the sequence's size";
    if (i > 0) {
      Eigen::Isometry3d step = poses[i - 1].inverse() * poses[i];
      const double len = step.translation().norm();
      step.translation() += opt.odometry_noise * len * Eigen::Vector3d(n01(rng), n01(rng), n01(rng));
      odo = odo * step;
    }
    scene::FrameInput in{static_cast<std::int64_t>(i) * 100'000'000LL, img.data, static_cast<int>(img.step), odo * T_bo.inverse()};
    const auto t0 = std::chrono::steady_clock::now();
    const scene::FrameResult fr = rec.step(in);
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    tracked += fr.tracked;
    ++out.frames;
    for (std::int32_t idx : rec.newly_converged())
      out.cloud_world.push_back(poses[i] * (fr.T_world_cam.inverse() * rec.features()[static_cast<std::size_t>(idx)].ekf.position()));
    if (!stereo) continue;
    const fs::path right = right_dir / files[i].filename();
    const cv::Mat R = cv::imread(right.string(), cv::IMREAD_GRAYSCALE);
    if (R.empty()) continue;
    const Eigen::Isometry3d T_ci = fr.T_world_cam.inverse();
    for (const scene::SceneFeature& f : rec.features()) {
      if (!f.updated_this_frame || f.updates != opt.compare_at_update) continue;
      const double z = (T_ci * f.ekf.position()).z();
      const double zs = stereo_depth(img, R, static_cast<int>(f.px.x()), static_cast<int>(f.px.y()), out.fx, out.baseline_m);
      if (!std::isfinite(zs) || zs > opt.compare_max_depth_m) continue;
      out.relative_depth_errors.push_back(std::abs(z - zs) / zs);
    }
  }
  std::vector<double> e = out.relative_depth_errors;
  if (!e.empty()) {
    std::nth_element(e.begin(), e.begin() + static_cast<std::ptrdiff_t>(e.size() / 2), e.end());
    out.median_relative_depth_error = e[e.size() / 2];
  }
  std::sort(ms.begin(), ms.end());
  out.ms_per_frame = ms[ms.size() / 2];
  out.mean_tracked = static_cast<int>(tracked / std::max(1, out.frames));
  return {};
}

std::string kitti_json(const KittiRunResult& r) {
  JsonWriter j;
  j.begin_object();
  j.value("frames", r.frames).value("baseline_m", r.baseline_m).value("points", static_cast<std::uint64_t>(r.cloud_world.size()));
  j.value("depth_comparisons", static_cast<std::uint64_t>(r.relative_depth_errors.size()));
  j.value("median_relative_depth_error", r.median_relative_depth_error);
  j.value("ms_per_frame", r.ms_per_frame).value("mean_tracked_per_frame", r.mean_tracked);
  j.end_object();
  std::string s = j.line();
  return s;
}

}  // namespace robot::app
