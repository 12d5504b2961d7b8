#pragma once
// The message of the ConfigError a robot file raises, or "" when it loads.
#include <string>

#include "app/config/config_error.hpp"
#include "app/config/robot_config.hpp"

namespace robot::test {

inline std::string config_error_of(const std::string& path) {
  try {
    app::load_robot_config(path);
  } catch (const app::ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace robot::test
