#pragma once
// `robot map-info --plot`: the key images' camera centres and headings seen from above (the first
// key image's x to the right, z forward), in map units, each labelled with its frame index.
#include <string>

#include "estimation/path_following/key_image_map.hpp"

namespace robot::app {
std::string plot_map(const path_following::KeyImageMap& map, const std::string& png_path);
}
