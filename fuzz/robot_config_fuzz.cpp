// libFuzzer target: arbitrary bytes as a robot file into load_robot_config (app/config), as
// `robotd --config FILE` and `robot check-config FILE` read it. A ConfigError is the right answer to
// a bad file; anything else escaping (another exception, a crash) is a finding.
#include <stdlib.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

#include "app/config/config_error.hpp"
#include "app/config/robot_config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // One temporary directory per process, removed at exit.
  static const struct TempFile {
    std::string dir, path;
    TempFile() {
      char d[] = "/tmp/robot_config_fuzz_XXXXXX";
      if (!mkdtemp(d)) std::abort();
      dir = d;
      path = dir + "/robot.yaml";
    }
    ~TempFile() {
      ::unlink(path.c_str());
      ::rmdir(dir.c_str());
    }
  } tmp;
  const std::string& path = tmp.path;
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) std::abort();
  if (size > 0 && std::fwrite(data, 1, size, f) != size) std::abort();
  std::fclose(f);
  try {
    robot::app::load_robot_config(path);
  } catch (const robot::app::ConfigError&) {
  }
  return 0;
}
