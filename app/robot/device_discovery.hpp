#pragma once
// What `robot devices` finds on this machine: cameras, the Mesa ToF camera, serial ports and CAN
// interfaces, from the kernel's own view (sysfs, /dev) and, where built in, Aravis's GigE discovery.
// Each found device carries the robot-file lines that would use it.
#include <string>
#include <vector>

namespace robot::app {

struct FoundDevice {
  std::string kind;     // gige_camera | v4l2_camera | firewire_camera | mesa_tof | serial | can
  std::string path;     // /dev/ttyUSB0, can0, /dev/video0, a GigE id, a USB bus path
  std::string detail;   // what the kernel or the device says it is
  std::string snippet;  // robot-file lines, or why there are none yet
};

struct Discovery {
  std::vector<FoundDevice> devices;
  std::vector<std::string> looked_for;  // what was searched, found or not
};

// `root` is "/" on a robot; tests pass a directory holding a fake sys/ and dev/ tree.
Discovery discover_devices(const std::string& root = "/", bool gige = true);

}  // namespace robot::app
