#include "estimation/path_following/map_builder.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include <Eigen/SVD>

namespace robot::path_following {

namespace {
double median(std::vector<double>& v) {
  if (v.empty()) return 0;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}
}  // namespace

void MapBuilder::configure(const PinholeCamera& cam, const TeachParams& p) {
  cam_ = cam;
  p_ = p;
  tracker_.configure(p.tracker);
  harris_.configure(cam.width, cam.height, p.harris);
  key_pyr_.configure(cam.width, cam.height, p.pyramid_levels);
  cur_pyr_ = prev_pyr_ = key_pyr_;
  points_.clear();
  points_.reserve(static_cast<std::size_t>(p.harris.max_corners));
  existing_.reserve(static_cast<std::size_t>(p.harris.max_corners));
  map_ = {};
  map_.camera = cam;
  stats_ = {};
  cur_ = prev_ = key_ = {};
  key_points_ = alive_now_ = frames_since_key_ = 0;
  last_baseline_units_ = 1.0;
}

void MapBuilder::track_frame() {
  alive_now_ = 0;
  for (Point& pt : points_) {
    pt.alive = false;
    if (!pt.last_alive) continue;
    WarpState guess = pt.last;
    guess.x += pt.vx;
    guess.y += pt.vy;
    guess.scale *= pt.vs;
    const TrackResult r = tracker_.track(cur_pyr_, pt.templ, guess);
    if (!r.ok()) continue;
    pt.cur = r.warp;
    pt.alive = true;
    ++alive_now_;
  }
}

void MapBuilder::step(const std::uint8_t* grey, int stride, std::int64_t frame_index, std::int64_t timestamp_ns,
                      double odometry_distance_m) {
  cur_.grey.resize(static_cast<std::size_t>(cam_.width * cam_.height));
  for (int y = 0; y < cam_.height; ++y)
    std::memcpy(cur_.grey.data() + static_cast<std::ptrdiff_t>(y) * cam_.width, grey + static_cast<std::ptrdiff_t>(y) * stride,
                static_cast<std::size_t>(cam_.width));
  cur_.index = frame_index;
  cur_.timestamp_ns = timestamp_ns;
  cur_.odometry_m = odometry_distance_m;
  cur_pyr_.build(cur_.grey.data(), cam_.width);
  ++stats_.frames;
  keyed_this_frame_ = false;
  if (key_.index < 0) {
    start_key(cur_, cur_pyr_, false);
  } else {
    track_frame();
    ++frames_since_key_;
    // Too few survivors: relative to what the key image started with, and in absolute terms only
    // where the view offers more (a view of sky and distant ground has few points to begin with).
    const double floor_points = std::min<double>(p_.min_points, 0.6 * key_points_);
    bool need_key = alive_now_ < std::max<double>(floor_points, p_.min_survival * key_points_) ||
                    (p_.max_frames_between_keys > 0 && frames_since_key_ >= p_.max_frames_between_keys);
    std::vector<double> scales, disp;
    for (const Point& pt : points_)
      if (pt.alive) {
        scales.push_back(pt.cur.scale);
        disp.push_back(std::hypot(pt.cur.x - pt.key_xy.x(), pt.cur.y - pt.key_xy.y()));
      }
    if (!need_key && median(scales) > p_.max_scale_change) need_key = true;
    if (!need_key && median(disp) > p_.min_parallax_px) {
      std::vector<Eigen::Vector2d> a, b;
      for (const Point& pt : points_)
        if (pt.alive) {
          a.emplace_back(pt.key_xy.x(), pt.key_xy.y());
          b.emplace_back(pt.cur.x, pt.cur.y);
        }
      const RelativePose rp = p_.solver(cam_, a, b, p_.pose);
      if (rp.ok && rp.reprojection_rms_px > p_.max_reprojection_px) need_key = true;
    }
    if (need_key) {
      const bool use_last = frames_since_key_ > 1;  // the frame before still met every criterion
      close_segment(use_last);
      if (use_last) {
        start_key(prev_, prev_pyr_, true);
        track_frame();
        frames_since_key_ = 1;
      } else {
        start_key(cur_, cur_pyr_, false);
      }
    }
  }
  stats_.tracked_sum += alive_now_;
  // This frame becomes the last one; each point's motion since then predicts the next frame.
  for (Point& pt : points_) {
    if (pt.alive && pt.last_alive && !keyed_this_frame_) {
      pt.vx = pt.cur.x - pt.last.x;
      pt.vy = pt.cur.y - pt.last.y;
      pt.vs = pt.cur.scale / pt.last.scale;
    }
    if (pt.alive) pt.last = pt.cur;
    pt.last_alive = pt.alive;
  }
  std::swap(prev_, cur_);
  std::swap(prev_pyr_, cur_pyr_);
}

bool MapBuilder::rotation_between(const std::vector<Eigen::Vector2d>& a, const std::vector<Eigen::Vector2d>& b,
                                  Eigen::Matrix3d& R) const {
  if (a.size() < 8) return false;
  // Kabsch on the bearing vectors: b = R a.
  Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
  std::vector<Eigen::Vector3d> ua(a.size()), ub(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    const Eigen::Vector2d na = cam_.normalise(a[i].x(), a[i].y()), nb = cam_.normalise(b[i].x(), b[i].y());
    ua[i] = Eigen::Vector3d(na.x(), na.y(), 1).normalized();
    ub[i] = Eigen::Vector3d(nb.x(), nb.y(), 1).normalized();
    H += ub[i] * ua[i].transpose();
  }
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const double d = (svd.matrixU() * svd.matrixV().transpose()).determinant() > 0 ? 1.0 : -1.0;
  R = svd.matrixU() * Eigen::Vector3d(1, 1, d).asDiagonal() * svd.matrixV().transpose();
  // Most bearings must agree to within 2 px.
  const double tol = 2.0 / cam_.fx;
  std::size_t agree = 0;
  for (std::size_t i = 0; i < a.size(); ++i) agree += (R * ua[i] - ub[i]).norm() < tol ? 1 : 0;
  return agree >= 0.7 * static_cast<double>(a.size());
}

void MapBuilder::close_segment(bool use_last) {
  const Frame& f = use_last ? prev_ : cur_;
  std::vector<Eigen::Vector2d> a, b;
  std::vector<Point*> used;
  for (Point& pt : points_) {
    const bool ok = use_last ? pt.last_alive : pt.alive;
    if (!ok) continue;
    const WarpState& w = use_last ? pt.last : pt.cur;
    a.emplace_back(pt.key_xy.x(), pt.key_xy.y());
    b.emplace_back(w.x, w.y);
    used.push_back(&pt);
  }
  const RelativePose rp = p_.solver(cam_, a, b, p_.pose);
  KeyImage k;
  k.frame_index = f.index;
  k.timestamp_ns = f.timestamp_ns;
  k.grey = f.grey;
  k.odometry_distance_m = f.odometry_m;
  Segment seg;
  for (Point& pt : points_) pt.has_prior = false;
  Eigen::Matrix3d R_rot;
  if (!rp.ok && rotation_between(a, b, R_rot)) {
    // No parallax, but the bearings agree with a rotation: the robot turned on the spot. The
    // points go far away (30 baselines) along their bearings; no prior carries over.
    seg.rotation_only = true;
    const double far = 30.0 * last_baseline_units_;
    for (std::size_t i = 0; i < used.size(); ++i) {
      const Eigen::Vector2d na = cam_.normalise(a[i].x(), a[i].y());
      SegmentPoint sp;
      sp.a = a[i].cast<float>();
      sp.b = b[i].cast<float>();
      sp.X = (Eigen::Vector3d(na.x(), na.y(), 1.0).normalized() * far).cast<float>();
      seg.points.push_back(sp);
    }
    k.R_prev = R_rot.transpose();
    k.t_prev.setZero();
  } else if (!rp.ok) {
    // No usable geometry (too few points): the key image is kept, the segment has no points, and
    // the step is taken as straight ahead by the last baseline.
    ++stats_.failed_segments;
    k.t_prev = {0, 0, last_baseline_units_};
  } else {
    // The new segment's scale: the points it shares with the previous one have a depth there.
    std::vector<double> ratios;
    for (std::size_t i = 0; i < used.size(); ++i)
      if (rp.good[i] && used[i]->has_prior_before) ratios.push_back(used[i]->prior_X.norm() / rp.points[i].norm());
    double s = map_.segments.empty() ? 1.0 : last_baseline_units_;
    if (ratios.size() >= 5 && !map_.segments.empty()) s = median(ratios);
    for (std::size_t i = 0; i < used.size(); ++i) {
      if (!rp.good[i]) continue;
      SegmentPoint sp;
      sp.a = a[i].cast<float>();
      sp.b = b[i].cast<float>();
      sp.X = (rp.points[i] * s).cast<float>();
      seg.points.push_back(sp);
      used[i]->has_prior = true;
      used[i]->prior_X = rp.R * (rp.points[i] * s) + rp.t * s;  // in the new key image's frame
    }
    seg.reprojection_rms_px = rp.reprojection_rms_px;
    k.R_prev = rp.R.transpose();
    k.t_prev = -rp.R.transpose() * (rp.t * s);
    last_baseline_units_ = s;
  }
  map_.keys.push_back(std::move(k));
  map_.segments.push_back(std::move(seg));
}

void MapBuilder::start_key(const Frame& f, const ImagePyramid& pyr, bool from_last) {
  key_ = f;
  key_pyr_ = pyr;
  if (map_.keys.empty()) {
    KeyImage k;
    k.frame_index = f.index;
    k.timestamp_ns = f.timestamp_ns;
    k.grey = f.grey;
    k.odometry_distance_m = f.odometry_m;
    map_.keys.push_back(std::move(k));
  }
  // Points alive in the new key image keep their motion and their 3D prior; they are re-anchored
  // on their appearance there.
  double mvx = 0, mvy = 0;
  int nv = 0;
  std::size_t out = 0;
  for (std::size_t i = 0; i < points_.size(); ++i) {
    Point& pt = points_[i];
    const bool ok = from_last ? pt.last_alive : pt.alive;
    if (!ok) continue;
    const WarpState w = from_last ? pt.last : pt.cur;
    if (!tracker_.make_template(key_pyr_, w.x, w.y, pt.templ)) continue;
    pt.key_xy = {w.x, w.y};
    pt.has_prior_before = pt.has_prior;
    mvx += pt.vx;
    mvy += pt.vy;
    ++nv;
    if (out != i) points_[out] = pt;
    ++out;
  }
  points_.resize(out);
  existing_.clear();
  for (const Point& pt : points_) existing_.push_back({pt.key_xy.x(), pt.key_xy.y(), 0});
  const int budget = p_.harris.max_corners - static_cast<int>(points_.size());
  const auto corners = harris_.detect(key_pyr_, existing_, budget);
  for (const HarrisCorner& c : corners) {
    Point pt;
    if (!tracker_.make_template(key_pyr_, c.x, c.y, pt.templ)) continue;
    pt.key_xy = {c.x, c.y};
    pt.vx = nv > 0 ? static_cast<float>(mvx / nv) : 0.0F;
    pt.vy = nv > 0 ? static_cast<float>(mvy / nv) : 0.0F;
    points_.push_back(pt);
  }
  for (Point& pt : points_) {
    pt.cur = pt.last = {pt.key_xy.x(), pt.key_xy.y(), 1, 1, 0};
    pt.alive = pt.last_alive = true;
  }
  key_points_ = static_cast<int>(points_.size());
  alive_now_ = key_points_;
  frames_since_key_ = 0;
  keyed_this_frame_ = true;
}

void MapBuilder::finish() {
  // After step() the last frame is in prev_ and each point's `last`.
  if (key_.index < 0 || prev_.index == key_.index) return;
  std::swap(prev_, cur_);
  for (Point& pt : points_) {
    pt.cur = pt.last;
    pt.alive = pt.last_alive;
  }
  close_segment(false);
  std::swap(prev_, cur_);
  key_.index = -1;
}

}  // namespace robot::path_following
