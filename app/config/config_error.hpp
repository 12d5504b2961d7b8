#pragma once
#include <stdexcept>
#include <string>

namespace robot::app {

// A configuration problem, located: "file:line:column: key: what is wrong". Thrown only while
// loading (never on a real-time path); main turns it into a message and exit code 2.
class ConfigError : public std::runtime_error {
 public:
  ConfigError(const std::string& file, int line, int column, const std::string& key, const std::string& what)
      : std::runtime_error(format(file, line, column, key, what)), key_(key) {}
  const std::string& key() const { return key_; }

 private:
  static std::string format(const std::string& file, int line, int column, const std::string& key,
                            const std::string& what) {
    std::string s = file;
    if (line > 0) s += ":" + std::to_string(line) + ":" + std::to_string(column);
    s += ": ";
    if (!key.empty()) s += key + ": ";
    return s + what;
  }
  std::string key_;
};

}  // namespace robot::app
