// The SocketCAN transport on its seam: a socketpair(AF_UNIX, SOCK_SEQPACKET) carrying struct
// can_frame records; on a kernel with vcan the same traffic also runs through vcan0.
#include "drivers/socketcan/can_socket.hpp"

#include <gtest/gtest.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstring>

using namespace robot;
using drivers::socketcan::BusState;
using drivers::socketcan::CanFrame;
using drivers::socketcan::CanSocket;

namespace {
struct Pair {
  hal::SimClock clock{5'000};
  CanSocket sock{clock};
  int peer = -1;
  Pair() {
    int fds[2];
    if (socketpair(AF_UNIX, SOCK_SEQPACKET, 0, fds) == 0) {
      sock.adopt(fds[0]);
      peer = fds[1];
    }
  }
  ~Pair() {
    if (peer >= 0) close(peer);
  }
  void send_raw(std::uint32_t can_id, std::initializer_list<std::uint8_t> data) {
    can_frame f{};
    f.can_id = can_id;
    f.can_dlc = static_cast<std::uint8_t>(data.size());
    std::copy(data.begin(), data.end(), f.data);
    ASSERT_EQ(::send(peer, &f, sizeof f, 0), static_cast<ssize_t>(sizeof f));
  }
};
}  // namespace

TEST(CanSocket, ReceivesFramesWithMonotonicTimestamps) {
  Pair p;
  ASSERT_GE(p.peer, 0);
  CanFrame f;
  EXPECT_EQ(p.sock.read(f), hal::Status::NoData);
  p.send_raw(0x181, {0x37, 0x06, 0x10, 0x27});  // a TPDO1 from node 1: statusword 0x0637, ...
  ASSERT_EQ(p.sock.read(f), hal::Status::Ok);
  EXPECT_EQ(f.id, 0x181u);
  EXPECT_EQ(f.dlc, 4);
  EXPECT_EQ(f.data[0], 0x37);
  EXPECT_EQ(f.timestamp_ns, 5'000);
  EXPECT_FALSE(f.extended);
}

TEST(CanSocket, ExactIdFiltersDropEverythingElse) {
  Pair p;
  const std::uint32_t ids[] = {0x181, 0x701};
  ASSERT_EQ(p.sock.set_filters(ids), hal::Status::Ok);
  p.send_raw(0x182, {1});
  p.send_raw(0x701, {0x05});  // heartbeat: operational
  p.send_raw(0x181, {2});
  CanFrame f;
  ASSERT_EQ(p.sock.read(f), hal::Status::Ok);
  EXPECT_EQ(f.id, 0x701u);
  ASSERT_EQ(p.sock.read(f), hal::Status::Ok);
  EXPECT_EQ(f.id, 0x181u);
  EXPECT_EQ(p.sock.count(CanSocket::Counter::RxFiltered), 1u);
}

TEST(CanSocket, ErrorFramesDriveTheBusStateAndAreNotDeliveredAsData) {
  Pair p;
  CanFrame f;
  p.send_raw(CAN_ERR_FLAG | CAN_ERR_CRTL, {0, CAN_ERR_CRTL_TX_WARNING});
  EXPECT_EQ(p.sock.read(f), hal::Status::NoData);
  EXPECT_EQ(p.sock.bus_state(), BusState::Warning);
  p.send_raw(CAN_ERR_FLAG | CAN_ERR_CRTL, {0, CAN_ERR_CRTL_TX_PASSIVE});
  p.sock.read(f);
  EXPECT_EQ(p.sock.bus_state(), BusState::Passive);
  p.send_raw(CAN_ERR_FLAG | CAN_ERR_BUSOFF, {});
  p.sock.read(f);
  EXPECT_EQ(p.sock.bus_state(), BusState::BusOff);
  EXPECT_EQ(p.sock.count(CanSocket::Counter::BusOff), 1u);
  p.send_raw(CAN_ERR_FLAG | CAN_ERR_RESTARTED, {});
  p.send_raw(0x181, {9});
  ASSERT_EQ(p.sock.read(f), hal::Status::Ok);  // the data frame after the error frames
  EXPECT_EQ(f.data[0], 9);
  EXPECT_EQ(p.sock.bus_state(), BusState::ErrorActive);
  EXPECT_EQ(p.sock.count(CanSocket::Counter::ErrorFrames), 4u);
}

TEST(CanSocket, BackToErrorActiveEndsPassiveButNotBusOff) {
  Pair p;
  CanFrame f;
  p.send_raw(CAN_ERR_FLAG | CAN_ERR_CRTL, {0, CAN_ERR_CRTL_RX_PASSIVE});
  p.sock.read(f);
  ASSERT_EQ(p.sock.bus_state(), BusState::Passive);
  p.send_raw(CAN_ERR_FLAG | CAN_ERR_CRTL, {0, CAN_ERR_CRTL_ACTIVE});
  p.sock.read(f);
  EXPECT_EQ(p.sock.bus_state(), BusState::ErrorActive);
  EXPECT_EQ(p.sock.count(CanSocket::Counter::BackToActive), 1u);
  p.send_raw(CAN_ERR_FLAG | CAN_ERR_BUSOFF, {});
  p.sock.read(f);
  p.send_raw(CAN_ERR_FLAG | CAN_ERR_CRTL, {0, CAN_ERR_CRTL_ACTIVE});
  p.sock.read(f);
  EXPECT_EQ(p.sock.bus_state(), BusState::BusOff);  // only a restart ends bus-off
}

TEST(CanSocket, WritesFramesAndReportsAClosedBus) {
  Pair p;
  CanFrame out;
  out.id = 0x80;  // SYNC
  out.dlc = 0;
  ASSERT_EQ(p.sock.write(out), hal::Status::Ok);
  can_frame f{};
  ASSERT_EQ(::recv(p.peer, &f, sizeof f, 0), static_cast<ssize_t>(sizeof f));
  EXPECT_EQ(f.can_id, 0x80u);
  close(p.peer);
  p.peer = -1;
  EXPECT_EQ(p.sock.write(out), hal::Status::Unavailable);  // the other end is gone
  CanFrame in;
  EXPECT_EQ(p.sock.read(in), hal::Status::Unavailable);
  EXPECT_GE(p.sock.count(CanSocket::Counter::NetDown), 1u);
}

TEST(CanSocket, MalformedRecordsAreCountedNotDecoded) {
  Pair p;
  const std::uint8_t junk[5] = {1, 2, 3, 4, 5};
  ASSERT_EQ(::send(p.peer, junk, sizeof junk, 0), 5);
  CanFrame f;
  EXPECT_EQ(p.sock.read(f), hal::Status::NoData);
  EXPECT_EQ(p.sock.count(CanSocket::Counter::Malformed), 1u);
}

TEST(CanSocket, VcanWhenTheKernelHasIt) {
  hal::MonotonicClock clock;
  CanSocket a(clock), b(clock);
  if (a.open("vcan0") != hal::Status::Ok || b.open("vcan0") != hal::Status::Ok)
    GTEST_SKIP() << "needs a vcan0 interface (ip link add dev vcan0 type vcan && ip link set up vcan0)";
  CanFrame out;
  out.id = 0x601;
  out.dlc = 8;
  out.data[0] = 0x40;
  ASSERT_EQ(a.write(out), hal::Status::Ok);
  CanFrame in;
  hal::Status s = hal::Status::NoData;
  for (int i = 0; i < 100 && s != hal::Status::Ok; ++i) {
    s = b.read(in);
    if (s != hal::Status::Ok) usleep(1000);
  }
  ASSERT_EQ(s, hal::Status::Ok);
  EXPECT_EQ(in.id, 0x601u);
}
