#pragma once
// The frames `robot teach` and `robot repeat` read: a folder of PNG/JPEG images in name order
// (a KITTI image_0 folder, a user's own recording), and the camera from a KITTI calib.txt (P0).
#include <cstdint>
#include <string>
#include <vector>

#include "estimation/path_following/pinhole_camera.hpp"
#include "hal_sim/world/photo_loader.hpp"

namespace robot::app {

struct ImageSequence {
  std::vector<std::string> files;  // name order
  // Empty string, or what is wrong with the folder.
  std::string open(const std::string& dir);
  // Frame i as 8-bit grey; empty string or what is wrong with the file.
  std::string load(std::size_t i, sim::GreyImage& out) const;
};

// The camera of a KITTI calib.txt: P0's fx, fy, cx, cy; width/height from the first image.
std::string read_kitti_camera(const std::string& calib_file, int width, int height, path_following::PinholeCamera& cam);

}  // namespace robot::app
