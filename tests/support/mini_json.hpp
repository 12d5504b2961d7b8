#pragma once
// A small JSON reader for tests: enough to check the reports robotd and robot write.
#include <cstdlib>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace robot::test {

struct Json {
  enum class Type { Null, Bool, Number, String, Array, Object } type = Type::Null;
  bool b = false;
  double num = 0;
  std::string str;
  std::vector<Json> arr;
  std::map<std::string, Json> obj;

  bool has(const std::string& k) const { return type == Type::Object && obj.count(k) > 0; }
  const Json& operator[](const std::string& k) const {
    auto it = obj.find(k);
    if (it == obj.end()) throw std::runtime_error("missing key " + k);
    return it->second;
  }
  // "a.b.c" path lookup.
  const Json& at(const std::string& path) const {
    const Json* j = this;
    std::size_t start = 0;
    while (true) {
      const std::size_t dot = path.find('.', start);
      j = &(*j)[path.substr(start, dot - start)];
      if (dot == std::string::npos) return *j;
      start = dot + 1;
    }
  }
  bool has_path(const std::string& path) const {
    try {
      at(path);
      return true;
    } catch (const std::exception&) {
      return false;
    }
  }
};

class JsonParser {
 public:
  static Json parse(const std::string& s) {
    JsonParser p(s);
    Json j = p.value();
    p.ws();
    if (p.i_ != s.size()) throw std::runtime_error("trailing characters in JSON");
    return j;
  }

 private:
  explicit JsonParser(const std::string& s) : s_(s) {}
  void ws() {
    while (i_ < s_.size() && (s_[i_] == ' ' || s_[i_] == '\n' || s_[i_] == '\t' || s_[i_] == '\r')) ++i_;
  }
  char peek() {
    ws();
    if (i_ >= s_.size()) throw std::runtime_error("unexpected end of JSON");
    return s_[i_];
  }
  void expect(char c) {
    if (peek() != c) throw std::runtime_error(std::string("expected '") + c + "' at " + std::to_string(i_));
    ++i_;
  }
  std::string string() {
    expect('"');
    std::string out;
    while (i_ < s_.size() && s_[i_] != '"') {
      if (s_[i_] == '\\') {
        ++i_;
        const char e = s_.at(i_);
        if (e == 'n') out += '\n';
        else if (e == 't') out += '\t';
        else if (e == 'r') out += '\r';
        else if (e == 'u') { out += '?'; i_ += 4; }
        else out += e;
        ++i_;
      } else {
        out += s_[i_++];
      }
    }
    expect('"');
    return out;
  }
  Json value() {
    Json j;
    const char c = peek();
    if (c == '{') {
      ++i_;
      j.type = Json::Type::Object;
      if (peek() == '}') { ++i_; return j; }
      while (true) {
        const std::string k = string();
        expect(':');
        j.obj[k] = value();
        if (peek() == ',') { ++i_; continue; }
        expect('}');
        return j;
      }
    }
    if (c == '[') {
      ++i_;
      j.type = Json::Type::Array;
      if (peek() == ']') { ++i_; return j; }
      while (true) {
        j.arr.push_back(value());
        if (peek() == ',') { ++i_; continue; }
        expect(']');
        return j;
      }
    }
    if (c == '"') {
      j.type = Json::Type::String;
      j.str = string();
      return j;
    }
    if (s_.compare(i_, 4, "true") == 0) { i_ += 4; j.type = Json::Type::Bool; j.b = true; return j; }
    if (s_.compare(i_, 5, "false") == 0) { i_ += 5; j.type = Json::Type::Bool; return j; }
    if (s_.compare(i_, 4, "null") == 0) { i_ += 4; return j; }
    char* end = nullptr;
    j.num = std::strtod(s_.c_str() + i_, &end);
    if (end == s_.c_str() + i_) throw std::runtime_error("bad JSON value at " + std::to_string(i_));
    i_ = static_cast<std::size_t>(end - s_.c_str());
    j.type = Json::Type::Number;
    return j;
  }
  const std::string& s_;
  std::size_t i_ = 0;
};

}  // namespace robot::test
