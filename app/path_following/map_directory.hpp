#pragma once
// The key-image map on disk: a directory with
//   map.yaml              version, camera, scale, the key-image list (image file, frame index and
//                         timestamp of the frame it came from, relative pose to the previous key
//                         image, the points file of the segment to the next one)
//   key_NNNN.png          the key images, 8-bit grey
//   segment_NNNN.txt      the points key images NNNN and NNNN+1 share: pixel positions in both
//                         and the 3D position in key image NNNN's frame, one point a line
// Reading checks everything and names the file (and line) that is wrong.
#include <string>

#include "estimation/path_following/key_image_map.hpp"

namespace robot::app {

// Empty string, or what went wrong (naming the file). Creates the directory.
std::string write_map_directory(const std::string& dir, path_following::KeyImageMap& map);
// Empty string, or why a map cannot be written into dir (creates it, writes and removes a probe
// file): checked before a teach run drives, so an unwritable directory is refused at the start,
// not found when the taught route is already lost.
std::string check_map_directory_writable(const std::string& dir);
std::string read_map_directory(const std::string& dir, path_following::KeyImageMap& map);
// Bytes of the map's files on disk.
std::uint64_t map_directory_bytes(const std::string& dir);

// 8-bit grey PNG.
std::string write_grey_png(const std::string& path, const std::uint8_t* pixels, int width, int height);

}  // namespace robot::app
