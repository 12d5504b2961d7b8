// The drive twin is as strict as CiA 301 makes a real drive: each test is a request a real drive
// refuses (or a rule it keeps), sent as raw frames.
#include <gtest/gtest.h>

#include <string>

#include "drivers/canopen/test/twin_wire.hpp"

using robot::test::TwinWire;

TEST(DriveTwinCia301, StoppedNodeAnswersNoSdoSendsNoEmcyAndSpeaksAgainInPreOperational) {
  TwinWire w;
  ASSERT_EQ(w.read(1, 0x1000, 0), 0u);  // pre-operational: SDO served
  w.nmt(0x02, 1);                       // stop
  EXPECT_EQ(w.twin->nmt_state(1), 0x04);
  EXPECT_EQ(w.read(1, 0x1000, 0), ~0u);  // no answer at all
  w.clear();
  w.twin->inject_fault(1, 0x2310);
  w.step(100);
  EXPECT_TRUE(w.frames(0x081).empty());  // no EMCY while stopped
  EXPECT_FALSE(w.frames(0x701).empty());  // the heartbeat goes on (state 0x04)
  w.nmt(0x80, 1);
  ASSERT_EQ(w.frames(0x081).size(), 1u);  // the error, once the node may speak
  EXPECT_EQ(w.frames(0x081)[0].data[0] | w.frames(0x081)[0].data[1] << 8, 0x2310);
  EXPECT_EQ(w.read(1, 0x1000, 0), 0u);
}

TEST(DriveTwinCia301, PdosFlowOnlyWhileOperational) {
  TwinWire w;
  w.clear();
  w.sync();
  EXPECT_TRUE(w.frames(0x381).empty());  // pre-operational: no TPDO on SYNC
  w.send(0x501, {0x06, 0x00, 0x10, 0x00, 0x00, 0x00});  // RPDO4: controlword + 16 counts/s
  w.step();
  EXPECT_EQ(w.twin->target_velocity(1), 0);  // not acted on
  w.nmt(0x01, 1);
  w.clear();
  w.sync();
  EXPECT_EQ(w.frames(0x381).size(), 1u);
  w.send(0x501, {0x06, 0x00, 0x10, 0x00, 0x00, 0x00});
  w.step();
  EXPECT_EQ(w.twin->target_velocity(1), 16);
}

TEST(DriveTwinCia301, MandatoryObjectsAndIdentity) {
  TwinWire w;
  std::uint32_t v = 0;
  EXPECT_EQ(w.read(1, 0x1000, 0, &v), 0u);
  EXPECT_EQ(v, 0x00020192u);
  EXPECT_EQ(w.read(1, 0x1001, 0, &v), 0u);
  EXPECT_EQ(v, 0u);
  EXPECT_EQ(w.read(1, 0x1018, 0, &v), 0u);
  EXPECT_EQ(v, 4u);
  EXPECT_EQ(w.read(1, 0x1018, 1, &v), 0u);
  EXPECT_EQ(v, robot::sim::kTwinVendorId);
  EXPECT_EQ(w.read(1, 0x1018, 2, &v), 0u);
  EXPECT_EQ(v, robot::sim::kTwinProductCode);
  w.twin->set_identity(1, 0x000000AB, 0x00001234);
  EXPECT_EQ(w.read(1, 0x1018, 1, &v), 0u);
  EXPECT_EQ(v, 0xABu);
  EXPECT_EQ(w.read(1, 0x6502, 0, &v), 0u);
  EXPECT_EQ(v & 0x4u, 0x4u);  // profile velocity supported
  EXPECT_EQ(v & 0x1u, 0u);    // profile position not
  EXPECT_EQ(w.read(1, 0x603F, 0, &v), 0u);
  EXPECT_EQ(w.write(1, 0x1018, 1, 5, 4), 0x06010002u);  // read only
}

TEST(DriveTwinCia301, DeviceNameIsASegmentedUpload) {
  TwinWire w;
  auto r = w.sdo(1, {0x40, 0x08, 0x10, 0x00});
  ASSERT_TRUE(r);
  ASSERT_EQ(r->data[0], 0x41);  // segmented, size indicated
  const std::uint32_t size = TwinWire::u32(*r);
  std::string name;
  std::uint8_t toggle = 0;
  for (int i = 0; i < 10; ++i) {
    r = w.sdo(1, {static_cast<std::uint8_t>(0x60 | toggle << 4)});
    ASSERT_TRUE(r);
    ASSERT_EQ((r->data[0] >> 5), 0) << "upload segment response";
    ASSERT_EQ((r->data[0] >> 4) & 1, toggle);
    const int bytes = 7 - ((r->data[0] >> 1) & 7);
    name.append(reinterpret_cast<const char*>(r->data + 1), bytes);
    toggle ^= 1;
    if (r->data[0] & 1) break;
  }
  EXPECT_EQ(name.size(), size);
  EXPECT_EQ(name, robot::sim::drive_twin::device_name());
  // The toggle bit must alternate: the same toggle twice ends the transfer with 0x05030000.
  w.sdo(1, {0x40, 0x08, 0x10, 0x00});
  w.sdo(1, {0x60});
  r = w.sdo(1, {0x60});
  ASSERT_TRUE(r);
  EXPECT_EQ(r->data[0], 0x80);
  EXPECT_EQ(TwinWire::u32(*r), 0x05030000u);
}

TEST(DriveTwinCia301, LengthAndSubIndexAreCheckedWithTheRightAbortCodes) {
  TwinWire w;
  EXPECT_EQ(w.write(1, 0x1017, 0, 0x00010032, 4), 0x06070012u);  // 4 bytes into a U16
  EXPECT_EQ(w.write(1, 0x6083, 0, 5, 2), 0x06070013u);            // 2 bytes into a U32
  std::uint32_t v = 0;
  EXPECT_EQ(w.read(1, 0x1017, 0, &v), 0u);
  EXPECT_EQ(v, 100u);  // not truncated and taken
  EXPECT_EQ(w.read(1, 0x1018, 5), 0x06090011u);
  EXPECT_EQ(w.read(1, 0x6041, 1), 0x06090011u);
  EXPECT_EQ(w.read(1, 0x1804, 1), 0x06020000u);  // four TPDOs, no fifth
  EXPECT_EQ(w.read(1, 0x2000, 0), 0x06020000u);
  EXPECT_EQ(w.write(1, 0x6041, 0, 0, 2), 0x06010002u);
  EXPECT_EQ(w.write(1, 0x1800, 0, 5, 1), 0x06010002u);
  // Expedited without the size: the drive takes its object's size.
  auto r = w.sdo(1, {0x22, 0x17, 0x10, 0x00, 0x32, 0x00, 0x00, 0x00});
  ASSERT_TRUE(r);
  EXPECT_EQ(r->data[0], 0x60);
  EXPECT_EQ(w.read(1, 0x1017, 0, &v), 0u);
  EXPECT_EQ(v, 50u);
}

TEST(DriveTwinCia301, ShortSdoFramesAreServedOrRefusedNeverIgnored) {
  TwinWire w;
  auto r = w.sdo(1, {0x40, 0x00, 0x10, 0x00}, 4);  // an upload request without its padding
  ASSERT_TRUE(r);
  EXPECT_EQ(r->data[0], 0x43);
  r = w.sdo(1, {0x40, 0x00}, 2);  // no multiplexer
  ASSERT_TRUE(r);
  EXPECT_EQ(r->data[0], 0x80);
  EXPECT_EQ(TwinWire::u32(*r), 0x05040001u);
  r = w.sdo(1, {0x2B, 0x17, 0x10, 0x00, 0x32}, 5);  // says 2 data bytes, carries 1
  ASSERT_TRUE(r);
  EXPECT_EQ(r->data[0], 0x80);
}

TEST(DriveTwinCia301, AClientAbortGetsNoAnswerAndEndsTheTransfer) {
  TwinWire w;
  EXPECT_FALSE(w.sdo(1, {0x80, 0x00, 0x10, 0x00, 0x00, 0x00, 0x04, 0x05}));
  w.sdo(1, {0x40, 0x08, 0x10, 0x00});  // start the device name upload
  EXPECT_FALSE(w.sdo(1, {0x80, 0x08, 0x10, 0x00, 0x00, 0x00, 0x04, 0x05}));
  const auto r = w.sdo(1, {0x60});  // its next segment: there is no transfer any more
  ASSERT_TRUE(r);
  EXPECT_EQ(TwinWire::u32(*r), 0x05040001u);
}

TEST(DriveTwinCia301, FourPdosEachWayAllOnAsShippedAndTheirFlagsKept) {
  TwinWire w;
  std::uint32_t v = 0;
  for (int i = 0; i < 4; ++i) {
    ASSERT_EQ(w.read(1, static_cast<std::uint16_t>(0x1400 + i), 1, &v), 0u);
    EXPECT_EQ(v, 0x201u + 0x100u * i);
    ASSERT_EQ(w.read(1, static_cast<std::uint16_t>(0x1800 + i), 1, &v), 0u);
    EXPECT_EQ(v, 0x40000181u + 0x100u * i);  // valid, no RTR
    EXPECT_EQ(w.read(1, static_cast<std::uint16_t>(0x1A00 + i), 0), 0u);
  }
  EXPECT_EQ(w.write(1, 0x1802, 1, 0xC0000381, 4), 0u);  // off, flags as they were
  EXPECT_EQ(w.read(1, 0x1802, 1, &v), 0u);
  EXPECT_EQ(v, 0xC0000381u);
  EXPECT_EQ(w.write(1, 0x1802, 1, 0x00000381, 4), 0x06090030u);  // RTR allowed: this drive serves none
  EXPECT_EQ(w.write(1, 0x1802, 1, 0x60000381, 4), 0x06090030u);  // a 29-bit identifier
  EXPECT_EQ(w.write(1, 0x1803, 1, 0x40000391, 4), 0x06090030u);  // a valid PDO keeps its identifier
  EXPECT_EQ(w.write(1, 0x1A03, 1, 0x606C0020, 4), 0x08000022u);  // mapping while the PDO is valid
  EXPECT_EQ(w.write(1, 0x1802, 2, 252, 1), 0x06090030u);         // RTR-only transmission
  EXPECT_EQ(w.write(1, 0x1402, 1, 0x00000581, 4), 0x06090030u);  // an SDO identifier
}

TEST(DriveTwinCia301, TpdoTransmissionTypesAreHonoured) {
  TwinWire w;
  ASSERT_EQ(w.write(1, 0x1802, 2, 3, 1), 0u);  // TPDO3: every third SYNC
  ASSERT_EQ(w.write(1, 0x1803, 2, 0, 1), 0u);  // TPDO4: on SYNC when its data changed
  w.clear();
  w.nmt(0x01, 1);
  EXPECT_EQ(w.frames(0x181).size(), 1u);  // TPDO1 (event-driven): once on entering operational
  w.clear();
  for (int i = 0; i < 9; ++i) w.sync();
  EXPECT_EQ(w.frames(0x381).size(), 3u);
  EXPECT_EQ(w.frames(0x481).size(), 1u);  // statusword and velocity did not change
  EXPECT_TRUE(w.frames(0x181).empty());   // nor did TPDO1's: no SYNC makes it go
  w.clear();
  w.send(0x501, {0x06, 0x00, 0x00, 0x00, 0x00, 0x00});  // shutdown: the statusword changes
  w.step();
  EXPECT_EQ(w.frames(0x181).size(), 1u);  // event-driven, without a SYNC
  w.sync();
  EXPECT_EQ(w.frames(0x481).size(), 1u);  // acyclic: the change goes out with the next SYNC
  w.clear();
  ASSERT_EQ(w.write(1, 0x1800, 5, 50, 2), 0u);  // TPDO1 event timer 50 ms
  for (int i = 0; i < 20; ++i) w.step(10);
  EXPECT_EQ(w.frames(0x181).size(), 4u);
}

TEST(DriveTwinCia301, RpdoOfTheWrongLengthIsReportedAndAShortOneDropped) {
  TwinWire w;
  w.nmt(0x01, 1);
  w.clear();
  w.send(0x501, {0x06, 0x00, 0x10, 0x00});  // 4 of 6 bytes
  w.step();
  EXPECT_EQ(w.twin->target_velocity(1), 0);
  ASSERT_EQ(w.frames(0x081).size(), 1u);
  EXPECT_EQ(w.frames(0x081)[0].data[0] | w.frames(0x081)[0].data[1] << 8, 0x8210);
  w.send(0x501, {0x06, 0x00, 0x10, 0x00, 0x00, 0x00});
  w.step();
  EXPECT_EQ(w.twin->target_velocity(1), 16);
}

TEST(DriveTwinCia301, ResetCommunicationAndResetNodeRestoreDefaultsAndReboot) {
  TwinWire w;
  ASSERT_EQ(w.write(1, 0x1017, 0, 50, 2), 0u);
  ASSERT_EQ(w.write(1, 0x1802, 1, 0xC0000381, 4), 0u);
  ASSERT_EQ(w.write(1, 0x6060, 0, 3, 1), 0u);
  ASSERT_EQ(w.write(1, 0x6083, 0, 1000, 4), 0u);
  w.nmt(0x01, 1);
  w.clear();
  w.nmt(0x82, 1);  // reset communication
  ASSERT_FALSE(w.frames(0x701).empty());
  EXPECT_EQ(w.frames(0x701)[0].data[0], 0x00);  // boot-up
  EXPECT_EQ(w.twin->nmt_state(1), 0x7F);
  std::uint32_t v = 0;
  EXPECT_EQ(w.read(1, 0x1017, 0, &v), 0u);
  EXPECT_EQ(v, 100u);
  EXPECT_EQ(w.read(1, 0x1802, 1, &v), 0u);
  EXPECT_EQ(v, 0x40000381u);
  EXPECT_EQ(w.read(1, 0x6060, 0, &v), 0u);
  EXPECT_EQ(v, 3u);  // an application object: kept
  w.nmt(0x81, 1);  // reset node
  EXPECT_EQ(w.read(1, 0x6060, 0, &v), 0u);
  EXPECT_EQ(v, 0u);
  EXPECT_EQ(w.read(1, 0x6083, 0, &v), 0u);
  EXPECT_EQ(v, 0u);
}

TEST(DriveTwinCia301, ExtendedAndRemoteFramesAreNotForIt) {
  TwinWire w;
  w.send(0x601 | CAN_EFF_FLAG, {0x40, 0x00, 0x10, 0x00, 0, 0, 0, 0});
  w.send(0x000 | CAN_EFF_FLAG, {0x01, 0x01});
  w.clear();
  w.step();
  EXPECT_TRUE(w.frames(0x581).empty());
  EXPECT_EQ(w.twin->nmt_state(1), 0x7F);
  w.nmt(0x01, 1);
  w.clear();
  w.send(0x381 | CAN_RTR_FLAG, {}, 6);
  w.send(0x601 | CAN_RTR_FLAG, {}, 8);
  w.step();
  EXPECT_TRUE(w.frames(0x381).empty());
  EXPECT_TRUE(w.frames(0x581).empty());
}

TEST(DriveTwinCia301, NmtStateChangesAnnounceThemselvesAndCanBeSlow) {
  TwinWire w;
  w.twin->set_nmt_delay(1, 30);
  w.clear();
  w.nmt(0x01, 1);
  EXPECT_EQ(w.twin->nmt_state(1), 0x7F);  // not yet
  for (int i = 0; i < 3; ++i) w.step(10);
  EXPECT_EQ(w.twin->nmt_state(1), 0x05);
  const auto hb = w.frames(0x701);
  ASSERT_FALSE(hb.empty());
  EXPECT_EQ(hb.back().data[0], 0x05);  // at once, not at the next heartbeat period
}
