#include "app/config/config_map.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

namespace robot::app {

namespace {
std::string range_text(double min, double max) {
  std::ostringstream os;
  os << "[" << min << ", " << max << "]";
  return os.str();
}
}  // namespace

YAML::Node load_yaml_file(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw ConfigError(file, 0, 0, "", "cannot open the file");
  std::stringstream buf;
  buf << in.rdbuf();
  if (buf.str().empty()) throw ConfigError(file, 0, 0, "", "the file is empty");
  try {
    YAML::Node root = YAML::Load(buf.str());
    if (!root.IsMap()) throw ConfigError(file, 1, 1, "", "the top level must be a mapping of sections");
    return root;
  } catch (const YAML::Exception& e) {
    throw ConfigError(file, e.mark.line + 1, e.mark.column + 1, "", "YAML syntax error: " + e.msg);
  }
}

ConfigMap::ConfigMap(YAML::Node node, std::string file, std::string path)
    : node_(std::move(node)), file_(std::move(file)), path_(std::move(path)) {
  if (node_.IsDefined() && !node_.IsNull() && !node_.IsMap()) fail_at(node_, "", "must be a mapping of keys");
}

void ConfigMap::fail(const std::string& key, const std::string& what) const {
  fail_at(node_, key, what);
}

void ConfigMap::fail_at(const YAML::Node& n, const std::string& key, const std::string& what) const {
  const YAML::Mark m = n.IsDefined() ? n.Mark() : YAML::Mark::null_mark();
  const int line = m.is_null() ? 0 : m.line + 1;
  const int col = m.is_null() ? 0 : m.column + 1;
  throw ConfigError(file_, line, col, key.empty() ? path_ : full_key(key), what);
}

bool ConfigMap::has(const std::string& key) const {
  const YAML::Node& self = node_;
  return self.IsMap() && self[key].IsDefined();
}

YAML::Node ConfigMap::child(const std::string& key) {
  used_.insert(key);
  if (!node_.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
  const YAML::Node& self = node_;  // const lookup: never inserts the key
  YAML::Node c = self[key];
  // An absent key yields an "invalid" node that throws on use; hand out a plain undefined one.
  if (!c.IsDefined()) return YAML::Node(YAML::NodeType::Undefined);
  return c;
}

double ConfigMap::parse_number(const YAML::Node& n, const std::string& key, double min, double max) const {
  if (!n.IsScalar()) fail_at(n, key, "must be a number");
  double v = 0;
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    fail_at(n, key, "'" + n.Scalar() + "' is not a number");
  }
  if (!std::isfinite(v)) fail_at(n, key, "must be a finite number");
  if (v < min || v > max) fail_at(n, key, n.Scalar() + " is out of range " + range_text(min, max));
  return v;
}

double ConfigMap::number(const std::string& key, double def, double min, double max) {
  const YAML::Node n = child(key);
  if (!n.IsDefined() || n.IsNull()) return def;
  return parse_number(n, key, min, max);
}

double ConfigMap::required_number(const std::string& key, double min, double max) {
  const YAML::Node n = child(key);
  if (!n.IsDefined() || n.IsNull()) fail(key, "required key is missing (a number in " + range_text(min, max) + ")");
  return parse_number(n, key, min, max);
}

std::int64_t ConfigMap::integer(const std::string& key, std::int64_t def, std::int64_t min, std::int64_t max) {
  const YAML::Node n = child(key);
  if (!n.IsDefined() || n.IsNull()) return def;
  if (!n.IsScalar()) fail_at(n, key, "must be an integer");
  std::int64_t v = 0;
  try {
    v = n.as<std::int64_t>();
  } catch (const YAML::Exception&) {
    fail_at(n, key, "'" + n.Scalar() + "' is not an integer");
  }
  if (v < min || v > max)
    fail_at(n, key, n.Scalar() + " is out of range [" + std::to_string(min) + ", " + std::to_string(max) + "]");
  return v;
}

bool ConfigMap::boolean(const std::string& key, bool def) {
  const YAML::Node n = child(key);
  if (!n.IsDefined() || n.IsNull()) return def;
  try {
    return n.as<bool>();
  } catch (const YAML::Exception&) {
    fail_at(n, key, "'" + (n.IsScalar() ? n.Scalar() : std::string("?")) + "' is not true or false");
  }
}

std::string ConfigMap::string(const std::string& key, const std::string& def, const std::vector<std::string>& allowed) {
  const YAML::Node n = child(key);
  if (!n.IsDefined() || n.IsNull()) return def;
  if (!n.IsScalar()) fail_at(n, key, "must be a string");
  const std::string v = n.Scalar();
  if (!allowed.empty()) {
    bool ok = false;
    std::string list;
    for (const std::string& a : allowed) {
      ok |= (a == v);
      list += (list.empty() ? "" : ", ") + a;
    }
    if (!ok) fail_at(n, key, "'" + v + "' is not one of: " + list);
  }
  return v;
}

std::string ConfigMap::required_string(const std::string& key, const std::vector<std::string>& allowed) {
  if (!has(key)) {
    used_.insert(key);
    fail(key, "required key is missing");
  }
  return string(key, "", allowed);
}

std::vector<std::array<double, 2>> ConfigMap::points(const std::string& key, bool required, double min, double max,
                                                     std::size_t max_count) {
  const YAML::Node n = child(key);
  std::vector<std::array<double, 2>> out;
  if (!n.IsDefined() || n.IsNull()) {
    if (required) fail(key, "required key is missing (a list of [x, y] points)");
    return out;
  }
  if (!n.IsSequence()) fail_at(n, key, "must be a list of [x, y] points");
  if (n.size() > max_count) fail_at(n, key, "has " + std::to_string(n.size()) + " points, at most " + std::to_string(max_count) + " allowed");
  for (std::size_t i = 0; i < n.size(); ++i) {
    const YAML::Node p = n[i];
    const std::string k = key + "[" + std::to_string(i) + "]";
    if (!p.IsSequence() || p.size() != 2) fail_at(p, k, "must be a pair [x, y]");
    out.push_back({parse_number(p[0], k, min, max), parse_number(p[1], k, min, max)});
  }
  if (required && out.empty()) fail_at(n, key, "must hold at least one point");
  return out;
}

std::vector<double> ConfigMap::numbers(const std::string& key, std::size_t count, const std::vector<double>& def,
                                       double min, double max) {
  const YAML::Node n = child(key);
  if (!n.IsDefined() || n.IsNull()) return def;
  if (!n.IsSequence() || n.size() != count)
    fail_at(n, key, "must be a list of " + std::to_string(count) + " numbers");
  std::vector<double> out;
  for (std::size_t i = 0; i < count; ++i) out.push_back(parse_number(n[i], key + "[" + std::to_string(i) + "]", min, max));
  return out;
}

std::vector<double> ConfigMap::number_list(const std::string& key, std::size_t min_count, std::size_t max_count,
                                           double min, double max) {
  const YAML::Node n = child(key);
  std::vector<double> out;
  if (!n.IsDefined() || n.IsNull()) {
    if (min_count > 0) fail(key, "required key is missing (a list of numbers)");
    return out;
  }
  if (!n.IsSequence() || n.size() < min_count || n.size() > max_count)
    fail_at(n, key, "must be a list of " + std::to_string(min_count) + " to " + std::to_string(max_count) + " numbers");
  for (std::size_t i = 0; i < n.size(); ++i) out.push_back(parse_number(n[i], key + "[" + std::to_string(i) + "]", min, max));
  return out;
}

ConfigMap ConfigMap::map(const std::string& key, bool required) {
  const YAML::Node n = child(key);
  if (required && (!n.IsDefined() || n.IsNull())) fail(key, "required section is missing");
  if (n.IsDefined() && !n.IsNull() && !n.IsMap()) fail_at(n, key, "must be a mapping of keys");
  return ConfigMap(n, file_, full_key(key));
}

std::vector<ConfigMap> ConfigMap::maps(const std::string& key, std::size_t max_count) {
  const YAML::Node n = child(key);
  std::vector<ConfigMap> out;
  if (!n.IsDefined() || n.IsNull()) return out;
  if (!n.IsSequence()) fail_at(n, key, "must be a list of mappings");
  if (n.size() > max_count) fail_at(n, key, "at most " + std::to_string(max_count) + " entries allowed");
  for (std::size_t i = 0; i < n.size(); ++i) {
    if (!n[i].IsMap()) fail_at(n[i], key + "[" + std::to_string(i) + "]", "must be a mapping of keys");
    out.emplace_back(n[i], file_, full_key(key) + "[" + std::to_string(i) + "]");
  }
  return out;
}

std::vector<std::string> ConfigMap::keys() const {
  std::vector<std::string> out;
  if (!node_.IsMap()) return out;
  for (auto it = node_.begin(); it != node_.end(); ++it) out.push_back(it->first.Scalar());
  return out;
}

void ConfigMap::finish() const {
  if (!node_.IsMap()) return;
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    const std::string k = it->first.Scalar();
    if (!used_.count(k)) fail_at(it->first, k, "unknown key");
  }
}

}  // namespace robot::app
