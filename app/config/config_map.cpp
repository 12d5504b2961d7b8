#include "app/config/config_map.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <sstream>

namespace robot::app {

namespace {
std::string range_text(double min, double max) {
  std::ostringstream os;
  os << "[" << min << ", " << max << "]";
  return os.str();
}

int line_of(const YAML::Node& n) { return n.IsDefined() && !n.Mark().is_null() ? n.Mark().line + 1 : 0; }
int column_of(const YAML::Node& n) { return n.IsDefined() && !n.Mark().is_null() ? n.Mark().column + 1 : 0; }

// The checks yaml-cpp does not make, on the whole tree before any key is read: it keeps only the first of two
// equal keys and turns `key:` with nothing into null, which every read would take as "use the default".
class TreeCheck {
 public:
  explicit TreeCheck(const std::string& file) : file_(file) {}

  void walk(const YAML::Node& n, const std::string& path, int depth) {
    // Aliases share nodes, so a small file can name a huge tree; real robot files are small and flat.
    if (++visited_ > kMaxNodes) fail(n, path, "more than " + std::to_string(kMaxNodes) + " values (aliases expanding?)");
    if (depth > kMaxDepth) fail(n, path, "nested more than " + std::to_string(kMaxDepth) + " levels deep");
    if (n.IsScalar()) {
      if (n.Scalar().find('\0') != std::string::npos) fail(n, path, "contains a NUL character");
    } else if (n.IsSequence()) {
      for (std::size_t i = 0; i < n.size(); ++i) {
        const YAML::Node e = n[i];
        const std::string p = path + "[" + std::to_string(i) + "]";
        if (e.IsNull()) fail(e.Mark().is_null() ? n : e, p, "empty list entry");
        walk(e, p, depth + 1);
      }
    } else if (n.IsMap()) {
      std::map<std::string, int> seen;  // key -> its line
      for (auto it = n.begin(); it != n.end(); ++it) {
        const YAML::Node k = it->first;  // a copy: the iterator's pair is a temporary
        if (!k.IsScalar()) fail(k, path, "keys must be plain names");
        const std::string key = k.Scalar();
        const std::string p = path.empty() ? key : path + "." + key;
        const auto [at, fresh] = seen.emplace(key, line_of(k));
        if (!fresh)
          fail(k, p, "duplicate key (first given at line " + std::to_string(at->second) +
                         "; YAML would silently keep only one of them)");
        if (it->second.IsNull())
          fail(k, p, "has no value (remove the key to take its default, or give a value)");
        walk(it->second, p, depth + 1);
      }
    }
  }

 private:
  static constexpr long kMaxNodes = 1000000;
  static constexpr int kMaxDepth = 32;
  [[noreturn]] void fail(const YAML::Node& n, const std::string& key, const std::string& what) const {
    throw ConfigError(file_, line_of(n), column_of(n), key, what);
  }
  const std::string& file_;
  long visited_ = 0;
};

// The line of the second document's `---` (an empty second document has no node to carry a mark).
int second_document_line(const std::string& text) {
  bool content = false;
  int line = 0;
  for (std::size_t at = 0; at < text.size();) {
    std::size_t end = text.find('\n', at);
    if (end == std::string::npos) end = text.size();
    const std::string l = text.substr(at, end - at);
    ++line;
    const bool marker = l.rfind("---", 0) == 0 && (l.size() == 3 || l[3] == ' ' || l[3] == '\t' || l[3] == '\r');
    if (marker && content) return line;
    const std::size_t first = l.find_first_not_of(" \t\r");
    if (!marker && first != std::string::npos && l[first] != '#' && l[0] != '%') content = true;
    at = end + 1;
  }
  return 0;
}

// Reads at most limit + 1 bytes of a regular file, refusing anything else before a byte is read.
std::string read_limited(const std::string& file) {
  const std::size_t limit = config_file_limit_bytes();
  // O_NONBLOCK: opening a FIFO must not wait for a writer (it is refused just below).
  const int fd = ::open(file.c_str(), O_RDONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC);
  if (fd < 0) throw ConfigError(file, 0, 0, "", std::string("cannot open the file: ") + std::strerror(errno));
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0) throw ConfigError(file, 0, 0, "", std::string("cannot stat the file: ") + std::strerror(errno));
  if (S_ISDIR(st.st_mode)) throw ConfigError(file, 0, 0, "", "is a directory, not a YAML file");
  if (!S_ISREG(st.st_mode))
    throw ConfigError(file, 0, 0, "", "is not a regular file (a device, FIFO or socket): configuration is read from files only");
  if (static_cast<std::uint64_t>(st.st_size) > limit)
    throw ConfigError(file, 0, 0, "", "is " + std::to_string(st.st_size) + " bytes, more than the " + std::to_string(limit) +
                                          "-byte limit for a configuration file (" + kConfigLimitEnv + " raises it)");
  std::string text(static_cast<std::size_t>(st.st_size) + 1, '\0');
  std::size_t got = 0;
  while (got < text.size()) {
    const ssize_t n = ::read(fd, text.data() + got, text.size() - got);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw ConfigError(file, 0, 0, "", std::string("cannot read the file: ") + std::strerror(errno));
    if (n == 0) break;
    got += static_cast<std::size_t>(n);
  }
  if (got > limit)  // it grew since fstat
    throw ConfigError(file, 0, 0, "", "is more than the " + std::to_string(limit) + "-byte limit for a configuration file");
  text.resize(got);
  return text;
}
}  // namespace

std::size_t config_file_limit_bytes() {
  const char* env = std::getenv(kConfigLimitEnv);
  if (!env || !*env) return kConfigFileMaxBytes;
  char* end = nullptr;
  errno = 0;
  const unsigned long long v = std::strtoull(env, &end, 10);
  if (errno != 0 || *end != '\0' || v < 1024 || v > (1ULL << 30) || env[0] == '-')
    throw ConfigError(kConfigLimitEnv, 0, 0, "", std::string("'") + env + "' is not a byte count in [1024, 1073741824]");
  return static_cast<std::size_t>(v);
}

std::string printable(const std::string& s) {
  std::string out;
  for (const char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", u);
      out += buf;
    } else {
      out += c;
    }
  }
  return out;
}

std::string scenario_name_problem(const std::string& name) {
  if (name.empty()) return "a scenario name must not be empty";
  if (name.size() > 64) return "a scenario name is at most 64 characters";
  for (const char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
    if (!ok)
      return "'" + printable(name) + "' is not a scenario name: only letters, digits, '_' and '-' (a name of the scenario folder, never a path)";
  }
  return {};
}

YAML::Node load_yaml_file(const std::string& file) {
  const std::string text = read_limited(file);
  if (text.empty()) throw ConfigError(file, 0, 0, "", "the file is empty");
  try {
    // The second document is found in the text, not with YAML::LoadAll: yaml-cpp 0.7's LoadAll
    // never returns on some inputs (a file holding a single ',': its issue #1040; found by fuzzing).
    if (const int second = second_document_line(text); second > 0)
      throw ConfigError(file, second, 1, "", "a second YAML document ('---'): a robot or scenario file is exactly one document");
    const YAML::Node root = YAML::Load(text);
    if (!root.IsDefined() || root.IsNull()) throw ConfigError(file, 0, 0, "", "the file holds no YAML document");
    if (!root.IsMap()) throw ConfigError(file, 1, 1, "", "the top level must be a mapping of sections");
    TreeCheck(file).walk(root, "", 0);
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
  // At the key's own line when the file gives it, else at the mapping's.
  if (node_.IsMap() && !key.empty())
    for (auto it = node_.begin(); it != node_.end(); ++it)
      if (it->first.IsScalar() && it->first.Scalar() == key) fail_at(it->first, key, what);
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

std::vector<std::string> ConfigMap::string_list(const std::string& key, const std::vector<std::string>& def,
                                                std::size_t max_count) {
  const YAML::Node n = child(key);
  if (!n.IsDefined() || n.IsNull()) return def;
  if (!n.IsSequence() || n.size() > max_count)
    fail_at(n, key, "must be a list of at most " + std::to_string(max_count) + " strings");
  std::vector<std::string> out;
  for (std::size_t i = 0; i < n.size(); ++i) {
    if (!n[i].IsScalar()) fail_at(n[i], key, "item " + std::to_string(i) + " must be a string");
    out.push_back(n[i].Scalar());
  }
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
