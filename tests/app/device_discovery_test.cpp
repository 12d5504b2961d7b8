// robot devices reads the kernel's view of the machine; here a fake sysfs tree stands in for it.
#include "app/robot/device_discovery.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <string>

#include "tests/support/run_process.hpp"

using robot::app::discover_devices;

namespace {
void mkdirs(const std::string& path) {
  for (std::size_t at = 1; (at = path.find('/', at)) != std::string::npos; ++at) ::mkdir(path.substr(0, at).c_str(), 0755);
  ::mkdir(path.c_str(), 0755);
}
void put(const std::string& path, const std::string& text) {
  mkdirs(path.substr(0, path.rfind('/')));
  robot::test::write_file(path, text + "\n");
}
const robot::app::FoundDevice* find(const robot::app::Discovery& d, const std::string& path) {
  for (const auto& f : d.devices)
    if (f.path == path) return &f;
  return nullptr;
}
}  // namespace

TEST(DeviceDiscovery, FindsTheXsensCanMesaAndCamerasInTheKernelsTree) {
  const std::string root = robot::test::make_temp_dir("sysfs");
  // An MTi behind Xsens' FTDI converter (0403:d38b) and a plain USB-serial adapter.
  put(root + "/sys/devices/usb1/1-1/idVendor", "0403");
  put(root + "/sys/devices/usb1/1-1/idProduct", "d38b");
  mkdirs(root + "/sys/devices/usb1/1-1/1-1:1.0/ttyUSB0");
  put(root + "/sys/devices/usb1/1-2/idVendor", "067b");
  put(root + "/sys/devices/usb1/1-2/idProduct", "2303");
  mkdirs(root + "/sys/devices/usb1/1-2/1-2:1.0/ttyUSB1");
  mkdirs(root + "/sys/class/tty/ttyUSB0");
  mkdirs(root + "/sys/class/tty/ttyUSB1");
  mkdirs(root + "/sys/class/tty/ttyS0");
  ASSERT_EQ(::symlink((root + "/sys/devices/usb1/1-1/1-1:1.0/ttyUSB0").c_str(), (root + "/sys/class/tty/ttyUSB0/device").c_str()), 0);
  ASSERT_EQ(::symlink((root + "/sys/devices/usb1/1-2/1-2:1.0/ttyUSB1").c_str(), (root + "/sys/class/tty/ttyUSB1/device").c_str()), 0);
  put(root + "/sys/class/net/can0/type", "280");
  put(root + "/sys/class/net/can0/operstate", "up");
  put(root + "/sys/class/net/eth0/type", "1");
  put(root + "/sys/bus/usb/devices/2-1/idVendor", "0852");
  put(root + "/sys/bus/usb/devices/2-1/idProduct", "0074");
  put(root + "/sys/class/video4linux/video0/name", "UVC Camera");

  const auto d = discover_devices(root, /*gige=*/false);
  const auto* mti = find(d, "/dev/ttyUSB0");
  ASSERT_NE(mti, nullptr);
  EXPECT_NE(mti->detail.find("Xsens"), std::string::npos) << mti->detail;
  EXPECT_NE(mti->snippet.find("imu: {driver: xsens, port: /dev/ttyUSB0"), std::string::npos) << mti->snippet;
  const auto* other = find(d, "/dev/ttyUSB1");
  ASSERT_NE(other, nullptr);
  EXPECT_EQ(other->detail.find("Xsens"), std::string::npos) << other->detail;
  EXPECT_EQ(find(d, "/dev/ttyS0"), nullptr);  // the board's UARTs are not listed
  const auto* can = find(d, "can0");
  ASSERT_NE(can, nullptr);
  EXPECT_NE(can->snippet.find("canopen: {interface: can0}"), std::string::npos);
  EXPECT_EQ(find(d, "eth0"), nullptr);
  const auto* mesa = find(d, "usb 2-1");
  ASSERT_NE(mesa, nullptr);
  EXPECT_EQ(mesa->kind, "mesa_tof");
  const auto* cam = find(d, "/dev/video0");
  ASSERT_NE(cam, nullptr);
  EXPECT_EQ(cam->detail, "UVC Camera");
  EXPECT_EQ(d.devices.size(), 5u);
}

TEST(DeviceDiscovery, OnThisMachineTheCommandSaysWhatItLookedForAndExitsZero) {
  const auto p = robot::test::run_args({ROBOT_BIN, "devices", "--no-gige"});
  EXPECT_EQ(p.exit_code, 0) << p.err;
  EXPECT_NE(p.out.find("looked for:"), std::string::npos) << p.out;
  EXPECT_NE(p.out.find("CAN interfaces"), std::string::npos) << p.out;
  EXPECT_NE(p.out.find("Mesa ToF cameras on USB"), std::string::npos) << p.out;
  EXPECT_EQ(robot::test::run_args({ROBOT_BIN, "devices", "--frobnicate"}).exit_code, 2);
}
