#include "app/calibrate/chessboard_calibration.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace robot::app::calibrate {

namespace {

std::vector<cv::Point3f> board_points(const BoardSpec& b) {
  std::vector<cv::Point3f> p;
  for (int r = 0; r < b.inner_rows; ++r)
    for (int c = 0; c < b.inner_cols; ++c) p.emplace_back(static_cast<float>(c * b.square_m), static_cast<float>(r * b.square_m), 0.0F);
  return p;
}

std::vector<cv::Point2f> as_points(const Detection& d) {
  std::vector<cv::Point2f> p;
  p.reserve(d.corners.size());
  for (const auto& c : d.corners) p.emplace_back(c[0], c[1]);
  return p;
}

double rms_of(const std::vector<cv::Point3f>& object, const std::vector<cv::Point2f>& seen, const cv::Mat& rvec,
              const cv::Mat& tvec, const cv::Mat& K, const cv::Mat& dist) {
  std::vector<cv::Point2f> projected;
  cv::projectPoints(object, rvec, tvec, K, dist, projected);
  double sum = 0;
  for (std::size_t i = 0; i < seen.size(); ++i) {
    const cv::Point2f e = projected[i] - seen[i];
    sum += e.x * e.x + e.y * e.y;
  }
  return std::sqrt(sum / static_cast<double>(seen.size()));
}

Intrinsics to_intrinsics(const cv::Mat& K, const cv::Mat& dist, cv::Size size) {
  Intrinsics in;
  in.width_px = size.width;
  in.height_px = size.height;
  in.fx = K.at<double>(0, 0);
  in.fy = K.at<double>(1, 1);
  in.cx = K.at<double>(0, 2);
  in.cy = K.at<double>(1, 2);
  for (int i = 0; i < 5; ++i) in.distortion[static_cast<std::size_t>(i)] = dist.at<double>(i);
  return in;
}

cv::Mat camera_matrix(const Intrinsics& in) {
  return (cv::Mat_<double>(3, 3) << in.fx, 0, in.cx, 0, in.fy, in.cy, 0, 0, 1);
}
cv::Mat distortion(const Intrinsics& in) { return cv::Mat(1, 5, CV_64F, const_cast<double*>(in.distortion.data())).clone(); }

// OpenCV decodes a cut-off JPEG or PNG as far as it goes (grey below) and only warns: a truncated
// file would pass for an image without a board. The end markers say whether the file is whole.
std::string truncation(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (bytes.size() >= 2 && static_cast<unsigned char>(bytes[0]) == 0xFF && static_cast<unsigned char>(bytes[1]) == 0xD8) {
    const std::size_t eoi = bytes.rfind("\xFF\xD9");
    // The last end-of-image marker ends the file (a little padding allowed); one further back
    // belongs to an embedded thumbnail.
    if (eoi == std::string::npos || bytes.size() - (eoi + 2) > 1024)
      return "a truncated JPEG (no end-of-image marker)";
  }
  if (bytes.size() >= 8 && bytes.compare(1, 3, "PNG") == 0 && bytes.find("IEND", bytes.size() > 64 ? bytes.size() - 64 : 0) == std::string::npos)
    return "a truncated PNG (no IEND chunk)";
  return {};
}

}  // namespace

double Intrinsics::hfov_deg() const { return 2.0 * std::atan(0.5 * width_px / fx) * 180.0 / M_PI; }

std::vector<Detection> detect_boards(const std::vector<std::string>& files, const BoardSpec& board) {
  std::vector<Detection> out;
  const cv::Size pattern(board.inner_cols, board.inner_rows);
  for (const std::string& f : files) {
    const cv::Mat grey = cv::imread(f, cv::IMREAD_GRAYSCALE);
    if (grey.empty()) throw CalibrationError{f + ": not a readable image (missing, truncated or not JPEG/PNG)"};
    if (const std::string why = truncation(f); !why.empty()) throw CalibrationError{f + ": " + why};
    Detection d;
    d.file = f;
    d.width_px = grey.cols;
    d.height_px = grey.rows;
    std::vector<cv::Point2f> corners;
    d.found = cv::findChessboardCorners(grey, pattern, corners,
                                        cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE | cv::CALIB_CB_FAST_CHECK);
    if (d.found) {
      // Sub-pixel refinement: the detector's corners are only good to about a pixel.
      cv::cornerSubPix(grey, corners, cv::Size(11, 11), cv::Size(-1, -1),
                       cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 30, 0.01));
      for (const cv::Point2f& c : corners) d.corners.push_back({c.x, c.y});
    }
    out.push_back(std::move(d));
  }
  return out;
}

Intrinsics calibrate_mono(const std::vector<Detection>& images, const BoardSpec& board) {
  std::vector<std::vector<cv::Point3f>> object;
  std::vector<std::vector<cv::Point2f>> seen;
  std::vector<std::size_t> used;
  cv::Size size;
  for (std::size_t i = 0; i < images.size(); ++i) {
    const Detection& d = images[i];
    if (!d.found) continue;
    if (size.width == 0) size = cv::Size(d.width_px, d.height_px);
    if (d.width_px != size.width || d.height_px != size.height)
      throw CalibrationError{d.file + ": " + std::to_string(d.width_px) + " x " + std::to_string(d.height_px) + " px, the others are " +
                             std::to_string(size.width) + " x " + std::to_string(size.height) + " (one camera, one size)"};
    object.push_back(board_points(board));
    seen.push_back(as_points(d));
    used.push_back(i);
  }
  const std::string board_name = std::to_string(board.inner_cols) + "x" + std::to_string(board.inner_rows);
  if (used.empty())
    throw CalibrationError{"no " + board_name + " chessboard (inner corners) found in any of the " + std::to_string(images.size()) +
                           " images" + (images.empty() ? "" : " (first: " + images.front().file + ")")};
  if (used.size() < 3)
    throw CalibrationError{"a " + board_name + " chessboard was found in only " + std::to_string(used.size()) + " of " +
                           std::to_string(images.size()) + " images; calibration needs at least 3 views"};
  cv::Mat K, dist;
  std::vector<cv::Mat> rvecs, tvecs;
  const double rms = cv::calibrateCamera(object, seen, size, K, dist, rvecs, tvecs);
  Intrinsics in = to_intrinsics(K, dist, size);
  in.rms_px = rms;
  for (const Detection& d : images) in.images.push_back({d.file, d.found, 0.0});
  for (std::size_t k = 0; k < used.size(); ++k) in.images[used[k]].rms_px = rms_of(object[k], seen[k], rvecs[k], tvecs[k], K, dist);
  return in;
}

StereoResult calibrate_stereo(const std::vector<Detection>& left, const std::vector<Detection>& right, const BoardSpec& board) {
  if (left.size() != right.size())
    throw CalibrationError{"the left images (" + std::to_string(left.size()) + ") and the right images (" + std::to_string(right.size()) +
                           ") do not pair up: give as many of each, in the same order"};
  StereoResult st;
  st.left = calibrate_mono(left, board);
  st.right = calibrate_mono(right, board);
  std::vector<std::vector<cv::Point3f>> object;
  std::vector<std::vector<cv::Point2f>> seen_l, seen_r;
  for (std::size_t i = 0; i < left.size(); ++i) {
    if (!left[i].found || !right[i].found) {
      if (left[i].found || right[i].found) st.pairs_skipped.push_back({left[i].file, right[i].file});
      continue;
    }
    object.push_back(board_points(board));
    seen_l.push_back(as_points(left[i]));
    seen_r.push_back(as_points(right[i]));
  }
  st.pairs_used = static_cast<int>(object.size());
  if (st.pairs_used < 3)
    throw CalibrationError{"the board was found in both images of only " + std::to_string(st.pairs_used) +
                           " pairs; stereo calibration needs at least 3"};
  cv::Mat K1 = camera_matrix(st.left), D1 = distortion(st.left), K2 = camera_matrix(st.right), D2 = distortion(st.right);
  cv::Mat R, T, E, F;
  // Each camera's intrinsics come from its own (larger) set of views; the pair adds the extrinsics.
  st.rms_px = cv::stereoCalibrate(object, seen_l, seen_r, K1, D1, K2, D2, cv::Size(st.left.width_px, st.left.height_px), R, T, E, F,
                                  cv::CALIB_FIX_INTRINSIC);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) st.R[static_cast<std::size_t>(r * 3 + c)] = R.at<double>(r, c);
  for (int i = 0; i < 3; ++i) st.T[static_cast<std::size_t>(i)] = T.at<double>(i);
  st.baseline_m = cv::norm(T);
  return st;
}

void write_corner_sheet(const std::vector<Detection>& images, const BoardSpec& board, const std::string& png_path) {
  if (images.empty()) return;
  constexpr int kTileW = 320, kCols = 4;
  const int rows = static_cast<int>((images.size() + kCols - 1) / kCols);
  const int tile_h = kTileW * images.front().height_px / std::max(1, images.front().width_px);
  cv::Mat sheet(rows * tile_h, kCols * kTileW, CV_8UC3, cv::Scalar(40, 40, 40));
  for (std::size_t i = 0; i < images.size(); ++i) {
    const Detection& d = images[i];
    cv::Mat img = cv::imread(d.file, cv::IMREAD_COLOR);
    if (img.empty()) continue;
    if (d.found) {
      std::vector<cv::Point2f> c = as_points(d);
      cv::drawChessboardCorners(img, cv::Size(board.inner_cols, board.inner_rows), c, true);
    } else {
      cv::rectangle(img, cv::Rect(0, 0, img.cols, img.rows), cv::Scalar(0, 0, 255), std::max(4, img.cols / 60));
    }
    cv::Mat tile;
    cv::resize(img, tile, cv::Size(kTileW, tile_h));
    const std::string name = d.file.substr(d.file.find_last_of('/') + 1);
    cv::putText(tile, name + (d.found ? "" : ": no board"), cv::Point(6, 18), cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 255, 255), 1);
    tile.copyTo(sheet(cv::Rect(static_cast<int>(i % kCols) * kTileW, static_cast<int>(i / kCols) * tile_h, kTileW, tile_h)));
  }
  if (!cv::imwrite(png_path, sheet)) throw CalibrationError{png_path + ": cannot write the corner sheet"};
}

}  // namespace robot::app::calibrate
