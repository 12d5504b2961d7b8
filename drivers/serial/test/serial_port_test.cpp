// The serial transport on its seam: a pseudo-terminal stands in for the device's tty.
#include "drivers/serial/serial_port.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <string>

#include "drivers/xsens/xbus.hpp"

using namespace robot;
using drivers::serial::SerialPort;

namespace {
struct Pty {
  int master = -1;
  std::string slave;
  Pty() {
    master = posix_openpt(O_RDWR | O_NOCTTY);
    if (master >= 0 && grantpt(master) == 0 && unlockpt(master) == 0) slave = ptsname(master);
  }
  ~Pty() {
    if (master >= 0) close(master);
  }
};
}  // namespace

TEST(SerialPort, RejectsUnsupportedBaudAndMissingDevices) {
  SerialPort p;
  EXPECT_EQ(p.open("/dev/null", 12345), hal::Status::InvalidArgument);
  EXPECT_EQ(p.open("/dev/robotd-no-such-tty", 115200), hal::Status::Unavailable);
  EXPECT_NE(std::string(p.last_error()).find("robotd-no-such-tty"), std::string::npos);
  EXPECT_EQ(p.open("/dev/null", 115200), hal::Status::Unavailable);  // not a terminal
}

TEST(SerialPort, CarriesXbusFramesBothWaysOverAPty) {
  Pty pty;
  ASSERT_FALSE(pty.slave.empty());
  SerialPort p;
  ASSERT_EQ(p.open(pty.slave, 921600), hal::Status::Ok);
  std::uint8_t frame[16];
  const std::size_t n = drivers::xsens::xbus_encode(drivers::xsens::kGoToConfig, nullptr, 0, frame, sizeof frame);
  ASSERT_EQ(p.write(frame, n), hal::Status::Ok);
  std::uint8_t got[16] = {};
  ASSERT_EQ(::read(pty.master, got, sizeof got), static_cast<ssize_t>(n));
  EXPECT_EQ(got[4], 0xD1);  // raw mode: bytes pass untouched

  const std::uint8_t ack[] = {0xFA, 0xFF, 0x31, 0x00, 0xD0};  // GoToConfigAck, with 0x0D/0x0A-free raw bytes
  ASSERT_EQ(::write(pty.master, ack, sizeof ack), static_cast<ssize_t>(sizeof ack));
  std::uint8_t buf[64];
  std::size_t len = 0, total = 0;
  drivers::xsens::XbusParser parser;
  drivers::xsens::XbusMessage m;
  bool parsed = false;
  for (int i = 0; i < 20 && !parsed; ++i) {
    if (p.read(buf, sizeof buf, len, 50) == hal::Status::Ok) {
      total += len;
      for (std::size_t k = 0; k < len; ++k) parsed |= parser.push(buf[k], m);
    }
  }
  EXPECT_TRUE(parsed);
  EXPECT_EQ(m.mid, drivers::xsens::kGoToConfigAck);
  EXPECT_EQ(total, sizeof ack);
}

TEST(SerialPort, ReadTimesOutWithoutDataAndReportsAVanishedDevice) {
  auto pty = std::make_unique<Pty>();
  ASSERT_FALSE(pty->slave.empty());
  SerialPort p;
  ASSERT_EQ(p.open(pty->slave, 115200), hal::Status::Ok);
  std::uint8_t buf[8];
  std::size_t n = 0;
  EXPECT_EQ(p.read(buf, sizeof buf, n, 20), hal::Status::Timeout);
  const std::string path = pty->slave;
  pty.reset();  // the "cable" is pulled: the master side goes away
  hal::Status s = hal::Status::Timeout;
  for (int i = 0; i < 10 && s != hal::Status::Unavailable; ++i) s = p.read(buf, sizeof buf, n, 20);
  EXPECT_EQ(s, hal::Status::Unavailable);
  EXPECT_FALSE(p.is_open());
  EXPECT_EQ(p.counters()[static_cast<int>(SerialPort::Counter::Disconnects)].get(), 1u);
  EXPECT_NE(p.reopen(), hal::Status::Ok);  // gone for good: reopening fails cleanly, no crash
}
