#include "app/moving_objects/frame_source.hpp"

#include <dirent.h>
#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "app/moving_objects/tool_input.hpp"
#include "app/recording/mcap_reader.hpp"
#include "app/recording/ros_messages.hpp"

namespace robot::app::moving_objects_tools {

namespace {

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && std::equal(tail.rbegin(), tail.rend(), s.rbegin(), [](char a, char b) { return std::tolower(a) == std::tolower(b); });
}

class VideoSource final : public FrameSource {
 public:
  explicit VideoSource(const std::string& path) : path_(path) {
    if (!cap_.open(path) || !cap_.isOpened()) throw ToolInputError{path + ": not a video OpenCV can decode"};
    rate_ = cap_.get(cv::CAP_PROP_FPS);
    if (!(rate_ > 0 && rate_ < 1000)) rate_ = 10;
  }
  bool next(cv::Mat& grey, std::int64_t& stamp_ns) override {
    cv::Mat frame;
    if (!cap_.read(frame) || frame.empty()) {
      if (index_ == 0) throw ToolInputError{path_ + ": no frame could be decoded"};
      return false;
    }
    if (frame.channels() == 3) cv::cvtColor(frame, grey, cv::COLOR_BGR2GRAY);
    else grey = frame.clone();
    stamp_ns = static_cast<std::int64_t>(std::llround(1e9 * static_cast<double>(index_++) / rate_));
    return true;
  }
  double rate_hz() const override { return rate_; }
  std::string describe() const override { return "video " + path_; }

 private:
  std::string path_;
  cv::VideoCapture cap_;
  double rate_ = 10;
  std::int64_t index_ = 0;
};

class DirectorySource final : public FrameSource {
 public:
  explicit DirectorySource(const std::string& dir) : dir_(dir) {
    DIR* d = opendir(dir.c_str());
    if (!d) throw ToolInputError{dir + ": cannot list the directory"};
    while (dirent* e = readdir(d)) {
      const std::string n = e->d_name;
      if (ends_with(n, ".png") || ends_with(n, ".jpg") || ends_with(n, ".jpeg") || ends_with(n, ".pgm")) files_.push_back(dir + "/" + n);
    }
    closedir(d);
    std::sort(files_.begin(), files_.end());
    if (files_.empty()) throw ToolInputError{dir + ": no PNG/JPEG/PGM images in the directory"};
  }
  bool next(cv::Mat& grey, std::int64_t& stamp_ns) override {
    if (index_ >= files_.size()) return false;
    grey = load_grey(files_[index_]);
    if (index_ > 0 && grey.size() != size_) throw ToolInputError{files_[index_] + ": its size differs from the first image's"};
    size_ = grey.size();
    stamp_ns = static_cast<std::int64_t>(index_++) * 100'000'000LL;
    return true;
  }
  double rate_hz() const override { return 10; }
  std::string describe() const override { return std::to_string(files_.size()) + " images in " + dir_; }

 private:
  std::string dir_;
  std::vector<std::string> files_;
  std::size_t index_ = 0;
  cv::Size size_;
};

class McapSource final : public FrameSource {
 public:
  explicit McapSource(const std::string& path) : path_(path) {
    if (const std::string why = reader_.open(path); !why.empty()) throw ToolInputError{why};
    for (const char* topic : {"/stereo/left/image", "/camera/mono/image", "/camera/forward/image"}) {
      const std::string why = reader_.read([&](const recording::McapMessageView& m) {
        if (m.channel && m.channel->topic == topic) frames_.emplace_back(m.data, m.data + m.size);  // chunks may be decompressed into a scratch buffer
        return true;
      });
      if (!why.empty()) throw ToolInputError{why};
      if (!frames_.empty()) {
        topic_ = topic;
        break;
      }
    }
    if (frames_.empty()) throw ToolInputError{path + ": no camera images (/stereo/left/image, /camera/mono/image, /camera/forward/image)"};
  }
  bool next(cv::Mat& grey, std::int64_t& stamp_ns) override {
    if (index_ >= frames_.size()) return false;
    const auto& f = frames_[index_];
    std::uint32_t w = 0, h = 0, step = 0;
    std::string enc;
    const std::uint8_t* px = nullptr;
    if (!recording::decode_image(f.data(), f.size(), stamp_ns, w, h, enc, step, px) || enc != "mono8" || w < 32 || h < 32)
      throw ToolInputError{path_ + ": image " + std::to_string(index_) + " on " + topic_ + " is malformed or not mono8"};
    grey = cv::Mat(static_cast<int>(h), static_cast<int>(w), CV_8U, const_cast<std::uint8_t*>(px), step).clone();
    if (stamp_ns > 0 && last_ns_ > 0 && stamp_ns > last_ns_) rate_ = 1e9 / static_cast<double>(stamp_ns - last_ns_);
    last_ns_ = stamp_ns;
    ++index_;
    return true;
  }
  double rate_hz() const override { return rate_; }
  std::string describe() const override { return std::to_string(frames_.size()) + " frames of " + topic_ + " in " + path_; }

 private:
  std::string path_, topic_;
  recording::McapReader reader_;
  std::vector<std::vector<std::uint8_t>> frames_;
  std::size_t index_ = 0;
  std::int64_t last_ns_ = 0;
  double rate_ = 12.5;
};

}  // namespace

std::unique_ptr<FrameSource> open_frames(const std::string& path) {
  struct stat st{};
  if (stat(path.c_str(), &st) != 0) throw ToolInputError{path + ": no such file or directory"};
  if (S_ISDIR(st.st_mode)) return std::make_unique<DirectorySource>(path);
  if (ends_with(path, ".mcap")) return std::make_unique<McapSource>(path);
  return std::make_unique<VideoSource>(path);
}

}  // namespace robot::app::moving_objects_tools
