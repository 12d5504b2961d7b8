#include "app/robot/devices_command.hpp"

#include <cstdio>
#include <string>

#include "app/report/json_writer.hpp"
#include "app/robot/device_discovery.hpp"

namespace robot::app {

namespace {
const char* kUsage =
    "usage: robot devices [--json] [--root DIR] [--no-gige]\n"
    "  lists GigE (Aravis), V4L2 and FireWire cameras, Mesa ToF cameras, serial ports and CAN interfaces\n"
    "  found on this machine, with the robot-file lines for each. --root reads sys/ under DIR instead of /;\n"
    "  --no-gige skips the GigE discovery broadcast\n";
}  // namespace

int devices_command(int argc, char** argv) {
  bool json = false, gige = true;
  std::string root = "/";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--json") {
      json = true;
    } else if (a == "--no-gige") {
      gige = false;
    } else if (a == "--root" && i + 1 < argc) {
      root = argv[++i];
    } else if (a == "--help" || a == "-h") {
      std::fputs(kUsage, stdout);
      return 0;
    } else {
      std::fprintf(stderr, "robot devices: unexpected argument '%s'\n%s", a.c_str(), kUsage);
      return 2;
    }
  }
  const Discovery d = discover_devices(root, gige);
  if (json) {
    JsonWriter j;
    j.begin_object();
    j.begin_array("looked_for");
    for (const std::string& s : d.looked_for) j.value(nullptr, s);
    j.end_array();
    j.begin_array("devices");
    for (const FoundDevice& f : d.devices)
      j.begin_object().value("kind", f.kind).value("path", f.path).value("detail", f.detail).value("snippet", f.snippet).end_object();
    j.end_array();
    j.end_object();
    std::string s = j.line();
    std::printf("%s\n", s.c_str());
    return 0;
  }
  std::printf("looked for:\n");
  for (const std::string& s : d.looked_for) std::printf("  %s\n", s.c_str());
  if (d.devices.empty()) std::printf("found nothing\n");
  for (const FoundDevice& f : d.devices) {
    std::printf("%s %s: %s\n", f.kind.c_str(), f.path.c_str(), f.detail.c_str());
    std::string snippet = f.snippet;
    for (std::size_t at = 0; (at = snippet.find('\n', at)) != std::string::npos; at += 3) snippet.replace(at, 1, "\n  ");
    std::printf("  %s\n", snippet.c_str());
  }
  return 0;
}

}  // namespace robot::app
