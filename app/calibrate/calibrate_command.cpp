#include "app/calibrate/calibrate_command.hpp"

#include <glob.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "app/calibrate/calibration_yaml.hpp"
#include "app/calibrate/chessboard_calibration.hpp"
#include "app/report/json_writer.hpp"

namespace robot::app {

namespace {

using calibrate::CalibrationError;

const char* kUsage =
    "usage: robot calibrate --images 'GLOB' [--right 'GLOB'] --board COLSxROWS --square M\n"
    "                       [--out FILE.yaml] [--corners FILE.png] [--role NAME] [--json]\n"
    "  chessboard calibration (OpenCV calib3d): one camera from --images, a stereo pair with --right;\n"
    "  COLSxROWS counts inner corners (9x6 for OpenCV's sample board), M is the square size in metres.\n";

std::vector<std::string> expand(const std::string& pattern) {
  std::vector<std::string> files;
  glob_t g{};
  if (glob(pattern.c_str(), 0, nullptr, &g) == 0)
    for (std::size_t i = 0; i < g.gl_pathc; ++i) files.emplace_back(g.gl_pathv[i]);
  globfree(&g);
  std::sort(files.begin(), files.end());  // pairs are made by position
  if (files.empty()) throw CalibrationError{"no file matches '" + pattern + "'"};
  return files;
}

calibrate::BoardSpec parse_board(const std::string& board, const std::string& square) {
  calibrate::BoardSpec b;
  char x = 0;
  char* end = nullptr;
  if (std::sscanf(board.c_str(), "%d%c%d", &b.inner_cols, &x, &b.inner_rows) != 3 || (x != 'x' && x != 'X') || b.inner_cols < 2 ||
      b.inner_rows < 2 || b.inner_cols > 100 || b.inner_rows > 100)
    throw CalibrationError{"--board: '" + board + "' is not COLSxROWS inner corners (e.g. 9x6)"};
  b.square_m = std::strtod(square.c_str(), &end);
  if (square.empty() || !end || *end || !(b.square_m > 0) || b.square_m > 10)
    throw CalibrationError{"--square: '" + square + "' is not a square size in metres (e.g. 0.025)"};
  return b;
}

// Images whose error stands out from the rest: more than three times the median and over 0.5 px.
std::vector<const calibrate::ImageResult*> bad_images(const calibrate::Intrinsics& in) {
  std::vector<double> errs;
  for (const auto& im : in.images)
    if (im.board_found) errs.push_back(im.rms_px);
  std::vector<const calibrate::ImageResult*> bad;
  if (errs.empty()) return bad;
  std::nth_element(errs.begin(), errs.begin() + static_cast<std::ptrdiff_t>(errs.size() / 2), errs.end());
  const double median = errs[errs.size() / 2];
  for (const auto& im : in.images)
    if (im.board_found && im.rms_px > 3 * median && im.rms_px > 0.5) bad.push_back(&im);
  return bad;
}

void camera_json(JsonWriter& j, const char* key, const calibrate::Intrinsics& in) {
  j.begin_object(key).value("rms_px", in.rms_px).value("width_px", in.width_px).value("height_px", in.height_px)
      .value("fx_px", in.fx).value("fy_px", in.fy).value("cx_px", in.cx).value("cy_px", in.cy).value("hfov_deg", in.hfov_deg());
  j.begin_array("distortion_k1_k2_p1_p2_k3");
  for (double d : in.distortion) j.value(nullptr, d);
  j.end_array();
  std::uint64_t used = 0;
  const calibrate::ImageResult* worst = nullptr;
  j.begin_array("per_image");
  for (const auto& im : in.images) {
    j.begin_object().value("file", im.file).value("board_found", im.board_found);
    if (im.board_found) j.value("rms_px", im.rms_px);
    else j.null("rms_px");
    j.end_object();
    if (im.board_found) ++used;
    if (im.board_found && (!worst || im.rms_px > worst->rms_px)) worst = &im;
  }
  j.end_array();
  j.value("images", static_cast<std::uint64_t>(in.images.size())).value("images_used", used);
  if (worst) j.value("worst_image", worst->file).value("worst_image_rms_px", worst->rms_px);
  j.begin_array("bad_images");
  for (const auto* b : bad_images(in)) j.value(nullptr, b->file);
  j.end_array();
  j.end_object();
}

void print_camera(const char* which, const calibrate::Intrinsics& in) {
  std::printf("%s: %d x %d px, fx %.2f fy %.2f cx %.2f cy %.2f (hfov %.2f deg), rms %.3f px\n", which, in.width_px, in.height_px,
              in.fx, in.fy, in.cx, in.cy, in.hfov_deg(), in.rms_px);
  for (const auto& im : in.images) {
    if (im.board_found) std::printf("  %-60s %.3f px\n", im.file.c_str(), im.rms_px);
    else std::printf("  %-60s no board found: not used\n", im.file.c_str());
  }
  for (const auto* b : bad_images(in))
    std::printf("  bad image: %s (%.3f px, over three times the median): check it for blur or a moved board\n", b->file.c_str(), b->rms_px);
}

}  // namespace

int calibrate_command(int argc, char** argv) {
  std::string images, right, board = "9x6", square, out, corners, role;
  bool json = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "robot calibrate: %s needs a value\n%s", a.c_str(), kUsage);
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--images") images = value();
    else if (a == "--right") right = value();
    else if (a == "--board") board = value();
    else if (a == "--square") square = value();
    else if (a == "--out") out = value();
    else if (a == "--corners") corners = value();
    else if (a == "--role") role = value();
    else if (a == "--json") json = true;
    else if (a == "--help" || a == "-h") { std::fputs(kUsage, stdout); return 0; }
    else { std::fprintf(stderr, "robot calibrate: unexpected argument '%s'\n%s", a.c_str(), kUsage); return 2; }
  }
  if (images.empty() || square.empty()) {
    std::fprintf(stderr, "robot calibrate: give --images 'GLOB' and --square M\n%s", kUsage);
    return 2;
  }
  const bool stereo = !right.empty();
  if (role.empty()) role = stereo ? "stereo" : "mono_camera";
  if (corners.empty() && !out.empty()) corners = out.substr(0, out.find_last_of('.')) + "_corners.png";
  try {
    const calibrate::BoardSpec b = parse_board(board, square);
    const auto left_det = calibrate::detect_boards(expand(images), b);
    std::vector<calibrate::Detection> right_det;
    if (stereo) right_det = calibrate::detect_boards(expand(right), b);
    JsonWriter j;
    j.begin_object().value("mode", stereo ? "stereo" : "mono").value("board", board).value("square_m", b.square_m).value("role", role);
    std::string yaml;
    if (stereo) {
      const calibrate::StereoResult st = calibrate::calibrate_stereo(left_det, right_det, b);
      print_camera("left", st.left);
      print_camera("right", st.right);
      std::printf("stereo: %d pairs, rms %.3f px, baseline %.4f m (T %.4f %.4f %.4f m)\n", st.pairs_used, st.rms_px, st.baseline_m,
                  st.T[0], st.T[1], st.T[2]);
      j.value("rms_px", st.rms_px).value("baseline_m", st.baseline_m).value("pairs_used", st.pairs_used);
      j.begin_array("t_right_from_left_m");
      for (double t : st.T) j.value(nullptr, t);
      j.end_array();
      camera_json(j, "left", st.left);
      camera_json(j, "right", st.right);
      yaml = calibrate::stereo_yaml(role, st, b);
    } else {
      const calibrate::Intrinsics in = calibrate::calibrate_mono(left_det, b);
      print_camera("camera", in);
      j.value("rms_px", in.rms_px);
      camera_json(j, "camera", in);
      yaml = calibrate::mono_yaml(role, in, b);
    }
    if (!out.empty()) {
      std::ofstream f(out);
      f << yaml;
      if (!f.good()) {
        std::fprintf(stderr, "robot calibrate: %s: cannot write the calibration\n", out.c_str());
        return 1;
      }
      std::printf("calibration written to %s\n", out.c_str());
      j.value("out", out);
    } else {
      std::fputs(yaml.c_str(), stdout);
    }
    if (!corners.empty()) {
      std::vector<calibrate::Detection> all = left_det;
      all.insert(all.end(), right_det.begin(), right_det.end());
      calibrate::write_corner_sheet(all, b, corners);
      std::printf("detected corners drawn in %s\n", corners.c_str());
      j.value("corners_png", corners);
    }
    j.end_object();
    if (json) {
      std::string s = j.line();
      std::printf("%s\n", s.c_str());
    }
    return 0;
  } catch (const CalibrationError& e) {
    std::fprintf(stderr, "robot calibrate: %s\n", e.message.c_str());
    if (json) std::printf("{\"error\": %s}\n", JsonWriter::escape(e.message).c_str());
    return 2;
  } catch (const cv::Exception& e) {
    std::fprintf(stderr, "robot calibrate: OpenCV: %s\n", e.what());
    return 2;
  }
}

}  // namespace robot::app
