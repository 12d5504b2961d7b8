#include "app/path_following/frame_source.hpp"

#include <filesystem>

#include "app/recording/ros_messages.hpp"
#include "hal_sim/world/photo_loader.hpp"

namespace robot::app {

namespace rec = robot::recording;

namespace {
bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}
// /camera/forward/image -> /camera/forward/camera_info
std::string camera_info_topic(const std::string& image_topic) {
  const auto slash = image_topic.rfind('/');
  return (slash == std::string::npos ? std::string() : image_topic.substr(0, slash)) + "/camera_info";
}
}  // namespace

std::string FrameSource::open(const std::string& input, const std::string& topic) {
  input_ = input;
  topic_ = topic;
  frames_ = 0;
  have_camera_ = false;
  std::error_code ec;
  mcap_ = !std::filesystem::is_directory(input, ec) && ends_with(input, ".mcap");
  if (!mcap_) {
    std::string err = folder_.open(input);
    if (!err.empty()) return err;
    sim::GreyImage first;
    if (!(err = folder_.load(0, first)).empty()) return err;
    frames_ = folder_.files.size();
    width_ = first.width;
    height_ = first.height;
    return {};
  }
  std::string err = reader_.open(input);
  if (!err.empty()) return err;
  const std::string info_topic = camera_info_topic(topic);
  std::string bad;
  std::uint64_t other_images = 0;
  std::string other_topic;
  err = reader_.read([&](const rec::McapMessageView& m) {
    const std::string& t = m.channel->topic;
    std::int64_t stamp = 0;
    if (t == info_topic) {
      rec::CameraInfo ci;
      if (!rec::decode_camera_info(m.data, m.size, stamp, ci)) return bad = info_topic + ": a camera_info that does not decode", false;
      camera_ = {static_cast<int>(ci.width), static_cast<int>(ci.height), ci.fx, ci.fy, ci.cx, ci.cy};
      have_camera_ = camera_.valid();
      return true;
    }
    if (m.channel->schema_name != "sensor_msgs/msg/Image") return true;
    if (t != topic) {
      ++other_images;
      other_topic = t;
      return true;
    }
    std::uint32_t w = 0, h = 0;
    std::string enc;
    if (!rec::decode_image_header(m.data, m.size, stamp, w, h, enc)) return bad = topic + ": image " + std::to_string(frames_) + " does not decode", false;
    if (enc != "mono8") return bad = topic + ": encoding " + enc + " (teach and repeat read mono8)", false;
    if (frames_ == 0) {
      width_ = static_cast<int>(w);
      height_ = static_cast<int>(h);
    } else if (static_cast<int>(w) != width_ || static_cast<int>(h) != height_) {
      return bad = topic + ": image " + std::to_string(frames_) + " is " + std::to_string(w) + " x " + std::to_string(h) + ", the first " +
                   std::to_string(width_) + " x " + std::to_string(height_),
             false;
    }
    ++frames_;
    return true;
  });
  if (!err.empty()) return err;
  if (!bad.empty()) return input + ": " + bad;
  if (have_camera_ && (camera_.width != width_ || camera_.height != height_)) have_camera_ = false;  // another resolution: not this one's
  if (frames_ < 2)
    return input + ": " + std::to_string(frames_) + " images on " + topic +
           (other_images > 0 ? " (the recording has images on " + other_topic + ": --topic " + other_topic + ")" : "");
  return {};
}

std::string FrameSource::for_each(const std::function<std::string(const SourceFrame&)>& fn) {
  SourceFrame f;
  if (!mcap_) {
    sim::GreyImage img;
    for (std::size_t i = 0; i < folder_.files.size(); ++i) {
      std::string err = folder_.load(i, img);
      if (!err.empty()) return err;
      if (img.width != width_ || img.height != height_)
        return folder_.files[i] + ": " + std::to_string(img.width) + " x " + std::to_string(img.height) + ", the first image is " +
               std::to_string(width_) + " x " + std::to_string(height_);
      f = {img.pixels.data(), img.width, img.height, img.width, static_cast<std::int64_t>(i) * 100'000'000, i};
      if (!(err = fn(f)).empty()) return err;
    }
    return {};
  }
  std::string stop;
  std::size_t i = 0;
  const std::string err = reader_.read([&](const rec::McapMessageView& m) {
    if (m.channel->topic != topic_) return true;
    std::int64_t stamp = 0;
    std::uint32_t w = 0, h = 0, step = 0;
    std::string enc;
    const std::uint8_t* px = nullptr;
    if (!rec::decode_image(m.data, m.size, stamp, w, h, enc, step, px)) return stop = input_ + ": " + topic_ + ": image " + std::to_string(i) + " does not decode", false;
    f = {px, static_cast<int>(w), static_cast<int>(h), static_cast<int>(step), stamp, i++};
    stop = fn(f);
    return stop.empty();
  });
  return err.empty() ? stop : err;
}

}  // namespace robot::app
