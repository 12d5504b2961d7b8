#include "app/track_arm/track_arm_command.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "app/report/json_writer.hpp"
#include "app/track_arm/arm_recording.hpp"
#include "app/track_arm/track_arm_outputs.hpp"
#include "estimation/articulated_tracking/articulated_tracker.hpp"

namespace robot::app {

namespace {
constexpr double kDeg = M_PI / 180.0;
// Frames after which the link lengths are read and the "after convergence" error starts.
constexpr int kConvergenceFrames = 150;

int fail(const std::string& msg) {
  std::fprintf(stderr, "robot track-arm: %s\n", msg.c_str());
  return 2;
}

bool parse_number(const char* s, double& v) {
  char* end = nullptr;
  v = std::strtod(s, &end);
  return end && *end == '\0' && std::isfinite(v);
}

struct Options {
  std::string file, model, plot, out;
  int arm = 0;
  bool json = false;
  double link_length_error = 0, initial_error_deg = 0;
  bool lengths_unknown = false;
};

struct Stats {
  std::vector<double> se_per_joint;
  double se = 0, max_deg = 0, se_after = 0;
  int n = 0, n_after = 0, inside = 0;
  double max_during_occlusion = 0, max_during_self_occlusion = 0;
  int occlusion_frames = 0, self_occlusion_frames = 0;
  std::uint64_t occluded_feature_frames = 0, self_occluded_feature_frames = 0, used_features = 0;
  int healthy = 0;
  double step_ms = 0;
  std::vector<double> span_px;  // per frame: the larger side of the box around the arm's features
};
}  // namespace

int track_arm_command(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&](const char* what) -> const char* {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "robot track-arm: %s needs %s\n", a.c_str(), what);
        std::exit(2);
      }
      return argv[++i];
    };
    double v = 0;
    if (a == "--json") o.json = true;
    else if (a == "--arm") {
      if (!parse_number(next("an arm number"), v) || v < 0 || v > 100 || v != std::floor(v)) return fail("--arm takes an arm number (0, 1, ...)");
      o.arm = static_cast<int>(v);
    } else if (a == "--model") o.model = next("a model file");
    else if (a == "--plot") o.plot = next("a PNG file");
    else if (a == "--out") o.out = next("a directory");
    else if (a == "--link-length-error") {
      if (!parse_number(next("a fraction"), v) || v <= -0.9 || v > 5) return fail("--link-length-error takes a fraction (0.3: 30 % too long)");
      o.link_length_error = v;
      o.lengths_unknown = true;
    } else if (a == "--initial-error-deg") {
      if (!parse_number(next("degrees"), v) || std::abs(v) > 90) return fail("--initial-error-deg takes degrees (at most 90)");
      o.initial_error_deg = v;
    } else if (!a.empty() && a[0] == '-') return fail("unknown option " + a);
    else if (o.file.empty()) o.file = a;
    else return fail("one recording only (" + a + ")");
  }
  if (o.file.empty()) return fail("give a recording: robot track-arm FILE.mcap --arm N [--json]");

  ArmRecording rec;
  if (std::string err = load_arm_recording(o.file, o.arm, o.model, rec); !err.empty()) return fail(err);
  articulated::ArmModel model = rec.model;
  std::vector<double> true_lengths;
  for (const auto& l : model.links) true_lengths.push_back(l.length_m);
  if (o.lengths_unknown)
    for (auto& l : model.links) {
      l.length_m *= 1.0 + o.link_length_error;
      l.length_known = false;
    }
  articulated::TrackerParams params;
  if (o.initial_error_deg != 0) params.initial_sigma_rad = std::max(params.initial_sigma_rad, std::abs(o.initial_error_deg) * kDeg);
  articulated::ArticulatedTracker tracker;
  try {
    tracker.configure(model, params);
  } catch (const std::exception& e) {
    return fail(o.file + ": arm " + std::to_string(o.arm) + ": " + e.what());
  }
  if (!o.out.empty() && ::mkdir(o.out.c_str(), 0755) != 0 && errno != EEXIST) return fail(o.out + ": cannot create the directory");

  const int nj = model.joint_count();
  Stats st;
  st.se_per_joint.assign(static_cast<std::size_t>(nj), 0.0);
  std::vector<TrackedFrame> frames;
  std::vector<double> q_true;
  std::string problem;
  int frame_index = 0;
  bool started = false;
  std::string err = for_each_mono_image(o.file, [&](std::int64_t t, const std::uint8_t* px, int w, int h, int stride) {
    if (!problem.empty()) return;
    if (w != model.camera.width || h != model.camera.height) {
      problem = o.file + ": images are " + std::to_string(w) + "x" + std::to_string(h) + ", the model's camera " +
                std::to_string(model.camera.width) + "x" + std::to_string(model.camera.height);
      return;
    }
    if (!truth_at(rec.truth, t, q_true)) return;  // before the first truth sample
    if (!started) {
      // Start from the truth (plus the error asked for): the tracker follows, it does not search the picture.
      double q0[articulated::kMaxJoints] = {};
      for (int j = 0; j < nj; ++j) q0[j] = q_true[static_cast<std::size_t>(j)] + (j % 2 ? -1 : 1) * o.initial_error_deg * kDeg;
      tracker.reset(q0, nullptr, t);
      started = true;
    }
    const auto c0 = std::chrono::steady_clock::now();
    const articulated::ArmEstimate& e = tracker.step(px, stride, t);
    st.step_ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - c0).count();
    ++frame_index;
    TrackedFrame f;
    f.t_s = 1e-9 * static_cast<double>(t - rec.truth.front().t_ns);
    double worst = 0;
    bool all_inside = true;
    for (int j = 0; j < nj; ++j) {
      const auto ju = static_cast<std::size_t>(j);
      f.q_rad.push_back(e.q_rad[ju]);
      f.q_sigma_rad.push_back(e.q_sigma_rad[ju]);
      f.truth_rad.push_back(q_true[ju]);
      const double d = std::remainder(e.q_rad[ju] - q_true[ju], 2 * M_PI) / kDeg;
      st.se_per_joint[ju] += d * d;
      st.se += d * d;
      worst = std::max(worst, std::abs(d));
      if (frame_index > kConvergenceFrames) st.se_after += d * d;
      all_inside = all_inside && std::abs(d) * kDeg <= 3.0 * e.q_sigma_rad[ju];
    }
    for (int l = 0; l < model.link_count(); ++l)
      if (tracker.length_state(l) >= 0) {
        f.length_m.push_back(e.length_m[static_cast<std::size_t>(l)]);
        f.length_sigma_m.push_back(e.length_sigma_m[static_cast<std::size_t>(l)]);
        f.length_truth_m.push_back(true_lengths[static_cast<std::size_t>(l)]);
      }
    {
      double x0 = 1e9, x1 = -1e9, y0 = 1e9, y1 = -1e9;
      for (const auto& ob : tracker.observations()) {
        if (!ob.on_screen) continue;
        x0 = std::min(x0, ob.predicted_px.x());
        x1 = std::max(x1, ob.predicted_px.x());
        y0 = std::min(y0, ob.predicted_px.y());
        y1 = std::max(y1, ob.predicted_px.y());
      }
      if (x1 >= x0) st.span_px.push_back(std::max(x1 - x0, y1 - y0));
    }
    f.visible = e.visible;
    f.self_occluded = e.self_occluded;
    f.occluded = e.occluded;
    f.used = e.used;
    ++st.n;
    if (frame_index > kConvergenceFrames) ++st.n_after;
    st.inside += all_inside;
    st.max_deg = std::max(st.max_deg, worst);
    st.healthy += e.healthy;
    st.used_features += static_cast<std::uint64_t>(e.used);
    st.occluded_feature_frames += static_cast<std::uint64_t>(e.occluded);
    st.self_occluded_feature_frames += static_cast<std::uint64_t>(e.self_occluded);
    if (e.occluded > 0) {
      ++st.occlusion_frames;
      st.max_during_occlusion = std::max(st.max_during_occlusion, worst);
    }
    if (e.self_occluded > 0) {
      ++st.self_occlusion_frames;
      st.max_during_self_occlusion = std::max(st.max_during_self_occlusion, worst);
    }
    frames.push_back(std::move(f));
    if (!o.out.empty()) {
      char name[64], cap[160];
      std::snprintf(name, sizeof name, "/frame_%04d.png", frame_index);
      std::snprintf(cap, sizeof cap, "t %.2f s  worst joint error %.2f deg  features used %d, occluded %d, self-occluded %d", frames.back().t_s,
                    worst, e.used, e.occluded, e.self_occluded);
      if (std::string perr = write_annotated_frame(o.out + name, px, w, h, stride, tracker.observations(), cap); !perr.empty()) problem = perr;
    }
  });
  if (!err.empty()) return fail(err);
  if (!problem.empty()) return fail(problem);
  if (st.n == 0) return fail(o.file + ": no image lies within the recorded joint angles");
  if (!o.plot.empty())
    if (std::string perr = write_state_plot(o.plot, frames, model.name + ": " + o.file); !perr.empty()) return fail(perr);

  // Link lengths after the convergence frames (or at the end of a shorter recording).
  const TrackedFrame& at = frames[static_cast<std::size_t>(std::min<int>(kConvergenceFrames, st.n) - 1)];
  JsonWriter j;
  j.begin_object();
  j.value("file", o.file);
  j.value("arm", o.arm);
  j.value("joints", nj);
  j.value("features", model.feature_count());
  j.value("frames", st.n);
  j.value("initial_error_deg", o.initial_error_deg);
  j.value("link_length_error", o.link_length_error);
  j.value("joint_rms_error_deg", std::sqrt(st.se / (nj * st.n)));
  j.begin_array("joint_rms_error_deg_per_joint");
  for (double s : st.se_per_joint) j.value(nullptr, std::sqrt(s / st.n));
  j.end_array();
  j.value("joint_max_error_deg", st.max_deg);
  j.value("convergence_frames", kConvergenceFrames);
  if (st.n_after > 0) j.value("joint_rms_error_deg_after_convergence", std::sqrt(st.se_after / (nj * st.n_after)));
  else j.null("joint_rms_error_deg_after_convergence");
  j.value("nees_within_3sigma_fraction", static_cast<double>(st.inside) / st.n);
  j.value("occluded_feature_frames", st.occluded_feature_frames);
  j.value("self_occluded_feature_frames", st.self_occluded_feature_frames);
  j.value("frames_with_external_occlusion", st.occlusion_frames);
  j.value("frames_with_self_occlusion", st.self_occlusion_frames);
  j.value("joint_max_error_deg_during_external_occlusion", st.max_during_occlusion);
  j.value("joint_max_error_deg_during_self_occlusion", st.max_during_self_occlusion);
  j.value("features_used_per_frame", static_cast<double>(st.used_features) / st.n);
  j.value("healthy_fraction", static_cast<double>(st.healthy) / st.n);
  j.value("ms_per_frame", st.step_ms / st.n);
  if (!st.span_px.empty()) {
    std::sort(st.span_px.begin(), st.span_px.end());
    j.value("arm_span_px_min", st.span_px.front());
    j.value("arm_span_px_median", st.span_px[st.span_px.size() / 2]);
    j.value("arm_span_px_max", st.span_px.back());
  }
  j.begin_array("link_length_m");
  for (double v : at.length_m) j.value(nullptr, v);
  j.end_array();
  j.begin_array("link_length_error_fraction");
  for (std::size_t l = 0; l < at.length_m.size(); ++l) j.value(nullptr, std::abs(at.length_m[l] - at.length_truth_m[l]) / at.length_truth_m[l]);
  j.end_array();
  j.end_object();
  if (o.json) {
    std::printf("%s\n", j.line().c_str());
  } else {
    std::printf("robot track-arm: %s arm %d, %d frames: joint RMS %.2f deg (max %.2f), within 3 sigma %.1f %%, %.2f ms/frame\n",
                o.file.c_str(), o.arm, st.n, std::sqrt(st.se / (nj * st.n)), st.max_deg, 100.0 * st.inside / st.n, st.step_ms / st.n);
  }
  return 0;
}

}  // namespace robot::app
