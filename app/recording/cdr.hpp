#pragma once
// OMG CDR (little-endian, as ROS 2 writes it): a 4-byte encapsulation header, then fields aligned
// to their own size relative to the end of that header.
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

namespace robot::recording {

class CdrWriter {
 public:
  explicit CdrWriter(std::vector<std::uint8_t>& out) : out_(out) {
    out_.assign(4, 0);
    out_[1] = 0x01;  // encapsulation CDR_LE
  }
  template <typename T>
  void put(T v) {
    align(sizeof(T));
    const std::size_t at = out_.size();
    out_.resize(at + sizeof(T));
    std::memcpy(out_.data() + at, &v, sizeof(T));
  }
  void str(std::string_view s) {  // length includes the terminating NUL
    put<std::uint32_t>(static_cast<std::uint32_t>(s.size() + 1));
    append(s.data(), s.size());
    out_.push_back(0);
  }
  void bytes(const void* p, std::size_t n) {  // sequence<uint8>
    put<std::uint32_t>(static_cast<std::uint32_t>(n));
    append(p, n);
  }
  template <typename T>
  void sequence(const T* p, std::size_t n) {
    put<std::uint32_t>(static_cast<std::uint32_t>(n));
    for (std::size_t i = 0; i < n; ++i) put<T>(p[i]);
  }
  void stamp(std::int64_t ns) {  // builtin_interfaces/Time
    put<std::int32_t>(static_cast<std::int32_t>(ns / 1'000'000'000));
    put<std::uint32_t>(static_cast<std::uint32_t>(ns % 1'000'000'000));
  }

 private:
  void align(std::size_t a) {
    const std::size_t off = out_.size() - 4;
    out_.resize(out_.size() + (a - off % a) % a, 0);
  }
  void append(const void* p, std::size_t n) {
    if (n == 0) return;
    const std::size_t at = out_.size();
    out_.resize(at + n);
    std::memcpy(out_.data() + at, p, n);
  }
  std::vector<std::uint8_t>& out_;
};

class CdrReader {
 public:
  CdrReader(const std::uint8_t* p, std::size_t n) : p_(p), n_(n), pos_(4) { ok_ = n >= 4 && p[1] == 0x01; }
  template <typename T>
  bool get(T& v) {
    align(sizeof(T));
    if (!ok_ || n_ - pos_ < sizeof(T)) return ok_ = false;
    std::memcpy(&v, p_ + pos_, sizeof(T));
    pos_ += sizeof(T);
    return true;
  }
  bool str(std::string& s) {
    std::uint32_t len = 0;
    // The length counts the terminating NUL, which must be there: a corrupt length rarely lands on one.
    if (!get(len) || len == 0 || n_ - pos_ < len || p_[pos_ + len - 1] != 0) return ok_ = false;
    s.assign(reinterpret_cast<const char*>(p_ + pos_), len - 1);
    pos_ += len;
    return true;
  }
  bool stamp(std::int64_t& ns) {
    std::int32_t sec = 0;
    std::uint32_t nsec = 0;
    if (!get(sec) || !get(nsec)) return false;
    if (nsec >= 1'000'000'000u) return ok_ = false;  // builtin_interfaces/Time keeps nanosec below one second
    ns = static_cast<std::int64_t>(sec) * 1'000'000'000 + nsec;
    return true;
  }
  // A sequence<uint8> in place: returns its bytes (nullptr on error).
  const std::uint8_t* bytes(std::uint32_t& n) {
    if (!get(n) || n_ - pos_ < n) {
      ok_ = false;
      return nullptr;
    }
    const std::uint8_t* b = p_ + pos_;
    pos_ += n;
    return b;
  }
  bool ok() const { return ok_; }
  std::size_t left() const { return ok_ ? n_ - pos_ : 0; }

 private:
  void align(std::size_t a) {
    const std::size_t off = pos_ - 4;
    pos_ += (a - off % a) % a;
    if (pos_ > n_) {
      pos_ = n_;
      ok_ = false;
    }
  }
  const std::uint8_t* p_;
  std::size_t n_;
  std::size_t pos_;
  bool ok_;
};

}  // namespace robot::recording
