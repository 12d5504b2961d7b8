// robot homography IMG_A IMG_B: the ego-motion homography between two images with the library's
// own corners, pyramidal LK (forward-backward checked) and robust fit; with --opencv the same
// matches through OpenCV's findHomography (RANSAC) beside it.
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include <opencv2/calib3d.hpp>

#include "app/moving_objects/moving_objects_commands.hpp"
#include "app/moving_objects/tool_input.hpp"
#include "app/report/json_writer.hpp"
#include "estimation/moving_objects/ego_motion.hpp"

namespace robot::app {

namespace {

using moving_objects_tools::ToolInputError;
namespace mo = robot::moving_objects;

const char* kUsage =
    "usage: robot homography IMG_A IMG_B [--method two_pass|ransac|lmeds|least_squares]\n"
    "                        [--model perspective|affine|euclidean] [--threshold PX] [--passes N] [--relative K] [--opencv] [--json]\n"
    "  the image motion from IMG_A to IMG_B: good features to track, pyramidal LK with the\n"
    "  forward-backward check, robust fit (default two_pass, perspective); JSON H is row-major, H[2][2] = 1.\n";

mo::RobustMethod parse_method(const std::string& s) {
  if (s == "two_pass") return mo::RobustMethod::TwoPass;
  if (s == "ransac") return mo::RobustMethod::Ransac;
  if (s == "lmeds") return mo::RobustMethod::Lmeds;
  if (s == "least_squares") return mo::RobustMethod::None;
  throw ToolInputError{"--method: '" + s + "' is not two_pass, ransac, lmeds or least_squares"};
}

mo::MotionModel parse_model(const std::string& s) {
  if (s == "perspective") return mo::MotionModel::Perspective;
  if (s == "affine") return mo::MotionModel::Affine;
  if (s == "euclidean") return mo::MotionModel::Euclidean;
  throw ToolInputError{"--model: '" + s + "' is not perspective, affine or euclidean"};
}

void write_matrix(JsonWriter& j, const char* key, const Eigen::Matrix3d& H) {
  j.begin_array(key);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) j.value(nullptr, H(r, c));
  j.end_array();
}

}  // namespace

int homography_command(int argc, char** argv) {
  std::vector<std::string> files;
  bool json = false, opencv = false;
  mo::EgoMotionParams p;
  p.corners.max_corners = 400;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      auto next = [&]() -> std::string {
        if (i + 1 >= argc) throw ToolInputError{a + " needs a value"};
        return argv[++i];
      };
      if (a == "--json") json = true;
      else if (a == "--opencv") opencv = true;
      else if (a == "--method") p.motion.method = parse_method(next());
      else if (a == "--model") p.motion.model = parse_model(next());
      else if (a == "--passes") p.motion.passes = static_cast<int>(moving_objects_tools::number_option("--passes", next(), 1, 20));
      else if (a == "--relative") p.motion.relative_threshold = moving_objects_tools::number_option("--relative", next(), 0, 100);
      else if (a == "--threshold") p.motion.threshold_px = moving_objects_tools::number_option("--threshold", next(), 0.05, 100);
      else if (a == "-h" || a == "--help") {
        std::fputs(kUsage, stdout);
        return 0;
      } else if (!a.empty() && a[0] == '-') throw ToolInputError{"unknown option " + a};
      else files.push_back(a);
    }
    if (files.size() != 2) throw ToolInputError{"two images are needed (IMG_A IMG_B)"};
    const auto [a, b] = moving_objects_tools::load_grey_pair(files[0], files[1]);
    mo::EgoMotion ego;
    ego.configure(a.cols, a.rows, p);
    const auto t0 = std::chrono::steady_clock::now();
    ego.step(a.data, static_cast<int>(a.step));
    const mo::MotionEstimate e = ego.step(b.data, static_cast<int>(b.step));
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();

    Eigen::Matrix3d Hcv = Eigen::Matrix3d::Identity();
    int cv_inliers = 0;
    bool cv_ok = false;
    if (opencv && ego.from().size() >= 4) {
      std::vector<cv::Point2f> src, dst;
      for (std::size_t i = 0; i < ego.from().size(); ++i) {
        src.emplace_back(ego.from()[i].x, ego.from()[i].y);
        dst.emplace_back(ego.to()[i].x, ego.to()[i].y);
      }
      cv::Mat mask;
      const cv::Mat H = cv::findHomography(src, dst, cv::RANSAC, p.motion.threshold_px, mask);
      if (!H.empty()) {
        cv_ok = true;
        for (int r = 0; r < 3; ++r)
          for (int c = 0; c < 3; ++c) Hcv(r, c) = H.at<double>(r, c);
        cv_inliers = cv::countNonZero(mask);
      }
    }
    if (json) {
      JsonWriter j;
      j.begin_object();
      j.value("image_a", files[0]);
      j.value("image_b", files[1]);
      j.value("width", a.cols);
      j.value("height", a.rows);
      j.value("method", mo::to_string(p.motion.method));
      j.value("model", mo::to_string(p.motion.model));
      write_matrix(j, "H", e.H);
      j.value("corners", ego.corners());
      j.value("matches", e.matches);
      j.value("inliers", e.inliers);
      j.value("rms_transfer_px", e.rms_transfer_px);
      j.value("healthy", e.healthy);
      j.value("ms", ms);
      if (opencv) {
        j.begin_object("opencv");
        j.value("ok", cv_ok);
        if (cv_ok) {
          write_matrix(j, "H", Hcv);
          j.value("inliers", cv_inliers);
          j.value("difference_px", mo::mean_transfer_difference(e.H, Hcv, a.cols, a.rows));
        }
        j.end_object();
      }
      j.end_object();
      std::printf("%s\n", j.line().c_str());
    } else {
      std::printf("%s -> %s (%dx%d), %s %s: %d corners, %d matches, %d inliers, rms %.3f px%s, %.1f ms\n", files[0].c_str(),
                  files[1].c_str(), a.cols, a.rows, mo::to_string(p.motion.model), mo::to_string(p.motion.method), ego.corners(), e.matches,
                  e.inliers, e.rms_transfer_px, e.healthy ? "" : " (UNHEALTHY)", ms);
      for (int r = 0; r < 3; ++r) std::printf("  [% .6g % .6g % .6g]\n", e.H(r, 0), e.H(r, 1), e.H(r, 2));
      if (cv_ok)
        std::printf("OpenCV findHomography (RANSAC) on the same matches: %d inliers, %.3f px mean difference over the image\n", cv_inliers,
                    mo::mean_transfer_difference(e.H, Hcv, a.cols, a.rows));
    }
    return e.healthy ? 0 : 1;
  } catch (const ToolInputError& ex) {
    std::fprintf(stderr, "robot homography: %s\n%s", ex.what(), kUsage);
    return 2;
  }
}

}  // namespace robot::app
