#pragma once
// Input files of the moving-object tools (`robot homography`, `robot stereo`, `robot detect-motion`):
// every failure names the file and what is wrong, and becomes exit code 2 at the command.
#include <stdexcept>
#include <string>
#include <utility>

#include <opencv2/core.hpp>

namespace robot::app::moving_objects_tools {

struct ToolInputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// An 8-bit grey image (colour is converted); missing, unreadable or truncated: ToolInputError.
cv::Mat load_grey(const std::string& path);
// Two images of one size (a pair or two frames), grey; names both files if the sizes differ.
std::pair<cv::Mat, cv::Mat> load_grey_pair(const std::string& first, const std::string& second);

// Why a JPEG/PNG is cut off (OpenCV decodes such a file as far as it goes and only warns), or "".
std::string truncation(const std::string& path);

// Parses a number option; throws ToolInputError naming the option.
double number_option(const std::string& name, const std::string& text, double lo, double hi);

}  // namespace robot::app::moving_objects_tools
