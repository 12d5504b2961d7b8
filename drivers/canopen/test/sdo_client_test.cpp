// The SDO client against a hand-written server on a socketpair: the bytes on the wire are the
// ones CiA 301 specifies, typed in here, not produced by our own encoder.
#include "drivers/canopen/sdo_client.hpp"

#include <gtest/gtest.h>
#include <linux/can.h>
#include <sys/socket.h>
#include <unistd.h>

using namespace robot;
using drivers::canopen::SdoClient;

namespace {
struct Bus {
  hal::SimClock clock;
  drivers::socketcan::CanSocket sock{clock};
  int server = -1;
  Bus() {
    int fds[2];
    if (socketpair(AF_UNIX, SOCK_SEQPACKET, 0, fds) == 0) {
      sock.adopt(fds[0]);
      server = fds[1];
    }
  }
  ~Bus() { close(server); }
  can_frame request() {
    can_frame f{};
    EXPECT_EQ(::recv(server, &f, sizeof f, 0), static_cast<ssize_t>(sizeof f));
    return f;
  }
  void answer(std::uint32_t id, std::initializer_list<std::uint8_t> bytes) {
    can_frame f{};
    f.can_id = id;
    f.can_dlc = 8;
    std::copy(bytes.begin(), bytes.end(), f.data);
    ASSERT_EQ(::send(server, &f, sizeof f, 0), static_cast<ssize_t>(sizeof f));
  }
  void deliver(SdoClient& c) {
    drivers::socketcan::CanFrame f;
    while (sock.read(f) == hal::Status::Ok) c.on_frame(f);
  }
};
}  // namespace

TEST(SdoClient, ExpeditedDownloadOfTwoBytes) {
  Bus b;
  SdoClient c(b.sock, 2);
  ASSERT_EQ(c.write(0x6040, 0, 0x000F, 2, 0), hal::Status::Ok);  // controlword := enable operation
  const can_frame req = b.request();
  EXPECT_EQ(req.can_id, 0x602u);
  const std::uint8_t expect[8] = {0x2B, 0x40, 0x60, 0x00, 0x0F, 0x00, 0x00, 0x00};
  for (int i = 0; i < 8; ++i) EXPECT_EQ(req.data[i], expect[i]) << i;
  b.answer(0x582, {0x60, 0x40, 0x60, 0x00, 0, 0, 0, 0});
  b.deliver(c);
  EXPECT_EQ(c.state(), SdoClient::State::Done);
}

TEST(SdoClient, ExpeditedUploadOfFourBytes) {
  Bus b;
  SdoClient c(b.sock, 1);
  ASSERT_EQ(c.read(0x1000, 0, 0), hal::Status::Ok);  // device type
  const can_frame req = b.request();
  EXPECT_EQ(req.data[0], 0x40);
  b.answer(0x581, {0x43, 0x00, 0x10, 0x00, 0x92, 0x01, 0x02, 0x00});  // 0x00020192: a CiA 402 drive
  b.deliver(c);
  ASSERT_EQ(c.state(), SdoClient::State::Done);
  EXPECT_EQ(c.value(), 0x00020192u);
}

TEST(SdoClient, UploadOfOneByteMasksTheUnusedBytes) {
  Bus b;
  SdoClient c(b.sock, 1);
  ASSERT_EQ(c.read(0x6061, 0, 0), hal::Status::Ok);  // modes of operation display
  b.request();
  b.answer(0x581, {0x4F, 0x61, 0x60, 0x00, 0x03, 0xAA, 0xBB, 0xCC});
  b.deliver(c);
  EXPECT_EQ(c.value(), 3u);  // profile velocity mode
}

TEST(SdoClient, AbortCodesAreReported) {
  Bus b;
  SdoClient c(b.sock, 1);
  ASSERT_EQ(c.write(0x2FFF, 1, 1, 1, 0), hal::Status::Ok);
  b.request();
  b.answer(0x581, {0x80, 0xFF, 0x2F, 0x01, 0x00, 0x00, 0x02, 0x06});
  b.deliver(c);
  ASSERT_EQ(c.state(), SdoClient::State::Aborted);
  EXPECT_EQ(c.abort_code(), 0x06020000u);
  EXPECT_STREQ(drivers::canopen::sdo_abort_text(c.abort_code()), "object does not exist in the object dictionary");
}

TEST(SdoClient, TimesOutAndIgnoresOtherNodesAndObjects) {
  Bus b;
  SdoClient c(b.sock, 1, 0.05);
  ASSERT_EQ(c.read(0x6041, 0, 0), hal::Status::Ok);
  b.request();
  b.answer(0x582, {0x4B, 0x41, 0x60, 0x00, 0x37, 0x06, 0, 0});  // node 2
  b.answer(0x581, {0x4B, 0x64, 0x60, 0x00, 0x37, 0x06, 0, 0});  // another object
  b.deliver(c);
  EXPECT_TRUE(c.busy());
  EXPECT_EQ(c.write(0x6040, 0, 6, 2, 0), hal::Status::Overflow);  // one transfer at a time
  c.poll(hal::from_seconds(0.06));
  EXPECT_EQ(c.state(), SdoClient::State::TimedOut);
}
