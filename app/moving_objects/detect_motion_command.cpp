// robot detect-motion VIDEO|DIR|FILE.mcap: the moving-object detection of the library on every
// frame -- ego-motion homography (identity for a still camera, estimated anyway), motion mask,
// merged blobs as detections, the particle filter on the largest walker -- with per-frame
// detections in the JSON and, with --out, the frames annotated (mask in red, detections in green,
// particles in yellow, the estimate in blue) as a video (.mp4/.avi) or PNGs in a directory.
#include <sys/stat.h>

#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "app/moving_objects/frame_source.hpp"
#include "app/moving_objects/moving_objects_commands.hpp"
#include "app/moving_objects/tool_input.hpp"
#include "app/report/json_writer.hpp"
#include "estimation/moving_objects/ego_motion.hpp"
#include "estimation/moving_objects/motion_mask.hpp"
#include "estimation/moving_objects/particle_tracker.hpp"

namespace robot::app {

namespace {
using moving_objects_tools::ToolInputError;
namespace mo = robot::moving_objects;

const char* kUsage =
    "usage: robot detect-motion VIDEO|DIR|FILE.mcap [--out annotated.mp4|DIR] [--frames N] [--min-area PX] [--json]\n"
    "  moving objects from a (possibly moving) camera: ego-motion homography, warped difference,\n"
    "  blobs, particle filter; per-frame detections [x0, y0, x1, y1] in the JSON.\n";

bool is_video_name(const std::string& s) {
  auto ends = [&](const char* t) { const std::string e(t); return s.size() >= e.size() && s.compare(s.size() - e.size(), e.size(), e) == 0; };
  return ends(".mp4") || ends(".avi") || ends(".mkv");
}

void annotate(const cv::Mat& grey, const mo::MotionMask& mask, std::span<const mo::MotionBlob> dets, const mo::ParticleTracker& tr, cv::Mat& out) {
  cv::cvtColor(grey, out, cv::COLOR_GRAY2BGR);
  const std::uint8_t* m = mask.mask();
  for (int y = 0; y < out.rows; ++y) {
    auto* row = out.ptr<cv::Vec3b>(y);
    for (int x = 0; x < out.cols; ++x)
      if (m[static_cast<std::size_t>(y) * static_cast<std::size_t>(out.cols) + static_cast<std::size_t>(x)]) row[x][2] = static_cast<std::uint8_t>(std::min(255, row[x][2] / 2 + 150));
  }
  for (const auto& d : dets) cv::rectangle(out, {d.x0, d.y0}, {d.x1, d.y1}, {0, 220, 0}, 2);
  const mo::TrackEstimate& e = tr.estimate();
  if (e.state != mo::TrackState::Searching) {
    for (const mo::Particle& p : tr.particles()) cv::circle(out, {static_cast<int>(p.x), static_cast<int>(p.y)}, 1, {0, 230, 230}, -1);
    const cv::Scalar c = e.state == mo::TrackState::Tracking ? cv::Scalar(255, 80, 0) : cv::Scalar(160, 160, 160);
    cv::rectangle(out, {static_cast<int>(e.window.cx - e.window.half_w), static_cast<int>(e.window.cy - e.window.half_h)},
                  {static_cast<int>(e.window.cx + e.window.half_w), static_cast<int>(e.window.cy + e.window.half_h)}, c, 2);
  }
  cv::putText(out, mo::to_string(e.state), {6, 18}, cv::FONT_HERSHEY_SIMPLEX, 0.5, {255, 255, 255}, 1);
}

}  // namespace

int detect_motion_command(int argc, char** argv) {
  std::string input, out;
  bool json = false;
  long max_frames = -1;
  int min_area = -1;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      auto next = [&]() -> std::string {
        if (i + 1 >= argc) throw ToolInputError{a + " needs a value"};
        return argv[++i];
      };
      if (a == "--json") json = true;
      else if (a == "--out") out = next();
      else if (a == "--frames") max_frames = static_cast<long>(moving_objects_tools::number_option("--frames", next(), 1, 1e7));
      else if (a == "--min-area") min_area = static_cast<int>(moving_objects_tools::number_option("--min-area", next(), 1, 1e7));
      else if (a == "-h" || a == "--help") {
        std::fputs(kUsage, stdout);
        return 0;
      } else if (!a.empty() && a[0] == '-') throw ToolInputError{"unknown option " + a};
      else if (input.empty()) input = a;
      else throw ToolInputError{"one input only (" + input + ", " + a + ")"};
    }
    if (input.empty()) throw ToolInputError{"an input video, image directory or MCAP recording is needed"};
    auto src = moving_objects_tools::open_frames(input);
    cv::Mat grey, prev, canvas;
    std::int64_t stamp = 0;
    if (!src->next(grey, stamp)) throw ToolInputError{input + ": no frames"};
    const int w = grey.cols, h = grey.rows;
    // Sizes scale with the image (the parameters are tuned at 320 x 240).
    const double s = std::sqrt(static_cast<double>(w) * h / (320.0 * 240.0));
    mo::EgoMotionParams ep;
    ep.corners.max_corners = 400;
    mo::EgoMotion ego;
    ego.configure(w, h, ep);
    mo::MotionMaskParams mp;
    mp.min_blob_px = min_area > 0 ? min_area : static_cast<int>(40 * s * s);
    mp.max_blob_px = w * h / 3;
    mp.close_iterations = std::max(2, static_cast<int>(std::lround(2 * s)));
    mo::MotionMask mask;
    mask.configure(w, h, mp);
    mo::ParticleTrackerParams tp;
    tp.min_blob_height_px = static_cast<int>(30 * s);
    tp.max_half_w_px = static_cast<float>(70 * s);
    tp.max_half_h_px = static_cast<float>(100 * s);
    tp.acquire_gate_px = 30 * s;
    tp.accel_std_pxps2 *= s;
    tp.diffusion_px *= s;
    tp.lost_diffusion_px *= s;
    mo::ParticleTracker tr;
    tr.configure(w, h, tp);
    std::vector<mo::MotionBlob> dets(16);
    cv::VideoWriter writer;
    const bool to_video = !out.empty() && is_video_name(out);
    if (!out.empty() && !to_video) {
      struct stat st{};
      if (stat(out.c_str(), &st) != 0 && mkdir(out.c_str(), 0755) != 0) throw ToolInputError{out + ": cannot create the output directory"};
    }
    if (to_video) {
      const int fourcc = out.size() > 4 && out.compare(out.size() - 4, 4, ".avi") == 0 ? cv::VideoWriter::fourcc('M', 'J', 'P', 'G')
                                                                                      : cv::VideoWriter::fourcc('m', 'p', '4', 'v');
      if (!writer.open(out, fourcc, src->rate_hz(), {w, h}, true)) throw ToolInputError{out + ": cannot write a video there"};
    }
    JsonWriter j;
    j.begin_object();
    j.value("input", input);
    j.value("source", src->describe());
    j.value("width", w);
    j.value("height", h);
    j.begin_array("per_frame");
    long frames = 0, with_detections = 0, tracking = 0;
    double total_ms = 0, det_sum = 0;
    do {
      if (grey.cols != w || grey.rows != h) throw ToolInputError{input + ": frame " + std::to_string(frames) + " changes size"};
      const auto t0 = std::chrono::steady_clock::now();
      const mo::MotionEstimate& e = ego.step(grey.data, static_cast<int>(grey.step));
      int nd = 0;
      if (frames > 0) {
        const Eigen::Matrix3d H = e.healthy ? e.H : Eigen::Matrix3d::Identity();
        mask.step(prev.data, static_cast<int>(prev.step), grey.data, static_cast<int>(grey.step), H);
        nd = mo::merge_blobs(mask.blobs(), static_cast<int>(6 * s), dets);
        tr.step(stamp, H, mask, grey.data, static_cast<int>(grey.step));
      }
      total_ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      j.begin_object();
      j.value("frame", frames);
      j.value("homography_inliers", e.inliers);
      j.begin_array("detections");
      for (int k = 0; k < nd; ++k) {
        const auto& d = dets[static_cast<std::size_t>(k)];
        j.begin_array();
        j.value(nullptr, d.x0).value(nullptr, d.y0).value(nullptr, d.x1).value(nullptr, d.y1);
        j.end_array();
      }
      j.end_array();
      const mo::TrackEstimate& te = tr.estimate();
      j.value("track", mo::to_string(te.state));
      if (te.state != mo::TrackState::Searching) {
        j.value("track_cx", static_cast<double>(te.window.cx));
        j.value("track_cy", static_cast<double>(te.window.cy));
        j.value("track_confidence", te.confidence);
      }
      j.end_object();
      if (nd > 0) ++with_detections;
      if (te.state == mo::TrackState::Tracking) ++tracking;
      det_sum += nd;
      if (!out.empty() && frames > 0) {
        annotate(grey, mask, {dets.data(), static_cast<std::size_t>(nd)}, tr, canvas);
        if (to_video) writer.write(canvas);
        else {
          char name[32];
          std::snprintf(name, sizeof name, "/frame_%05ld.png", frames);
          if (!cv::imwrite(out + name, canvas)) throw ToolInputError{out + name + ": cannot write"};
        }
      }
      grey.copyTo(prev);
      ++frames;
    } while ((max_frames < 0 || frames < max_frames) && src->next(grey, stamp));
    j.end_array();
    j.value("frames", frames);
    j.value("frames_with_detections", with_detections);
    j.value("mean_detections_per_frame", frames > 0 ? det_sum / static_cast<double>(frames) : 0.0);
    j.value("frames_tracking", tracking);
    j.value("ms_per_frame", frames > 0 ? total_ms / static_cast<double>(frames) : 0.0);
    if (!out.empty()) j.value("out", out);
    j.end_object();
    if (json) std::printf("%s\n", j.line().c_str());
    else
      std::printf("%s: %ld frames (%dx%d), detections in %ld (%.2f per frame), tracking in %ld, %.2f ms per frame%s%s\n",
                  src->describe().c_str(), frames, w, h, with_detections, frames > 0 ? det_sum / static_cast<double>(frames) : 0.0, tracking,
                  frames > 0 ? total_ms / static_cast<double>(frames) : 0.0, out.empty() ? "" : " -> ", out.c_str());
    return 0;
  } catch (const ToolInputError& ex) {
    std::fprintf(stderr, "robot detect-motion: %s\n%s", ex.what(), kUsage);
    return 2;
  }
}

}  // namespace robot::app
