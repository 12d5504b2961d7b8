#pragma once
// Each device has one reader (a frame read is a frame taken): a pipeline that reads a camera claims
// it at start-up, and a second pipeline on the same camera is a configuration error, not two
// pipelines silently seeing every other frame.
#include <string>
#include <utility>
#include <vector>

namespace robot::app {

class DeviceReaders {
 public:
  // Empty, or the pipeline that already reads the device.
  std::string claim(const void* device, const char* pipeline) {
    for (const auto& [d, owner] : readers_)
      if (d == device) return owner;
    readers_.emplace_back(device, pipeline);
    return {};
  }

 private:
  std::vector<std::pair<const void*, std::string>> readers_;
};

}  // namespace robot::app
