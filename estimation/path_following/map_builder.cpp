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
  cur_pyr_ = key_pyr_;
  const auto n = static_cast<std::size_t>(p.harris.max_corners);
  const auto pixels = static_cast<std::size_t>(cam.width) * static_cast<std::size_t>(cam.height);
  points_.clear();
  points_.reserve(n);
  existing_.reserve(n);
  for (auto* v : {&a_, &b_}) v->reserve(n);
  for (auto* v : {&scales_, &disp_, &ratios_}) v->reserve(n);
  for (auto* v : {&ua_, &ub_}) v->reserve(n);
  used_.reserve(n);
  rp_.reserve(n);
  cur_ = last_ = cand_ = {};
  for (Frame* f : {&cur_, &last_, &cand_}) f->grey.assign(pixels, 0);
  map_ = {};
  map_.camera = cam;
  const auto keys = static_cast<std::size_t>(std::max(p.max_key_images, 1));
  map_.keys.reserve(keys);
  map_.segments.reserve(keys);
  grey_pool_.assign(keys, {});
  for (auto& g : grey_pool_) g.resize(pixels);
  points_pool_.assign(keys, {});
  for (auto& s : points_pool_) s.reserve(n);
  stats_ = {};
  have_cand_ = false;
  key_points_ = established_ = alive_now_ = frames_since_key_ = 0;
  key_index_ = -1;
  last_baseline_units_ = 1.0;
}

void MapBuilder::track_frame(bool add_velocity) {
  alive_now_ = 0;
  for (Point& pt : points_) {
    pt.alive = false;
    if (!pt.last_alive) continue;
    WarpState guess = pt.last;
    if (add_velocity) {
      guess.x += pt.vx;
      guess.y += pt.vy;
      guess.scale *= pt.vs;
    }
    const TrackResult r = tracker_.track(cur_pyr_, pt.templ, guess);
    if (!r.ok()) continue;
    pt.cur = r.warp;
    pt.alive = true;
    ++alive_now_;
  }
}

void MapBuilder::gather(bool from_candidate) {
  a_.clear();
  b_.clear();
  used_.clear();
  scales_.clear();
  disp_.clear();
  for (std::size_t i = 0; i < points_.size(); ++i) {
    const Point& pt = points_[i];
    if (!(from_candidate ? pt.cand_alive : pt.alive)) continue;
    const WarpState& w = from_candidate ? pt.cand : pt.cur;
    a_.emplace_back(pt.key_xy.x(), pt.key_xy.y());
    b_.emplace_back(w.x, w.y);
    used_.push_back(static_cast<int>(i));
    scales_.push_back(w.scale);
    disp_.push_back(std::hypot(w.x - pt.key_xy.x(), w.y - pt.key_xy.y()));
  }
}

MapBuilder::Geometry MapBuilder::evaluate_geometry(double& median_scale) {
  gather(false);
  median_scale = median(scales_);
  if (a_.size() < 8 || median(disp_) < p_.min_parallax_px) return Geometry::None;
  p_.solver(cam_, a_, b_, p_.pose, rp_);
  if (rp_.ok) {
    if (rp_.reprojection_rms_px > p_.max_reprojection_px) return Geometry::Poor;
    if (rp_.good_points >= p_.min_segment_points) return Geometry::Good;
  }
  const bool usable = rp_.ok;
  // No parallax worth the name, but the bearings agree with a rotation: a turn on the spot.
  Eigen::Matrix3d R;
  if (rotation_between(R) && turned_on_spot(R)) return Geometry::Rotation;
  if (usable) return Geometry::Usable;
  return rp_.ok ? Geometry::Poor : Geometry::None;
}

void MapBuilder::remember_candidate() {
  std::memcpy(cand_.grey.data(), cur_.grey.data(), cur_.grey.size());
  cand_.index = cur_.index;
  cand_.timestamp_ns = cur_.timestamp_ns;
  cand_.odometry_m = cur_.odometry_m;
  for (Point& pt : points_) {
    pt.cand = pt.cur;
    pt.cand_alive = pt.alive;
  }
  have_cand_ = true;
}

void MapBuilder::step(const std::uint8_t* grey, int stride, std::int64_t frame_index, std::int64_t timestamp_ns,
                      double odometry_distance_m) {
  for (int y = 0; y < cam_.height; ++y)
    std::memcpy(cur_.grey.data() + static_cast<std::ptrdiff_t>(y) * cam_.width, grey + static_cast<std::ptrdiff_t>(y) * stride,
                static_cast<std::size_t>(cam_.width));
  cur_.index = frame_index;
  cur_.timestamp_ns = timestamp_ns;
  cur_.odometry_m = odometry_distance_m;
  cur_pyr_.build(cur_.grey.data(), cam_.width);
  ++stats_.frames;
  keyed_this_frame_ = false;
  if (key_index_ < 0) {
    map_.keys.push_back(new_key_image(cur_));
    start_key_here();
  } else {
    track_frame(true);
    ++frames_since_key_;
    if (frames_since_key_ == 1) established_ = alive_now_;
    double median_scale = 1;
    const Geometry g = evaluate_geometry(median_scale);
    const bool best = g == Geometry::Good || g == Geometry::Rotation;
    // A usable frame is remembered only while no good one has been seen since the key image.
    const bool good = best || (g == Geometry::Usable && !cand_good_);
    // Too few survivors: relative to the points established in the key image, and in absolute
    // terms only where the view offers more (sky and distant ground have few points to begin with).
    const double floor_points = std::min<double>(p_.min_points, 0.6 * established_);
    const bool few = alive_now_ < std::max<double>(floor_points, p_.min_survival * established_);
    const bool close = median_scale > p_.max_scale_change;
    const bool error = g == Geometry::Poor && rp_.reprojection_rms_px > p_.max_reprojection_px;
    const bool limit = p_.max_frames_between_keys > 0 && frames_since_key_ >= p_.max_frames_between_keys;
    const bool due = few || close || error || limit;
    // A segment closes on a frame that still met every criterion, so the candidate is taken
    // before the criteria are checked -- unless the key image is already overdue (bridging).
    if (good && (!due || !have_cand_)) {
      remember_candidate();
      cand_good_ = best;
    }
    if (due) {
      if (have_cand_ || alive_now_ < 8 || limit) {
        stats_.keys_for_survival += few ? 1 : 0;
        stats_.keys_for_scale += !few && close ? 1 : 0;
        stats_.keys_for_reprojection += !few && !close && error ? 1 : 0;
        stats_.keys_for_frame_limit += !few && !close && !error && limit ? 1 : 0;
      }
      if (have_cand_ && cand_.index == cur_.index) {
        close_segment(cur_, false);
        start_key_here();
      } else if (have_cand_) {
        close_segment(cand_, true);
        start_key_at_candidate();
      } else if (alive_now_ < 8 || limit) {
        // Nothing left to build on: the segment closes here without points.
        close_segment(cur_, false);
        start_key_here();
      } else {
        ++stats_.bridged_frames;  // kept: the first frame with good geometry closes the segment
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
  std::swap(last_, cur_);
}

bool MapBuilder::rotation_between(Eigen::Matrix3d& R) {
  const std::size_t n = a_.size();
  if (n < 8) return false;
  // Kabsch on the bearing vectors: b = R a.
  Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
  ua_.resize(n);
  ub_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d na = cam_.normalise(a_[i].x(), a_[i].y()), nb = cam_.normalise(b_[i].x(), b_[i].y());
    ua_[i] = Eigen::Vector3d(na.x(), na.y(), 1).normalized();
    ub_[i] = Eigen::Vector3d(nb.x(), nb.y(), 1).normalized();
    H += ub_[i] * ua_[i].transpose();
  }
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const double d = (svd.matrixU() * svd.matrixV().transpose()).determinant() > 0 ? 1.0 : -1.0;
  R = svd.matrixU() * Eigen::Vector3d(1, 1, d).asDiagonal() * svd.matrixV().transpose();
  // Most bearings must agree to within 2 px.
  const double tol = 2.0 / cam_.fx;
  std::size_t agree = 0;
  for (std::size_t i = 0; i < n; ++i) agree += (R * ua_[i] - ub_[i]).norm() < tol ? 1 : 0;
  return agree >= 0.7 * static_cast<double>(n);
}

KeyImage MapBuilder::new_key_image(const Frame& f) {
  KeyImage k;
  k.frame_index = f.index;
  k.timestamp_ns = f.timestamp_ns;
  k.odometry_distance_m = f.odometry_m;
  if (!grey_pool_.empty()) {
    k.grey = std::move(grey_pool_.back());
    grey_pool_.pop_back();
    std::memcpy(k.grey.data(), f.grey.data(), f.grey.size());
  } else {
    ++stats_.keys_beyond_capacity;
    k.grey = f.grey;
  }
  return k;
}

Segment MapBuilder::new_segment() {
  Segment s;
  if (!points_pool_.empty()) {
    s.points = std::move(points_pool_.back());
    points_pool_.pop_back();
    s.points.clear();
  }
  return s;
}

bool MapBuilder::turned_on_spot(const Eigen::Matrix3d& R) const {
  return is_turn_on_spot(R, p_.min_rotation_deg * M_PI / 180.0, p_.min_turn_axis_vertical);
}

void MapBuilder::close_segment(const Frame& f, bool from_candidate) {
  gather(from_candidate);
  p_.solver(cam_, a_, b_, p_.pose, rp_);
  KeyImage k = new_key_image(f);
  Segment seg = new_segment();
  for (Point& pt : points_) pt.has_prior = false;
  Eigen::Matrix3d R_rot;
  if (!rp_.ok && rotation_between(R_rot) &&
      (turned_on_spot(R_rot) || Eigen::AngleAxisd(R_rot).angle() < p_.standstill_rotation_deg * M_PI / 180.0)) {
    // No parallax, but the bearings agree with a rotation: the robot turned on the spot. The
    // points go far away (30 baselines) along their bearings; no prior carries over.
    seg.rotation_only = true;
    ++stats_.rotation_segments;
    const double far = 30.0 * last_baseline_units_;
    for (std::size_t i = 0; i < used_.size(); ++i) {
      SegmentPoint sp;
      sp.a = a_[i].cast<float>();
      sp.b = b_[i].cast<float>();
      sp.X = (ua_[i] * far).cast<float>();
      seg.points.push_back(sp);
    }
    k.R_prev = R_rot.transpose();
    k.t_prev.setZero();
  } else if (!rp_.ok) {
    // No usable geometry (too few points): the key image is kept, the segment has no points, and
    // the step is taken as straight ahead by the last baseline.
    ++stats_.failed_segments;
    k.t_prev = {0, 0, last_baseline_units_};
  } else {
    // The new segment's scale: the points it shares with the previous one have a depth there.
    ratios_.clear();
    for (std::size_t i = 0; i < used_.size(); ++i) {
      const Point& pt = points_[static_cast<std::size_t>(used_[i])];
      if (rp_.good[i] && pt.has_prior_before) ratios_.push_back(pt.prior_X.norm() / rp_.points[i].norm());
    }
    double s = map_.segments.empty() ? 1.0 : last_baseline_units_;
    if (ratios_.size() >= 5 && !map_.segments.empty()) s = median(ratios_);
    for (std::size_t i = 0; i < used_.size(); ++i) {
      if (!rp_.good[i]) continue;
      Point& pt = points_[static_cast<std::size_t>(used_[i])];
      SegmentPoint sp;
      sp.a = a_[i].cast<float>();
      sp.b = b_[i].cast<float>();
      sp.X = (rp_.points[i] * s).cast<float>();
      seg.points.push_back(sp);
      pt.has_prior = true;
      pt.prior_X = rp_.R * (rp_.points[i] * s) + rp_.t * s;  // in the new key image's frame
    }
    seg.reprojection_rms_px = rp_.reprojection_rms_px;
    k.R_prev = rp_.R.transpose();
    k.t_prev = -rp_.R.transpose() * (rp_.t * s);
    last_baseline_units_ = s;
  }
  map_.keys.push_back(std::move(k));
  map_.segments.push_back(std::move(seg));
}

void MapBuilder::detect_new_points(float vx, float vy) {
  existing_.clear();
  for (const Point& pt : points_) existing_.push_back({pt.key_xy.x(), pt.key_xy.y(), 0});
  const int budget = p_.harris.max_corners - static_cast<int>(points_.size());
  const auto corners = harris_.detect(key_pyr_, existing_, budget);
  for (const HarrisCorner& c : corners) {
    Point pt;
    if (!tracker_.make_template(key_pyr_, c.x, c.y, pt.templ)) continue;
    pt.key_xy = {c.x, c.y};
    pt.vx = vx;
    pt.vy = vy;
    points_.push_back(pt);
  }
  key_points_ = static_cast<int>(points_.size());
  have_cand_ = cand_good_ = false;
  keyed_this_frame_ = true;
}

void MapBuilder::start_key_here() {
  // The current frame is the key image: its pyramid becomes the key's (the frame's is rebuilt
  // with the next one).
  std::swap(key_pyr_, cur_pyr_);
  key_index_ = cur_.index;
  double mvx = 0, mvy = 0;
  int nv = 0;
  std::size_t out = 0;
  for (std::size_t i = 0; i < points_.size(); ++i) {
    Point& pt = points_[i];
    if (!pt.alive || !tracker_.make_template(key_pyr_, pt.cur.x, pt.cur.y, pt.templ)) continue;
    pt.key_xy = {pt.cur.x, pt.cur.y};
    pt.has_prior_before = pt.has_prior;
    mvx += pt.vx;
    mvy += pt.vy;
    ++nv;
    if (out != i) points_[out] = pt;
    ++out;
  }
  points_.resize(out);
  detect_new_points(nv > 0 ? static_cast<float>(mvx / nv) : 0.0F, nv > 0 ? static_cast<float>(mvy / nv) : 0.0F);
  for (Point& pt : points_) {
    pt.cur = pt.last = {pt.key_xy.x(), pt.key_xy.y(), 1, 1, 0};
    pt.alive = pt.last_alive = true;
  }
  established_ = alive_now_ = key_points_;
  frames_since_key_ = 0;
}

void MapBuilder::start_key_at_candidate() {
  // The candidate frame (a few frames back) is the key image; the points are re-anchored on
  // their appearance there and tracked into the current frame afresh.
  key_pyr_.build(cand_.grey.data(), cam_.width);
  key_index_ = cand_.index;
  double mvx = 0, mvy = 0, dx = 0, dy = 0;
  int nv = 0, nd = 0;
  std::size_t out = 0;
  for (std::size_t i = 0; i < points_.size(); ++i) {
    Point& pt = points_[i];
    if (!pt.cand_alive || !tracker_.make_template(key_pyr_, pt.cand.x, pt.cand.y, pt.templ)) continue;
    pt.key_xy = {pt.cand.x, pt.cand.y};
    pt.has_prior_before = pt.has_prior;
    mvx += pt.vx;
    mvy += pt.vy;
    ++nv;
    if (pt.alive) {
      dx += pt.cur.x - pt.cand.x;
      dy += pt.cur.y - pt.cand.y;
      ++nd;
    }
    if (out != i) points_[out] = pt;
    ++out;
  }
  points_.resize(out);
  const std::size_t old_points = points_.size();
  detect_new_points(nv > 0 ? static_cast<float>(mvx / nv) : 0.0F, nv > 0 ? static_cast<float>(mvy / nv) : 0.0F);
  // Where to look in the current frame: where the point is tracked now (its scale now relative to
  // the candidate's), else shifted with the others since the candidate.
  if (nd > 0) {
    dx /= nd;
    dy /= nd;
  }
  for (std::size_t i = 0; i < points_.size(); ++i) {
    Point& pt = points_[i];
    if (i < old_points && pt.alive) pt.last = {pt.cur.x, pt.cur.y, pt.cur.scale / pt.cand.scale, 1, 0};
    else pt.last = {pt.key_xy.x() + static_cast<float>(dx), pt.key_xy.y() + static_cast<float>(dy), 1, 1, 0};
    pt.last_alive = true;
    pt.cand_alive = false;
  }
  track_frame(false);
  frames_since_key_ = static_cast<int>(cur_.index - key_index_);
  established_ = alive_now_;
}

void MapBuilder::finish() {
  // After step() the last frame is in last_ and each point's `last`.
  if (key_index_ < 0 || last_.index == key_index_) return;
  if (have_cand_) {
    close_segment(cand_, true);
  } else {
    for (Point& pt : points_) {
      pt.cur = pt.last;
      pt.alive = pt.last_alive;
    }
    close_segment(last_, false);
  }
  key_index_ = -1;
}

}  // namespace robot::path_following
