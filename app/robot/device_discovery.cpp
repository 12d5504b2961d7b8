#include "app/robot/device_discovery.hpp"

#include <dirent.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <fstream>

#if ROBOT_WITH_ARAVIS
#include <arv.h>
#endif

namespace robot::app {

namespace {
std::vector<std::string> entries(const std::string& dir) {
  std::vector<std::string> out;
  if (DIR* d = ::opendir(dir.c_str())) {
    while (const dirent* e = ::readdir(d))
      if (e->d_name[0] != '.') out.emplace_back(e->d_name);
    ::closedir(d);
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::string first_line(const std::string& path) {
  std::ifstream in(path);
  std::string s;
  std::getline(in, s);
  return s;
}

bool exists(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0;
}

// The USB device (idVendor/idProduct) above a sysfs device directory, if it is on USB.
bool usb_ids_above(std::string dir, std::string& vendor, std::string& product) {
  char real[4096];
  if (!::realpath(dir.c_str(), real)) return false;
  for (std::string d = real; d.size() > 1; d = d.substr(0, d.rfind('/'))) {
    if (exists(d + "/idVendor")) {
      vendor = first_line(d + "/idVendor");
      product = first_line(d + "/idProduct");
      return true;
    }
  }
  return false;
}

bool is_xsens(const std::string& vendor, const std::string& product) {
  if (vendor == "2639") return true;  // Xsens' own USB id
  // Xsens' USB-serial converters: FTDI 0403 with products d388..d38f.
  if (vendor != "0403" || product.size() != 4) return false;
  const long p = std::strtol(product.c_str(), nullptr, 16);
  return p >= 0xd388 && p <= 0xd38f;
}

void serial_ports(const std::string& root, Discovery& out) {
  out.looked_for.push_back("serial ports (/sys/class/tty: ttyUSB*, ttyACM*)");
  for (const std::string& name : entries(root + "sys/class/tty")) {
    if (name.rfind("ttyUSB", 0) != 0 && name.rfind("ttyACM", 0) != 0) continue;
    FoundDevice d;
    d.kind = "serial";
    d.path = "/dev/" + name;
    std::string vendor, product;
    const bool usb = usb_ids_above(root + "sys/class/tty/" + name + "/device", vendor, product);
    d.detail = usb ? "USB " + vendor + ":" + product : "serial port";
    if (usb && is_xsens(vendor, product)) {
      d.detail += " (Xsens MTi)";
      d.snippet = "imu: {driver: xsens, port: " + d.path + ", baud: 921600, rate_hz: 100, protocol: mtdata2}";
    } else {
      d.snippet = "# a serial port: imu: {driver: xsens, port: " + d.path + ", ...} if an MTi is on it";
    }
    out.devices.push_back(d);
  }
}

void can_interfaces(const std::string& root, Discovery& out) {
  out.looked_for.push_back("CAN interfaces (/sys/class/net/*/type 280)");
  for (const std::string& name : entries(root + "sys/class/net")) {
    if (first_line(root + "sys/class/net/" + name + "/type") != "280") continue;  // ARPHRD_CAN
    const std::string state = first_line(root + "sys/class/net/" + name + "/operstate");
    out.devices.push_back({"can", name, "SocketCAN, " + (state.empty() ? std::string("state unknown") : state),
                           "base: {driver: cia402}\ncanopen: {interface: " + name + "}"});
  }
}

void v4l2_cameras(const std::string& root, Discovery& out) {
  out.looked_for.push_back("V4L2 cameras (/sys/class/video4linux)");
  for (const std::string& name : entries(root + "sys/class/video4linux")) {
    if (name.rfind("video", 0) != 0) continue;
    const std::string label = first_line(root + "sys/class/video4linux/" + name + "/name");
    out.devices.push_back({"v4l2_camera", "/dev/" + name, label.empty() ? "V4L2 device" : label,
                           "# the V4L2 driver (drivers/v4l2) is not wired to a robot-file camera role yet"});
  }
}

void usb_devices(const std::string& root, Discovery& out) {
  out.looked_for.push_back("Mesa ToF cameras on USB (vendor 0852)");
  out.looked_for.push_back("FireWire IIDC cameras (/sys/bus/firewire)");
  for (const std::string& name : entries(root + "sys/bus/usb/devices")) {
    const std::string dir = root + "sys/bus/usb/devices/" + name;
    if (first_line(dir + "/idVendor") != "0852") continue;
    const std::string product = first_line(dir + "/product");
    out.devices.push_back({"mesa_tof", "usb " + name, "Mesa " + first_line(dir + "/idProduct") + (product.empty() ? "" : " " + product),
                           "# the SR3000 driver (drivers/sr3000) is not wired to the robot file's tof role yet"});
  }
  for (const std::string& name : entries(root + "sys/bus/firewire/devices")) {
    const std::string dir = root + "sys/bus/firewire/devices/" + name;
    const std::string model = first_line(dir + "/model_name");
    if (model.empty()) continue;  // the controller itself has no model name
    out.devices.push_back({"firewire_camera", name, first_line(dir + "/vendor_name") + " " + model + " (GUID " + first_line(dir + "/guid") + ")",
                           "# no IIDC driver yet (drivers/dc1394 is not built)"});
  }
}

void gige_cameras(Discovery& out) {
#if ROBOT_WITH_ARAVIS
  out.looked_for.push_back("GigE Vision cameras (Aravis discovery on every interface)");
  arv_update_device_list();
  for (unsigned i = 0; i < arv_get_n_devices(); ++i) {
    const char* id = arv_get_device_id(i);
    const char* model = arv_get_device_model(i);
    const char* address = arv_get_device_address(i);
    const char* protocol = arv_get_device_protocol(i);
    out.devices.push_back({"gige_camera", id ? id : "?",
                           std::string(model ? model : "camera") + " at " + (address ? address : "?") + " (" + (protocol ? protocol : "?") + ")",
                           "# the Aravis driver (drivers/aravis) is not wired to a robot-file camera role yet"});
  }
#else
  out.looked_for.push_back("GigE Vision cameras: not looked for (built without Aravis)");
#endif
}
}  // namespace

Discovery discover_devices(const std::string& root_in, bool gige) {
  const std::string root = root_in.empty() || root_in.back() == '/' ? root_in : root_in + "/";
  Discovery out;
  if (gige) gige_cameras(out);
  v4l2_cameras(root, out);
  usb_devices(root, out);
  serial_ports(root, out);
  can_interfaces(root, out);
  return out;
}

}  // namespace robot::app
