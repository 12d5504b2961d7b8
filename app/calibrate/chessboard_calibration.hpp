#pragma once
// Camera calibration from chessboard images with OpenCV's calib3d: intrinsics of one camera, and
// for a pair the extrinsics between the two (with the rectification). Files in, numbers out; the
// command (calibrate_command.cpp) does the arguments, the YAML and the JSON.
#include <array>
#include <string>
#include <vector>

namespace robot::app::calibrate {

struct BoardSpec {
  int inner_cols = 9, inner_rows = 6;  // inner corners, as OpenCV counts them
  double square_m = 0.025;
};

struct ImageResult {
  std::string file;
  bool board_found = false;
  double rms_px = 0;  // reprojection error of this image after the calibration
};

struct Intrinsics {
  int width_px = 0, height_px = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;
  std::array<double, 5> distortion{};  // k1 k2 p1 p2 k3
  double rms_px = 0;
  std::vector<ImageResult> images;     // every file, in order; board_found false for skipped ones
  double hfov_deg() const;
};

struct StereoResult {
  Intrinsics left, right;
  std::array<double, 9> R{};  // right camera's rotation from the left camera's frame
  std::array<double, 3> T{};  // and translation (m)
  double baseline_m = 0;
  double rms_px = 0;           // stereo reprojection error over both images of every pair
  int pairs_used = 0;
  std::vector<std::array<std::string, 2>> pairs_skipped;  // board missing in one of the two
};

// Errors are messages meant for the user; the command turns them into exit 2.
struct CalibrationError {
  std::string message;
};

// The board's corners found in one image (sub-pixel), or not.
struct Detection {
  std::string file;
  int width_px = 0, height_px = 0;
  bool found = false;
  std::vector<std::array<float, 2>> corners;
};

// Reads every file (an unreadable one is an error naming it) and looks for the board.
std::vector<Detection> detect_boards(const std::vector<std::string>& files, const BoardSpec& board);
// Calibrates one camera (all images of one size). Images without a board are kept in the result
// as not found; no board anywhere, or fewer than 3 usable images, is an error.
Intrinsics calibrate_mono(const std::vector<Detection>& images, const BoardSpec& board);
// Pairs images by position (sorted lists of equal length), calibrates each camera on its own,
// then the pair with the intrinsics fixed.
StereoResult calibrate_stereo(const std::vector<Detection>& left, const std::vector<Detection>& right, const BoardSpec& board);
// A contact sheet of every image with its detected corners drawn (red frame: no board).
void write_corner_sheet(const std::vector<Detection>& images, const BoardSpec& board, const std::string& png_path);

}  // namespace robot::app::calibrate
