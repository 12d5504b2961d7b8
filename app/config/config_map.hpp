#pragma once
// Reads one YAML mapping against the schema the caller spells out key by key: each read names the
// key, its range and its default, and finish() rejects every key nobody asked for. So the code is
// the schema, and a typo in a config file is an error with file, line and key, never ignored.
#include <yaml-cpp/yaml.h>

#include <array>
#include <cstdint>
#include <set>
#include <string>
#include <vector>

#include "app/config/config_error.hpp"

namespace robot::app {

class ConfigMap {
 public:
  // `node` may be undefined/null for an absent optional section (every read returns its default).
  ConfigMap(YAML::Node node, std::string file, std::string path);

  double number(const std::string& key, double def, double min, double max);
  double required_number(const std::string& key, double min, double max);
  std::int64_t integer(const std::string& key, std::int64_t def, std::int64_t min, std::int64_t max);
  bool boolean(const std::string& key, bool def);
  std::string string(const std::string& key, const std::string& def, const std::vector<std::string>& allowed = {});
  std::string required_string(const std::string& key, const std::vector<std::string>& allowed = {});
  // A list of [x, y] pairs, each coordinate within [min, max].
  std::vector<std::array<double, 2>> points(const std::string& key, bool required, double min, double max,
                                           std::size_t max_count);
  // A fixed-length list of numbers.
  std::vector<double> numbers(const std::string& key, std::size_t count, const std::vector<double>& def,
                              double min, double max);
  // A list of between min_count and max_count numbers (required when min_count > 0).
  std::vector<double> number_list(const std::string& key, std::size_t min_count, std::size_t max_count, double min,
                                  double max);
  // A list of up to max_count strings (absent: def).
  std::vector<std::string> string_list(const std::string& key, const std::vector<std::string>& def, std::size_t max_count);
  ConfigMap map(const std::string& key, bool required = false);
  // A list of mappings (each read with its own ConfigMap).
  std::vector<ConfigMap> maps(const std::string& key, std::size_t max_count);
  bool has(const std::string& key) const;
  // The keys present in the file, in file order (for maps whose keys are names, like textures).
  std::vector<std::string> keys() const;

  // Throws for the first key present in the file that no read asked for.
  void finish() const;

  [[noreturn]] void fail(const std::string& key, const std::string& what) const;
  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }

 private:
  YAML::Node child(const std::string& key);
  std::string full_key(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  [[noreturn]] void fail_at(const YAML::Node& n, const std::string& key, const std::string& what) const;
  double parse_number(const YAML::Node& n, const std::string& key, double min, double max) const;

  YAML::Node node_;
  std::string file_;
  std::string path_;
  std::set<std::string> used_;
};

// A robot or scenario file larger than this is refused before a byte of it is read (real ones are a
// few kilobytes; the limit keeps /dev/zero or a mistaken 3 GB log from filling memory).
inline constexpr std::size_t kConfigFileMaxBytes = 1 << 20;
// The environment variable that overrides the limit (bytes, 1024 to 1 GiB).
inline constexpr const char* kConfigLimitEnv = "ROBOT_CONFIG_MAX_BYTES";
std::size_t config_file_limit_bytes();

// Parses a YAML file: a regular file within the size limit holding exactly one document, a mapping,
// with no key twice in any mapping and no key without a value. Every failure is a ConfigError
// naming the file (and line and key where there is one).
YAML::Node load_yaml_file(const std::string& file);

// `s` with every control character spelled \xNN (for messages that quote what a file says).
std::string printable(const std::string& s);

// Why `name` cannot name a scenario (empty if it can): a scenario is a file of the scenario folder,
// so its name is 1 to 64 of [A-Za-z0-9_-], never a path (no `/`, no `..`).
std::string scenario_name_problem(const std::string& name);

}  // namespace robot::app
