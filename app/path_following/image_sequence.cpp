#include "app/path_following/image_sequence.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace robot::app {

namespace fs = std::filesystem;

std::string ImageSequence::open(const std::string& dir) {
  files.clear();
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return dir + ": neither a folder of images nor a .mcap recording";
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (!e.is_regular_file()) continue;
    std::string ext = e.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".pgm") files.push_back(e.path().string());
  }
  if (ec) return dir + ": " + ec.message();
  std::sort(files.begin(), files.end());
  if (files.size() < 2) return dir + ": fewer than two images (.png/.jpg)";
  return {};
}

std::string ImageSequence::load(std::size_t i, sim::GreyImage& out) const {
  const std::string err = sim::load_grey_image(files[i], out);
  if (!err.empty()) return files[i] + ": " + err;
  return {};
}

std::string read_kitti_camera(const std::string& calib_file, int width, int height, path_following::PinholeCamera& cam) {
  std::ifstream in(calib_file);
  if (!in) return calib_file + ": cannot open the calibration";
  std::string line;
  int ln = 0;
  while (std::getline(in, line)) {
    ++ln;
    if (line.rfind("P0:", 0) != 0) continue;
    std::istringstream is(line.substr(3));
    double P[12];
    for (double& v : P)
      if (!(is >> v) || !std::isfinite(v)) return calib_file + ":" + std::to_string(ln) + ": P0 needs 12 numbers";
    cam.width = width;
    cam.height = height;
    cam.fx = P[0];
    cam.cx = P[2];
    cam.fy = P[5];
    cam.cy = P[6];
    if (!cam.valid()) return calib_file + ":" + std::to_string(ln) + ": P0 has no positive focal length";
    return {};
  }
  return calib_file + ": no P0: line (KITTI calibration format)";
}

}  // namespace robot::app
