// robot: offline tools that run robotd's library code on files.
#include <cstdio>
#include <cstring>
#include <string>

#include "app/config/config_error.hpp"
#include "app/config/robot_config.hpp"
#include "app/report/json_writer.hpp"

namespace {

const char* kUsage =
    "usage: robot <subcommand> [ARGS] [--json]\n"
    "  check-config FILE   validate a robot configuration file (exit 2 if it is wrong)\n"
    "With --json the last line of stdout is one JSON object.\n";

int check_config(const std::string& file, bool json) {
  using robot::app::JsonWriter;
  try {
    const robot::app::RobotConfig cfg = robot::app::load_robot_config(file);
    if (json) {
      JsonWriter j;
      j.begin_object().value("file", file).value("valid", true).value("robot", cfg.robot_name)
          .value("driver", cfg.base.driver).value("waypoints", static_cast<std::uint64_t>(cfg.waypoints.size()))
          .value("control_rate_hz", cfg.control_loop.rate_hz).end_object();
      std::string s = j.str();
      for (char& c : s) if (c == '\n') c = ' ';
      std::printf("%s\n", s.c_str());
    } else {
      std::printf("%s: ok (robot '%s', base driver '%s', control at %.0f Hz)\n", file.c_str(), cfg.robot_name.c_str(),
                  cfg.base.driver.c_str(), cfg.control_loop.rate_hz);
    }
    return 0;
  } catch (const robot::app::ConfigError& e) {
    std::fprintf(stderr, "robot: %s\n", e.what());
    if (json) std::printf("{\"file\": %s, \"valid\": false, \"error\": %s}\n", JsonWriter::escape(file).c_str(),
                          JsonWriter::escape(e.what()).c_str());
    return 2;
  }
}

}  // namespace

int main(int argc, char** argv) {
  bool json = false;
  std::string sub;
  std::string positional;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--json") json = true;
    else if (a == "--help" || a == "-h") { std::fputs(kUsage, stdout); return 0; }
    else if (sub.empty()) sub = a;
    else if (positional.empty()) positional = a;
    else { std::fprintf(stderr, "robot: unexpected argument '%s'\n%s", a.c_str(), kUsage); return 2; }
  }
  if (sub == "check-config") {
    if (positional.empty()) { std::fprintf(stderr, "robot: check-config needs a FILE\n"); return 2; }
    return check_config(positional, json);
  }
  std::fprintf(stderr, "robot: %s\n%s", sub.empty() ? "missing subcommand" : ("unknown subcommand '" + sub + "'").c_str(), kUsage);
  return 2;
}
