#include "app/reconstruct/reconstruct_eval.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <opencv2/core.hpp>
#include <opencv2/video/tracking.hpp>

#include "app/report/json_writer.hpp"

namespace robot::app {

// The peer: OpenCV's pyramidal Lucas-Kanade on the hybrid's features, from where each was born.
struct ReconstructEval::Klt {
  cv::Mat prev;
  std::map<std::uint32_t, cv::Point2f> tracks;  // alive tracks, position in the previous frame
  std::vector<std::uint32_t> ids;
  std::vector<cv::Point2f> from, to;
  std::vector<unsigned char> status;
  std::vector<float> err;
};

ReconstructEval::ReconstructEval(const scene::ReconstructionParams& p, const render::CameraIntrinsics& k,
                                 const Eigen::Isometry3d& T_bo, const EvalOptions& opt)
    : opt_(opt) {
  const scene::DepthInit modes[3] = {scene::DepthInit::MultiBaseline, scene::DepthInit::ConstantDepth, scene::DepthInit::GroundPlane};
  for (int i = 0; i < (opt.run_baselines ? 3 : 1); ++i) {
    auto r = std::make_unique<Run>();
    scene::ReconstructionParams q = p;
    q.init = modes[i];
    r->rec.configure(q, k, T_bo);
    runs_.push_back(std::move(r));
  }
  if (opt.run_klt) klt_ = std::make_unique<Klt>();
  odom_map_.configure(opt.grid);
  world_map_.configure(opt.grid);
}

ReconstructEval::~ReconstructEval() = default;

void ReconstructEval::score_run(Run& r, const EvalFrame& f, const scene::FrameResult& fr, bool hybrid) {
  const scene::CameraRig& rig = r.rec.rig();
  const int w = rig.width();
  const Eigen::Isometry3d T_est_inv = fr.T_world_cam.inverse();
  const Eigen::Isometry3d T_true_inv = f.T_world_cam_true.inverse();
  for (const scene::SceneFeature& ft : r.rec.features()) {
    if (ft.state == scene::FeatureState::Free) continue;
    if (ft.born_this_frame && f.true_depth_z) {
      const int u = static_cast<int>(ft.born_px.x()), v = static_cast<int>(ft.born_px.y());
      const double z = f.true_depth_z[static_cast<std::size_t>(v) * static_cast<std::size_t>(w) + static_cast<std::size_t>(u)];
      const Eigen::Vector3d pc = rig.ray(ft.born_px.cast<double>()) * z;
      if (std::isfinite(z) && pc.norm() < opt_.model_error_max_range_m) r.truth_cam[ft.id] = f.T_world_cam_true * pc;
    }
    if (!(ft.born_this_frame || ft.updated_this_frame) || ft.updates >= kIterations) continue;
    auto it = r.truth_cam.find(ft.id);
    if (it == r.truth_cam.end()) continue;
    // Both in their own camera of this frame: the odometry's drift is no error of the reconstruction.
    const Eigen::Vector3d e = T_est_inv * ft.ekf.position() - T_true_inv * it->second;
    r.err.sum[static_cast<std::size_t>(ft.updates)] += e.norm();
    r.err.n[static_cast<std::size_t>(ft.updates)] += 1;
  }
  if (!hybrid) return;
  // Retired features leave the truth table (ids are not reused, but the table should stay small).
  for (auto it = r.truth_cam.begin(); it != r.truth_cam.end();) {
    bool alive = false;
    for (const scene::SceneFeature& ft : r.rec.features())
      if (ft.state != scene::FeatureState::Free && ft.id == it->first) alive = true;
    it = alive ? std::next(it) : r.truth_cam.erase(it);
  }
}

namespace {
// The camera's tilt against gravity: the depression of its optical axis and its roll about that
// axis (the odometry's yaw drift does not enter).
Eigen::Vector2d tilt(const Eigen::Isometry3d& T_world_cam) {
  const Eigen::Vector3d down = T_world_cam.linear().transpose() * Eigen::Vector3d(0, 0, -1);
  return {std::atan2(down.x(), down.y()), std::asin(std::clamp(down.z(), -1.0, 1.0))};
}
}  // namespace

void ReconstructEval::score_attitude(const Eigen::Isometry3d& T_world_cam_est, const EvalFrame& f) {
  const Eigen::Vector2d truth = tilt(f.T_world_cam_true);
  const Eigen::Vector2d est = tilt(T_world_cam_est) - truth;
  // Without the correction the camera sits at its nominal mount on the odometry's level base.
  const Eigen::Vector2d nominal = tilt(f.T_world_base_odom * runs_[0]->rec.rig().base_to_optical) - truth;
  attitude_sq_ += est.cwiseProduct(est);
  uncorrected_sq_ += nominal.cwiseProduct(nominal);
  ++attitude_n_;
}

void ReconstructEval::process(const EvalFrame& f) {
  ++frames_;
  scene::FrameInput in{f.t_ns, f.pixels, f.stride, f.T_world_base_odom};
  scene::FrameResult hybrid_result;
  for (std::size_t i = 0; i < runs_.size(); ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    const scene::FrameResult fr = runs_[i]->rec.step(in);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    if (i == 0) {
      ms_.push_back(ms);
      hybrid_result = fr;
      tracked_sum_ += fr.tracked;
      depth_refused_ += static_cast<std::uint64_t>(fr.depth_refused);
      features_born_ += static_cast<std::uint64_t>(fr.new_features);
    }
    if (f.has_truth) score_run(*runs_[i], f, fr, i == 0);
  }
  if (f.has_truth) score_attitude(hybrid_result.T_world_cam, f);
  const scene::SceneReconstructor& rec = runs_[0]->rec;
  const scene::CameraRig& rig = rec.rig();
  // The map: converged points in the odom frame; for scoring, the same points carried to the world
  // through the true camera (so the odometry's drift does not move the boxes).
  for (std::int32_t idx : rec.newly_converged()) {
    const Eigen::Vector3d x = rec.features()[static_cast<std::size_t>(idx)].ekf.position();
    odom_map_.add_point(hybrid_result.T_odom_world * x);
    cloud_.push_back(hybrid_result.T_odom_world * x);
    if (f.has_truth) world_map_.add_point(f.T_world_cam_true * (hybrid_result.T_world_cam.inverse() * x));
  }
  if (f.has_truth)
    for (EvalBox& b : boxes_) {
      const Eigen::Vector3d pc = f.T_world_cam_true.inverse() * Eigen::Vector3d(b.centre.x(), b.centre.y(), 0.5 * b.height_m);
      Eigen::Vector2d px;
      if (pc.z() > 0 && rig.lens.project(pc, px) && px.x() >= 0 && px.y() >= 0 && px.x() < rig.width() && px.y() < rig.height()) {
        b.nearest_m = std::min(b.nearest_m, pc.norm());
        if (pc.norm() < 4.0) b.in_scene = true;
      }
    }

  if (!klt_) return;
  // Lucas-Kanade from the previous frame's positions; then the tracks of the features born now.
  const cv::Mat cur(rig.height(), rig.width(), CV_8UC1, const_cast<std::uint8_t*>(f.pixels), static_cast<std::size_t>(f.stride));
  Klt& k = *klt_;
  if (!k.prev.empty() && !k.tracks.empty()) {
    k.ids.clear();
    k.from.clear();
    for (const auto& [id, p] : k.tracks) {
      k.ids.push_back(id);
      k.from.push_back(p);
    }
    const auto t0 = std::chrono::steady_clock::now();
    cv::calcOpticalFlowPyrLK(k.prev, cur, k.from, k.to, k.status, k.err, cv::Size(21, 21), 3);
    klt_ms_.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    for (std::size_t i = 0; i < k.ids.size(); ++i) {
      if (k.status[i]) k.tracks[k.ids[i]] = k.to[i];
      else k.tracks.erase(k.ids[i]);
    }
  }
  Run& h = *runs_[0];
  for (const scene::SceneFeature& ft : rec.features()) {
    if (ft.state == scene::FeatureState::Free) continue;
    if (ft.born_this_frame) {
      k.tracks[ft.id] = cv::Point2f(ft.born_px.x(), ft.born_px.y());
      continue;
    }
    if (!ft.updated_this_frame || !f.has_truth) continue;
    auto kt = k.tracks.find(ft.id);
    auto tt = h.truth_cam.find(ft.id);
    if (kt == k.tracks.end() || tt == h.truth_cam.end()) continue;
    Eigen::Vector2d truth_px;
    if (!rig.project(tt->second, f.T_world_cam_true, truth_px)) continue;
    track_err_sum_ += (ft.px.cast<double>() - truth_px).norm();
    klt_err_sum_ += (Eigen::Vector2d(kt->second.x, kt->second.y) - truth_px).norm();
    ++track_pairs_;
  }
  // Tracks of features the hybrid no longer has are dropped (the comparison is on the same features).
  for (auto it = k.tracks.begin(); it != k.tracks.end();) {
    bool alive = false;
    for (const scene::SceneFeature& ft : rec.features())
      if (ft.state == scene::FeatureState::Active && ft.id == it->first) alive = true;
    it = alive ? std::next(it) : k.tracks.erase(it);
  }
  cur.copyTo(k.prev);
}

namespace {
bool in_box(const EvalBox& b, const Eigen::Vector2d& p, double margin) {
  const Eigen::Vector2d d = Eigen::Rotation2Dd(-b.yaw_rad) * (p - b.centre);
  return std::abs(d.x()) <= b.half_size.x() + margin && std::abs(d.y()) <= b.half_size.y() + margin;
}
double segment_distance(const std::array<double, 4>& s, const Eigen::Vector2d& p) {
  const Eigen::Vector2d a(s[0], s[1]), b(s[2], s[3]);
  const double t = std::clamp((p - a).dot(b - a) / std::max(1e-12, (b - a).squaredNorm()), 0.0, 1.0);
  return (a + t * (b - a) - p).norm();
}
double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}
}  // namespace

void ReconstructEval::score_map(int& phantom, int& free_seen, int& detected, int& in_scene, std::vector<bool>* hits) const {
  constexpr double kMargin = 0.15;  // the grid's resolution and the points' own error
  phantom = free_seen = detected = in_scene = 0;
  const scene::ObstacleGridParams& g = world_map_.params();
  std::vector<bool> hit(boxes_.size(), false);
  for (int r = 0; r < g.rows; ++r)
    for (int c = 0; c < g.cols; ++c) {
      if (!world_map_.is_seen(c, r)) continue;
      const Eigen::Vector2d m = world_map_.centre(c, r);
      bool real = false;
      for (std::size_t i = 0; i < boxes_.size(); ++i)
        if (in_box(boxes_[i], m, kMargin)) {
          real = true;
          if (world_map_.is_obstacle(c, r)) hit[i] = true;
        }
      for (const auto& w : walls_)
        if (segment_distance(w, m) < kMargin + 0.5 * g.resolution_m) real = true;
      if (real) continue;
      ++free_seen;
      if (world_map_.is_obstacle(c, r)) ++phantom;
    }
  for (std::size_t i = 0; i < boxes_.size(); ++i)
    if (boxes_[i].in_scene) {
      ++in_scene;
      if (hit[i]) ++detected;
    }
  if (hits) *hits = hit;
}

std::string ReconstructEval::json() const {
  JsonWriter j;
  j.begin_object();
  j.value("frames", frames_);
  auto series = [&](const char* key, const ErrorByIteration& e) {
    j.begin_array(key);
    for (int i = 0; i < kIterations; ++i) j.value(nullptr, e.mean(i));
    j.end_array();
  };
  series("mean_model_error_m_by_iteration", runs_[0]->err);
  j.begin_array("model_error_samples_by_iteration");
  for (int i = 0; i < kIterations; ++i) j.value(nullptr, static_cast<std::uint64_t>(runs_[0]->err.n[static_cast<std::size_t>(i)]));
  j.end_array();
  if (runs_.size() == 3) {
    j.begin_object("baseline_constant_depth");
    series("mean_model_error_m_by_iteration", runs_[1]->err);
    j.end_object();
    j.begin_object("baseline_ground_plane");
    series("mean_model_error_m_by_iteration", runs_[2]->err);
    j.end_object();
  }
  // How well the roll/pitch correction follows the body's rocking (against ground truth), beside the
  // rocking itself (the nominal mount's error).
  j.begin_object("attitude_rms_error_deg");
  // No frame scored: null, not a perfect 0.
  const double n = attitude_n_ > 0 ? attitude_n_ : NAN;
  j.value("roll", std::sqrt(attitude_sq_.x() / n) * 180 / M_PI);
  j.value("pitch", std::sqrt(attitude_sq_.y() / n) * 180 / M_PI);
  j.value("uncorrected_roll", std::sqrt(uncorrected_sq_.x() / n) * 180 / M_PI);
  j.value("uncorrected_pitch", std::sqrt(uncorrected_sq_.y() / n) * 180 / M_PI);
  j.end_object();
  j.value("tracking_error_px", track_pairs_ ? track_err_sum_ / static_cast<double>(track_pairs_) : NAN);
  j.value("klt_tracking_error_px", track_pairs_ ? klt_err_sum_ / static_cast<double>(track_pairs_) : NAN);
  j.value("tracking_pairs", track_pairs_);
  j.value("ms_per_frame", median(ms_));
  j.value("klt_ms_per_frame", median(klt_ms_));
  j.value("features_born", features_born_);
  j.value("depth_refused", depth_refused_);
  j.value("mean_tracked_per_frame", frames_ ? tracked_sum_ / static_cast<double>(frames_) : 0.0);
  int phantom = 0, free_seen = 0, detected = 0, in_scene = 0;
  std::vector<bool> hits;
  score_map(phantom, free_seen, detected, in_scene, &hits);
  j.value("obstacles_detected", detected);
  j.value("obstacles_in_scene", in_scene);
  j.value("phantom_obstacle_cells", phantom);
  j.value("free_cells_seen", free_seen);
  j.value("phantom_fraction", free_seen ? static_cast<double>(phantom) / free_seen : 0.0);
  j.value("map_points", static_cast<std::uint64_t>(cloud_.size()));
  j.begin_array("boxes");
  for (std::size_t i = 0; i < boxes_.size(); ++i) {
    const EvalBox& b = boxes_[i];
    j.begin_object();
    j.value("detected", static_cast<bool>(hits[i]));
    j.value("x_m", b.centre.x()).value("y_m", b.centre.y()).value("height_m", b.height_m).value("in_scene", b.in_scene);
    j.value("nearest_seen_m", b.nearest_m < 1e8 ? b.nearest_m : NAN);
    j.end_object();
  }
  j.end_array();
  j.end_object();
  std::string s = j.line();
  return s;
}

}  // namespace robot::app
