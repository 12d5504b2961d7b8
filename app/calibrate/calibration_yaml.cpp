#include "app/calibrate/calibration_yaml.hpp"

#include <cstdarg>
#include <cstdio>

namespace robot::app::calibrate {

namespace {
__attribute__((format(printf, 1, 2))) std::string fmt(const char* f, ...) {
  char buf[256];
  va_list args;
  va_start(args, f);
  std::vsnprintf(buf, sizeof buf, f, args);
  va_end(args);
  return buf;
}

std::string camera_keys(const Intrinsics& in, const char* indent) {
  const auto& k = in.distortion;
  std::string s;
  s += std::string(indent) + "width_px: " + std::to_string(in.width_px) + "\n";
  s += std::string(indent) + "height_px: " + std::to_string(in.height_px) + "\n";
  s += std::string(indent) + fmt("hfov_deg: %.4f\n", in.hfov_deg());
  s += std::string(indent) + fmt("distortion_k1_k2_p1_p2_k3: [%.6f, %.6f, %.6f, %.6f, %.6f]\n", k[0], k[1], k[2], k[3], k[4]);
  return s;
}

std::string intrinsics_comment(const char* which, const Intrinsics& in) {
  return std::string("# ") + which + fmt(": fx_px %.3f  fy_px %.3f  cx_px %.3f  cy_px %.3f  rms_px %.4f\n", in.fx, in.fy, in.cx, in.cy, in.rms_px);
}

std::string header(const BoardSpec& board, const std::string& what) {
  return "# robot calibrate: " + what + ", " + std::to_string(board.inner_cols) + "x" + std::to_string(board.inner_rows) +
         fmt(" inner corners, %.4f m squares\n", board.square_m);
}
}  // namespace

std::string mono_yaml(const std::string& role, const Intrinsics& in, const BoardSpec& board) {
  std::string s = header(board, "one camera");
  s += intrinsics_comment("intrinsics", in);
  s += "sensors:\n  " + role + ":\n" + camera_keys(in, "    ");
  return s;
}

std::string stereo_yaml(const std::string& role, const StereoResult& st, const BoardSpec& board) {
  std::string s = header(board, "stereo pair (" + std::to_string(st.pairs_used) + " pairs)");
  s += intrinsics_comment("left", st.left);
  s += intrinsics_comment("right", st.right);
  s += fmt("# right camera from the left: T_m [%.5f, %.5f, %.5f], stereo rms_px %.4f\n", st.T[0], st.T[1], st.T[2], st.rms_px);
  s += fmt("# R [%.6f, %.6f, %.6f,", st.R[0], st.R[1], st.R[2]) + fmt(" %.6f, %.6f, %.6f,", st.R[3], st.R[4], st.R[5]) +
       fmt(" %.6f, %.6f, %.6f]\n", st.R[6], st.R[7], st.R[8]);
  s += "sensors:\n  " + role + ":\n" + camera_keys(st.left, "    ");
  s += fmt("    baseline_m: %.5f\n", st.baseline_m);
  return s;
}

}  // namespace robot::app::calibrate
