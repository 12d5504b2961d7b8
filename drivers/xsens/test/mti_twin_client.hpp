#pragma once
// A bare Xbus master on the twin's pty, for the twin's own tests: it writes request frames,
// steps the twin in 1 ms steps of simulated time and collects what comes back.
#include <fcntl.h>
#include <termios.h>
#include <unistd.h>

#include <string>
#include <vector>

#include "drivers/xsens/xbus.hpp"
#include "hal_sim/twins/mti_twin.hpp"
#include "tests/support/run_process.hpp"

namespace robot::test {

struct XbusReply {
  std::uint8_t mid;
  std::vector<std::uint8_t> data;
};

struct MtiTwinClient {
  std::string link = make_temp_dir("mtitwin") + "/ttyMTI";
  sim::MtiTwin twin;
  hal::ImuSample truth;
  hal::timestamp_ns now = 1'000'000'000;
  int fd = -1;
  drivers::xsens::XbusParser parser;
  std::vector<XbusReply> data;  // MTData / MTData2 received, in order

  explicit MtiTwinClient(sim::MtiTwinOptions o = {}) : twin(link, o) {
    twin.step(now, truth);
    fd = ::open(link.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK);
    termios t{};
    ::tcgetattr(fd, &t);
    ::cfmakeraw(&t);
    ::tcsetattr(fd, TCSANOW, &t);
  }
  ~MtiTwinClient() {
    if (fd >= 0) ::close(fd);
  }
  void send(std::uint8_t mid, const std::vector<std::uint8_t>& d = {}) {
    std::uint8_t frame[300];
    const std::size_t n = drivers::xsens::xbus_encode(mid, d.data(), static_cast<std::uint16_t>(d.size()), frame, sizeof frame);
    const ssize_t w = ::write(fd, frame, n);
    (void)w;
  }
  // Steps for `seconds`; returns the non-data messages that arrived (data goes to `data`).
  std::vector<XbusReply> run(double seconds) {
    std::vector<XbusReply> got;
    for (long i = 0; i < static_cast<long>(seconds * 1000); ++i) {
      now += hal::kNsPerMs;
      twin.step(now, truth);
      std::uint8_t buf[4096];
      ssize_t n;
      while ((n = ::read(fd, buf, sizeof buf)) > 0) {
        drivers::xsens::XbusMessage m;
        for (ssize_t k = 0; k < n; ++k)
          if (parser.push(buf[k], m)) {
            XbusReply r{m.mid, std::vector<std::uint8_t>(m.data, m.data + m.length)};
            if (m.mid == drivers::xsens::kMtData || m.mid == drivers::xsens::kMtData2) {
              data.push_back(r);
            } else {
              got.push_back(r);
            }
          }
      }
    }
    return got;
  }
  // Sends one request and returns the first reply (mid 0 if none came within 20 ms).
  XbusReply ask(std::uint8_t mid, const std::vector<std::uint8_t>& d = {}) {
    send(mid, d);
    const auto got = run(0.02);
    return got.empty() ? XbusReply{0, {}} : got.front();
  }
};

inline std::uint32_t be(const std::vector<std::uint8_t>& v, std::size_t at, int n) {
  std::uint32_t x = 0;
  for (int i = 0; i < n; ++i) x = (x << 8) | v.at(at + static_cast<std::size_t>(i));
  return x;
}

}  // namespace robot::test
