#pragma once
// A small streaming JSON writer with stable key order and shortest round-trip number formatting,
// so identical runs produce byte-identical reports.
#include <cstdint>
#include <string>
#include <vector>

namespace robot::app {

class JsonWriter {
 public:
  JsonWriter& begin_object(const char* key = nullptr);
  JsonWriter& end_object();
  JsonWriter& begin_array(const char* key = nullptr);
  JsonWriter& end_array();
  JsonWriter& value(const char* key, double v);  // NaN/inf become null
  JsonWriter& value(const char* key, std::int64_t v);
  JsonWriter& value(const char* key, std::uint64_t v);
  JsonWriter& value(const char* key, int v) { return value(key, static_cast<std::int64_t>(v)); }
  JsonWriter& value(const char* key, bool v);
  JsonWriter& value(const char* key, const std::string& v);
  JsonWriter& value(const char* key, const char* v) { return value(key, std::string(v)); }
  JsonWriter& null(const char* key);

  // The document; pretty = two-space indentation, one key per line.
  const std::string& str() const { return out_; }
  // The document on one line (what a `--json` command prints last).
  std::string line() const;
  static std::string escape(const std::string& s);

 private:
  void prefix(const char* key);
  std::string out_;
  std::vector<bool> first_;  // per open container: nothing written yet
};

std::string format_number(double v);

}  // namespace robot::app
