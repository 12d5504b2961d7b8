#pragma once
// robot teach IMAGES_OR_MCAP --map DIR [--calib FILE] [--topic T] [--hfov-deg D] [--json]
// robot repeat IMAGES_OR_MCAP --map DIR [--start-node N] [--topic T] [--json]
// robot map-info DIR [--plot OUT.png] [--json]
// The runs behind the commands are functions of their own, which the tests call.
#include <cstdint>
#include <string>
#include <vector>

#include "estimation/path_following/key_image_map.hpp"

namespace robot::app {

struct TeachRun {
  int frames = 0;
  path_following::KeyImageMap map;
  std::size_t segment_points = 0;
  int failed_segments = 0;
  double mean_tracked_points = 0, ms_per_frame = 0;
  std::uint64_t map_bytes = 0;
};
// Teaches from an image folder or a recording's camera topic (camera from a KITTI calib.txt, the
// recorded camera_info, or hfov_deg) and writes the map
// directory. Empty string, or what is wrong (naming the file); `input_error` says whether it is
// the input's fault (exit 2) rather than the output's (exit 1).
std::string run_teach(const std::string& images, const std::string& calib, double hfov_deg, const std::string& map_dir, TeachRun& out,
                      bool& input_error, const std::string& topic = "/camera/forward/image");

struct RepeatFrame {
  int frame = 0;
  std::int64_t stamp_ns = 0;
  bool localised = false;
  int prev_node = -1, next_node = -1;
  std::int64_t prev_frame = -1, next_frame = -1;  // the key images' frames in the teach sequence
  int tracked_points = 0, inliers = 0;
  double progress = 0, steering_rad = 0;
  bool relocalised = false;
  const char* state = "";
};
struct RepeatRun {
  std::vector<RepeatFrame> per_frame;
  int localised_frames = 0;
  std::size_t key_images = 0;
  double mean_tracked_points = 0, ms_per_frame = 0;
};
std::string run_repeat(const std::string& images, const std::string& map_dir, int start_node, RepeatRun& out,
                       const std::string& topic = "/camera/forward/image");

int teach_command(int argc, char** argv);
int repeat_command(int argc, char** argv);
int map_info_command(int argc, char** argv);

}  // namespace robot::app
