#include "app/robotd/pipelines/person_following/follow_report.hpp"

#include <algorithm>
#include <cmath>

#include "app/report/canvas.hpp"

namespace robot::app {

namespace {

struct Pose {
  double x = 0, y = 0, yaw = 0;
};

// The true robot pose at t from the trajectory log (nearest sample at or before t).
bool true_pose_at(const TrajectoryLog& log, std::int64_t t, Pose& p) {
  std::size_t lo = 0, hi = log.size();
  if (hi == 0) return false;
  while (hi - lo > 1) {
    const std::size_t mid = (lo + hi) / 2;
    if (log.at(mid).timestamp_ns <= t) lo = mid;
    else hi = mid;
  }
  const TrajectorySample& s = log.at(lo);
  if (!s.has_truth) return false;
  p = {s.true_x_m, s.true_y_m, s.true_yaw_rad};
  return true;
}

void plot(const std::string& path, const TrajectoryLog& traj, const sim::Actors& actors, const std::vector<FollowFrame>& log, double desired,
          std::int64_t start_ns) {
  const int W = 900, H = 420;
  Canvas c(W, H);
  // Left: paths in the world; right: distance over time.
  double xmin = 1e9, xmax = -1e9, ymin = 1e9, ymax = -1e9;
  auto grow = [&](double x, double y) { xmin = std::min(xmin, x), xmax = std::max(xmax, x), ymin = std::min(ymin, y), ymax = std::max(ymax, y); };
  const double t_end = traj.size() ? 1e-9 * static_cast<double>(traj.at(traj.size() - 1).timestamp_ns - start_ns) : 1.0;
  for (std::size_t i = 0; i < traj.size(); ++i) grow(traj.at(i).true_x_m, traj.at(i).true_y_m);
  for (std::size_t k = 0; k < actors.people(); ++k)
    for (double t = 0; t <= t_end; t += 0.2) {
      const auto s = actors.person(k, t);
      grow(s.x_m, s.y_m);
    }
  xmin -= 0.5, xmax += 0.5, ymin -= 0.5, ymax += 0.5;
  const double s = std::min(400.0 / (xmax - xmin), 360.0 / (ymax - ymin));
  auto px = [&](double x) { return 20 + (x - xmin) * s; };
  auto py = [&](double y) { return 390 - (y - ymin) * s; };
  c.text(20, 6, "paths: robot (blue), followed person (green), other person (orange), tracked (dots)", {0, 0, 0});
  const Rgb colours[3] = {{30, 150, 30}, {230, 130, 20}, {120, 120, 120}};
  for (std::size_t k = 0; k < actors.people(); ++k) {
    double lx = 0, ly = 0;
    for (double t = 0; t <= t_end; t += 0.1) {
      const auto st = actors.person(k, t);
      if (t > 0) c.line(px(lx), py(ly), px(st.x_m), py(st.y_m), colours[std::min<std::size_t>(k, 2)], 2);
      lx = st.x_m, ly = st.y_m;
    }
  }
  for (std::size_t i = 1; i < traj.size(); ++i)
    c.line(px(traj.at(i - 1).true_x_m), py(traj.at(i - 1).true_y_m), px(traj.at(i).true_x_m), py(traj.at(i).true_y_m), {30, 60, 220}, 2);
  for (const FollowFrame& f : log) {
    Pose p;
    if (!f.healthy || !true_pose_at(traj, f.timestamp_ns, p)) continue;
    const double wx = p.x + std::cos(p.yaw) * f.x_base_m - std::sin(p.yaw) * f.y_base_m;
    const double wy = p.y + std::sin(p.yaw) * f.x_base_m + std::cos(p.yaw) * f.y_base_m;
    c.dot(px(wx), py(wy), 1, {200, 30, 30});
  }
  // Distance panel.
  const int x0 = 470, x1 = 880, y0 = 40, y1 = 390;
  c.text(x0, 6, "distance to the followed person (m) over time (s); desired dashed", {0, 0, 0});
  c.line(x0, y1, x1, y1, {0, 0, 0});
  c.line(x0, y0, x0, y1, {0, 0, 0});
  const double dmax = 5.0;
  auto tx = [&](double t) { return x0 + (x1 - x0) * t / std::max(t_end, 1.0); };
  auto dy = [&](double d) { return y1 - (y1 - y0) * std::clamp(d, 0.0, dmax) / dmax; };
  c.line(x0, dy(desired), x1, dy(desired), {120, 120, 120}, 1, 6);
  for (int m = 1; m <= 5; ++m) c.text(x0 - 14, static_cast<int>(dy(m)) - 3, std::to_string(m), {0, 0, 0});
  double lt = -1, ld = 0;
  for (std::size_t i = 0; i < traj.size(); i += 5) {
    const TrajectorySample& sm = traj.at(i);
    const double t = 1e-9 * static_cast<double>(sm.timestamp_ns - start_ns);
    const auto st = actors.person(0, t);
    const double d = std::hypot(st.x_m - sm.true_x_m, st.y_m - sm.true_y_m);
    if (lt >= 0) c.line(tx(lt), dy(ld), tx(t), dy(d), {30, 60, 220}, 2);
    lt = t, ld = d;
  }
  write_png(path, c);
}

}  // namespace

void write_follow_report(JsonWriter& j, const ReportView& view, const FollowReportInputs& in) {
  // The actors move on scenario time: the clock's reading less the scenario's start (0 in lockstep).
  const std::int64_t start_ns = view.scenario_start_ns;
  const std::vector<FollowFrame>& log = *in.log;
  j.begin_object("follow");
  j.value("frames", in.frames);
  double tracking_s = 0, lost_s = 0, prev_t = -1;
  bool acquired = false;
  std::uint64_t healthy = 0, occluded = 0, rejected = 0;
  for (const FollowFrame& f : log) {
    occluded += f.occluded;
    rejected += f.rejected;
    const double t = 1e-9 * static_cast<double>(f.timestamp_ns - start_ns);
    const double dt = prev_t < 0 ? 0.0 : t - prev_t;
    prev_t = t;
    acquired = acquired || f.state == moving_objects::TrackState::Tracking;
    if (f.state == moving_objects::TrackState::Tracking) tracking_s += dt;
    else if (acquired) lost_s += dt;  // after the first acquisition, every frame not tracking
    healthy += f.healthy;
  }
  j.value("healthy_frames", healthy);
  j.value("occluded_frames", occluded);
  j.value("identity_rejected_frames", rejected);
  j.value("tracking_s", tracking_s);
  j.value("target_lost_s", lost_s);
  if (in.corridor) {
    // The corridor ranger feeding the obstacle stop: frames it ran, found nothing trustworthy on, and
    // the nearest thing it saw ahead (forward from base_link).
    j.begin_object("corridor");
    j.value("frames", in.corridor->frames);
    j.value("unhealthy_frames", in.corridor->unhealthy);
    j.value("obstacle_frames", in.corridor->found);
    if (in.corridor->found) j.value("nearest_m", in.corridor->nearest_m);
    else j.null("nearest_m");
    j.end_object();
  } else {
    j.null("corridor");
  }
  if (!view.trajectory || !in.actors || in.actors->people() == 0 || view.trajectory->size() == 0) {
    j.null("distance_rms_error_m").null("min_distance_m").null("track_error_m").null("wrong_target_s").null("crossing_in_view_s").null("person_contacts");
    j.end_object();
    return;
  }
  const TrajectoryLog& traj = *view.trajectory;
  const double desired = in.params->follower.desired_distance_m;
  double se = 0, min_d = 1e9, contact_s = 0, prev = -1;
  std::size_t n = 0;
  int contacts = 0;
  bool touching = false;
  for (std::size_t i = 0; i < traj.size(); ++i) {
    const TrajectorySample& s = traj.at(i);
    if (!s.has_truth) continue;
    const double t = 1e-9 * static_cast<double>(s.timestamp_ns - start_ns);
    const auto p0 = in.actors->person(0, t);
    const double d = std::hypot(p0.x_m - s.true_x_m, p0.y_m - s.true_y_m);
    min_d = std::min(min_d, d);
    if (t > 5.0) {
      se += (d - desired) * (d - desired);
      ++n;
    }
    bool touch = false;
    for (std::size_t k = 0; k < in.actors->people(); ++k) {
      const auto pk = in.actors->person(k, t);
      touch = touch || std::hypot(pk.x_m - s.true_x_m, pk.y_m - s.true_y_m) < in.footprint_radius_m + in.person_radius_m;
    }
    if (touch && !touching) ++contacts;
    if (touch && prev >= 0) contact_s += t - prev;
    touching = touch;
    prev = t;
  }
  j.value("distance_rms_error_m", n ? std::sqrt(se / static_cast<double>(n)) : 0.0);
  j.value("min_distance_m", min_d);
  // The tracked position (the robot's true pose carrying the base-frame estimate) against the true
  // one, on the frames the estimate is healthy; on the wrong person when nearer the other one.
  std::vector<double> errs;
  errs.reserve(log.size());
  double wrong_s = 0;
  prev_t = -1;
  for (const FollowFrame& f : log) {
    const double t = 1e-9 * static_cast<double>(f.timestamp_ns - start_ns);
    const double dt = prev_t < 0 ? 0.0 : t - prev_t;
    prev_t = t;
    Pose p;
    if (!f.healthy || !true_pose_at(traj, f.timestamp_ns, p)) continue;
    const double wx = p.x + std::cos(p.yaw) * f.x_base_m - std::sin(p.yaw) * f.y_base_m;
    const double wy = p.y + std::sin(p.yaw) * f.x_base_m + std::cos(p.yaw) * f.y_base_m;
    const auto p0 = in.actors->person(0, t);
    const double e0 = std::hypot(wx - p0.x_m, wy - p0.y_m);
    errs.push_back(e0);
    for (std::size_t k = 1; k < in.actors->people(); ++k) {
      const auto pk = in.actors->person(k, t);
      if (std::hypot(wx - pk.x_m, wy - pk.y_m) < e0) {
        wrong_s += dt;
        break;
      }
    }
  }
  if (errs.empty()) j.null("track_error_m");
  else {
    std::nth_element(errs.begin(), errs.begin() + static_cast<std::ptrdiff_t>(errs.size() / 2), errs.end());
    j.value("track_error_m", errs[errs.size() / 2]);
  }
  j.value("wrong_target_s", wrong_s);
  // The crossing, from the ground truth alone: the time another person was inside the camera's
  // horizontal view and nearer the camera than the followed person (who was in view too), the part
  // of it they covered the followed person (their discs overlapping in bearing), and the smallest
  // bearing between the two meanwhile. Zero means no one crossed in view: wrong_target_s = 0 then
  // shows nothing about a crossing.
  double in_view_s = 0, occluding_s = 0, min_sep = 1e9;
  prev = -1;
  for (std::size_t i = 0; i < traj.size(); ++i) {
    const TrajectorySample& s = traj.at(i);
    if (!s.has_truth) continue;
    const double t = 1e-9 * static_cast<double>(s.timestamp_ns - start_ns);
    const double dt = prev < 0 ? 0.0 : t - prev;
    prev = t;
    const double c = std::cos(s.true_yaw_rad), sn = std::sin(s.true_yaw_rad);
    const double camx = s.true_x_m + c * in.camera_x_m - sn * in.camera_y_m, camy = s.true_y_m + sn * in.camera_x_m + c * in.camera_y_m;
    const double axis = s.true_yaw_rad + in.camera_yaw_rad;
    auto seen = [&](double x, double y, double& range, double& bearing) {
      range = std::hypot(x - camx, y - camy);
      bearing = std::remainder(std::atan2(y - camy, x - camx) - axis, 2 * M_PI);
      return std::abs(bearing) < in.camera_half_fov_rad;
    };
    const auto p0 = in.actors->person(0, t);
    double r0 = 0, b0 = 0;
    if (!seen(p0.x_m, p0.y_m, r0, b0)) continue;
    bool crossing = false, covering = false;
    for (std::size_t k = 1; k < in.actors->people(); ++k) {
      const auto pk = in.actors->person(k, t);
      double rk = 0, bk = 0;
      if (!seen(pk.x_m, pk.y_m, rk, bk) || rk >= r0) continue;
      crossing = true;
      const double sep = std::abs(bk - b0);
      min_sep = std::min(min_sep, sep);
      covering = covering || sep < std::asin(std::min(1.0, in.person_radius_m / rk)) + std::asin(std::min(1.0, in.person_radius_m / r0));
    }
    if (crossing) in_view_s += dt;
    if (covering) occluding_s += dt;
  }
  j.value("crossing_in_view_s", in_view_s);
  j.value("crossing_occluding_s", occluding_s);
  if (min_sep < 1e9) j.value("crossing_min_separation_deg", min_sep * 180.0 / M_PI);
  else j.null("crossing_min_separation_deg");
  j.value("person_contacts", contacts);
  j.value("person_contact_s", contact_s);
  if (!view.report_dir.empty()) {
    plot(view.report_dir + "/follow.png", traj, *in.actors, log, desired, start_ns);
    j.value("plot", "follow.png");
  }
  j.end_object();
}

}  // namespace robot::app
