#include "app/robotd/data_paths.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>

#include "app/config/config_map.hpp"

namespace robot::app {

namespace {
bool is_file(const std::string& p) {
  struct stat st {};
  return ::stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

std::string exe_dir() {
  char buf[4096];
  const ssize_t n = ::readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) return {};
  std::string p(buf, static_cast<std::size_t>(n));
  return p.substr(0, p.rfind('/'));
}
}  // namespace

std::string find_data_file(const std::string& kind, const std::string& name) {
  if (const char* d = std::getenv("ROBOTD_DATA_DIR")) {
    const std::string p = std::string(d) + "/" + kind + "/" + name;
    if (is_file(p)) return p;
  }
  const std::string installed = exe_dir() + "/../share/robotd/" + kind + "/" + name;
  if (is_file(installed)) return installed;
  const std::string tree = std::string(ROBOT_SOURCE_DIR) + (kind == "config" ? "/app/config/" : "/hal_sim/scenarios/") + name;
  if (is_file(tree)) return tree;
  return {};
}

std::string resolve_scenario(const std::string& arg) {
  // Only a plain name: `../../etc/passwd` or an absolute path must not reach the file system.
  if (const std::string why = scenario_name_problem(arg); !why.empty()) throw ConfigError(printable(arg), 0, 0, "", why);
  return find_data_file("scenarios", arg + ".yaml");
}

}  // namespace robot::app
