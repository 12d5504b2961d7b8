#include "app/moving_objects/tool_input.hpp"

#include <sys/stat.h>

#include <cstdlib>
#include <fstream>
#include <iterator>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace robot::app::moving_objects_tools {

std::string truncation(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (bytes.size() >= 2 && static_cast<unsigned char>(bytes[0]) == 0xFF && static_cast<unsigned char>(bytes[1]) == 0xD8) {
    const std::size_t eoi = bytes.rfind("\xFF\xD9");
    if (eoi == std::string::npos || bytes.size() - (eoi + 2) > 1024) return "a truncated JPEG (no end-of-image marker)";
  }
  if (bytes.size() >= 8 && bytes.compare(1, 3, "PNG") == 0 && bytes.find("IEND", bytes.size() > 64 ? bytes.size() - 64 : 0) == std::string::npos)
    return "a truncated PNG (no IEND chunk)";
  return {};
}

std::pair<cv::Mat, cv::Mat> load_grey_pair(const std::string& first, const std::string& second) {
  cv::Mat a = load_grey(first), b = load_grey(second);
  if (a.size() != b.size())
    throw ToolInputError{second + ": " + std::to_string(b.cols) + "x" + std::to_string(b.rows) + " differs from " + first + "'s " +
                         std::to_string(a.cols) + "x" + std::to_string(a.rows)};
  return {a, b};
}

cv::Mat load_grey(const std::string& path) {
  struct stat st{};
  if (stat(path.c_str(), &st) != 0) throw ToolInputError{path + ": no such file"};
  if (S_ISDIR(st.st_mode)) throw ToolInputError{path + ": is a directory, not an image"};
  cv::Mat img = cv::imread(path, cv::IMREAD_UNCHANGED);
  if (img.empty()) throw ToolInputError{path + ": not a readable image (truncated, or not PNG/JPEG/PGM)"};
  if (const std::string why = truncation(path); !why.empty()) throw ToolInputError{path + ": " + why};
  if (img.depth() == CV_16U) img.convertTo(img, CV_8U, 1.0 / 256.0);
  if (img.depth() != CV_8U) throw ToolInputError{path + ": unsupported pixel depth (8- or 16-bit images only)"};
  cv::Mat grey;
  if (img.channels() == 3) cv::cvtColor(img, grey, cv::COLOR_BGR2GRAY);
  else if (img.channels() == 4) cv::cvtColor(img, grey, cv::COLOR_BGRA2GRAY);
  else grey = img;
  if (grey.cols < 32 || grey.rows < 32) throw ToolInputError{path + ": image is " + std::to_string(grey.cols) + "x" + std::to_string(grey.rows) + ", too small (at least 32x32)"};
  return grey.isContinuous() ? grey : grey.clone();
}

double number_option(const std::string& name, const std::string& text, double lo, double hi) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || !end || *end || !(v >= lo && v <= hi))
    throw ToolInputError{name + ": '" + text + "' is not a number in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]"};
  return v;
}

}  // namespace robot::app::moving_objects_tools
