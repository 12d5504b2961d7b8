// The MTi twin's rules, each tested over its pty with a bare Xbus master: it is as strict as the
// generation it names, and a rule removed from the twin fails here.
#include <gtest/gtest.h>

#include <cmath>

#include "drivers/xsens/mtdata2_numbers.hpp"
#include "drivers/xsens/test/mti_twin_client.hpp"

using namespace robot;
using test::be;
using test::MtiTwinClient;
namespace xs = robot::drivers::xsens;

namespace {
constexpr std::uint8_t kErr = xs::kError;
sim::MtiTwinOptions legacy_options() {
  sim::MtiTwinOptions o;
  o.generation = sim::MtiGeneration::Legacy2008;
  return o;
}
// The truth every test feeds: facing north (yaw +90 deg in ENU), turning and lying flat.
void facing_north(hal::ImuSample& s) {
  const double h = std::sqrt(0.5);
  s.orientation_xyzw[0] = 0, s.orientation_xyzw[1] = 0, s.orientation_xyzw[2] = h, s.orientation_xyzw[3] = h;
  s.rate_of_turn_radps[0] = 0.1, s.rate_of_turn_radps[1] = 0.2, s.rate_of_turn_radps[2] = 0.3;
  s.acceleration_mps2[0] = 0.5, s.acceleration_mps2[1] = -0.25, s.acceleration_mps2[2] = 9.81;
}
std::vector<std::uint8_t> items(std::initializer_list<std::pair<std::uint16_t, std::uint16_t>> l) {
  std::vector<std::uint8_t> v;
  for (auto [x, r] : l) v.insert(v.end(), {std::uint8_t(x >> 8), std::uint8_t(x), std::uint8_t(r >> 8), std::uint8_t(r)});
  return v;
}
}  // namespace

TEST(MtiTwin, Mti300AnswersTheRequestFormsWithCurrentValuesAndChangesNothing) {
  MtiTwinClient c;
  ASSERT_TRUE(c.twin.measuring());  // powered before anyone listened: streaming its stored configuration
  EXPECT_EQ(c.ask(xs::kGoToConfig).mid, xs::kGoToConfigAck);
  const auto before = c.twin.output_configuration().items();
  const auto conf = c.ask(0x0C);  // ReqConfiguration: the first request of the usual third-party driver
  ASSERT_EQ(conf.mid, 0x0D);
  ASSERT_EQ(conf.data.size(), 118u);
  EXPECT_EQ(be(conf.data, 0, 4), 0x037003F8u);
  EXPECT_EQ(be(conf.data, 4, 2), 1152u);
  EXPECT_EQ(be(conf.data, 98, 4), 0x037003F8u);
  EXPECT_EQ(be(conf.data, 106, 4), 1u);
  const auto fw = c.ask(0x12);
  ASSERT_EQ(fw.mid, 0x13);
  ASSERT_EQ(fw.data.size(), 11u);  // major, minor, revision, build number, svn revision
  EXPECT_EQ(fw.data[0], 1);
  EXPECT_EQ(fw.data[1], 8);
  EXPECT_EQ(c.ask(0x1E).data.size(), 2u);                 // HardwareVersion
  EXPECT_EQ(be(c.ask(0x24).data, 0, 2), 0x01FFu);          // SelftestAck: nine sensors pass
  EXPECT_EQ(c.ask(0x18).data, (std::vector<std::uint8_t>{0x80}));  // baud rate ID: 921k6
  EXPECT_EQ(be(c.ask(0xDA).data, 0, 2), 1u);                // error mode
  EXPECT_EQ(c.ask(0x48).data.size(), 4u);                   // option flags
  EXPECT_EQ(c.ask(0x84).data.size(), 2u);                   // location ID
  EXPECT_EQ(c.ask(0x62).data.size(), 5u * 22);              // five filter profiles
  EXPECT_EQ(c.ask(0xEC, {0x01}).data.size(), 17u);          // RotLocal
  const auto out = c.ask(xs::kSetOutputConfiguration);
  EXPECT_EQ(out.mid, xs::kSetOutputConfigurationAck);
  EXPECT_EQ(out.data, items({{0x1020, 0xFFFF}, {0x1060, 0xFFFF}, {0x2010, 100}, {0xE020, 0xFFFF}}));
  EXPECT_EQ(c.twin.output_configuration().items(), before);
  EXPECT_FALSE(c.twin.measuring());
  EXPECT_EQ(c.twin.errors_sent(), 0u);
  // Legacy configuration messages are not this generation's.
  for (std::uint8_t mid : {0x04, 0xD0, 0xD2, 0xD4, 0x0A}) EXPECT_EQ(c.ask(mid).mid, kErr) << int(mid);
}

TEST(MtiTwin, SettingsAreValidatedKeptAndRestoredToFactoryDefaults) {
  MtiTwinClient c;
  c.ask(xs::kGoToConfig);
  EXPECT_EQ(c.ask(0x18, {0x55}).data, (std::vector<std::uint8_t>{0x20}));  // no such baud rate
  EXPECT_EQ(c.ask(0x18, {0x02}).mid, 0x19);
  EXPECT_EQ(c.ask(0x18).data, (std::vector<std::uint8_t>{0x02}));
  EXPECT_EQ(c.ask(0xDA, {0x00, 0x07}).mid, kErr);  // error modes are 0..3
  EXPECT_EQ(c.ask(0x64, {0x00, 0x10}).data, (std::vector<std::uint8_t>{0x31}));  // no such filter profile
  EXPECT_EQ(c.ask(0x48, {0, 0, 0, 0x05, 0, 0, 0, 0x01}).data, (std::vector<std::uint8_t>{0, 0, 0, 0x04}));
  EXPECT_EQ(c.ask(0x0E).mid, 0x0F);  // RestoreFactoryDef
  EXPECT_EQ(c.ask(0x18).data, (std::vector<std::uint8_t>{0x80}));
  c.ask(xs::kGoToMeasurement);
  EXPECT_EQ(c.ask(0x18, {0x02}).mid, kErr);  // settings only in Config State
  EXPECT_EQ(c.ask(0x0C).mid, kErr);
  EXPECT_EQ(c.ask(xs::kSetOutputConfiguration, items({{0x8020, 100}})).mid, kErr);
  EXPECT_EQ(c.ask(xs::kReqDid).mid, xs::kDeviceId);  // identity in either state
}

TEST(MtiTwin, OutputConfigurationHonoursItemsOrderRatesFormatsAndFrames) {
  MtiTwinClient c;
  facing_north(c.truth);
  c.ask(xs::kGoToConfig);
  const auto ack = c.ask(xs::kSetOutputConfiguration,
                         items({{0x8027, 100},     // rate of turn, NED, float64
                                {0x1020, 0xFFFF},  // packet counter with every packet
                                {0x201A, 50},      // quaternion, NWU, fp16.32
                                {0x4021, 100},     // acceleration, ENU, fp12.20
                                {0x9990, 100},     // no such identifier: left out
                                {0xC020, 400},     // magnetometer: at most 100 Hz
                                {0x2030, 30}}));   // Euler angles: 30 does not divide 400, 25 does
  ASSERT_EQ(ack.mid, xs::kSetOutputConfigurationAck);
  EXPECT_EQ(ack.data, items({{0x8027, 100}, {0x1020, 0xFFFF}, {0x201A, 50}, {0x4021, 100}, {0xC020, 100}, {0x2030, 25}}));
  EXPECT_EQ(c.ask(xs::kGoToMeasurement).mid, xs::kGoToMeasurementAck);
  c.data.clear();
  c.run(1.0);
  ASSERT_NEAR(static_cast<double>(c.data.size()), 100, 1);
  int with_quaternion = 0, with_euler = 0;
  for (const auto& p : c.data) {
    std::vector<std::uint16_t> ids;
    for (std::size_t at = 0; at < p.data.size(); at += 3 + p.data[at + 2]) {
      const auto id = static_cast<std::uint16_t>(be(p.data, at, 2));
      const std::uint8_t* v = p.data.data() + at + 3;
      ids.push_back(id);
      if (id == 0x8027) {
        ASSERT_EQ(p.data[at + 2], 24);
        EXPECT_DOUBLE_EQ(xs::read_number(v + 8, xs::NumberFormat::Float64), -0.2);  // NED body: y right
        EXPECT_DOUBLE_EQ(xs::read_number(v + 16, xs::NumberFormat::Float64), -0.3);  // ... z down
      }
      if (id == 0x201A) {  // facing north in NWU is the identity
        ASSERT_EQ(p.data[at + 2], 24);
        EXPECT_NEAR(xs::read_number(v, xs::NumberFormat::Fp1632), 1.0, 1e-9);
        EXPECT_NEAR(xs::read_number(v + 18, xs::NumberFormat::Fp1632), 0.0, 1e-9);
        ++with_quaternion;
      }
      if (id == 0x4021) {
        ASSERT_EQ(p.data[at + 2], 12);
        EXPECT_NEAR(xs::read_number(v + 8, xs::NumberFormat::Fp1220), 9.81, 1e-6);
      }
      if (id == 0x2030) {
        EXPECT_NEAR(xs::read_number(v + 8, xs::NumberFormat::Float32), 90.0, 1e-4);  // ENU yaw of north
        ++with_euler;
      }
    }
    // The configured order, whatever is due in this packet.
    std::vector<std::uint16_t> order = {0x8027, 0x1020, 0x201A, 0x4021, 0xC020, 0x2030};
    std::size_t k = 0;
    for (std::uint16_t id : ids) {
      while (k < order.size() && order[k] != id) ++k;
      EXPECT_LT(k, order.size()) << std::hex << id;
    }
  }
  EXPECT_NEAR(with_quaternion, 50, 1);  // packets without the item when it is not due
  EXPECT_NEAR(with_euler, 25, 1);
}

TEST(MtiTwin, LegacyModeAndSettingsShapeTheMtData) {
  MtiTwinClient c(legacy_options());
  facing_north(c.truth);
  c.ask(xs::kGoToConfig);
  // The 2008 generation's own power-up default: quaternion + sample counter at 100 Hz.
  EXPECT_EQ(be(c.ask(xs::kSetOutputMode).data, 0, 2), 0x0004u);
  EXPECT_EQ(be(c.ask(xs::kSetOutputSettings).data, 0, 4), 1u);
  EXPECT_EQ(be(c.ask(0x0A).data, 0, 2), 18u);  // ReqDataLength
  // What it does not have, and what it refuses.
  for (std::uint8_t mid : {0xC0, 0x24, 0x1E, 0x48, 0xEC}) EXPECT_EQ(c.ask(mid).mid, kErr) << int(mid);
  EXPECT_EQ(c.ask(xs::kSetPeriod, {0xE1, 0x00}).data, (std::vector<std::uint8_t>{0x03}));  // 57600: period invalid
  EXPECT_EQ(c.ask(xs::kSetOutputMode, {0x00, 0x10}).data, (std::vector<std::uint8_t>{0x21}));  // position: MTi-G only
  EXPECT_EQ(c.ask(xs::kSetOutputSettings, {0, 0, 0, 0x0C}).data, (std::vector<std::uint8_t>{0x21}));  // no 4th orientation
  // Calibrated + orientation, Euler, no magnetometer, NED, sample counter.
  EXPECT_EQ(c.ask(xs::kSetOutputMode, {0x00, 0x06}).mid, 0xD1);
  EXPECT_EQ(c.ask(xs::kSetOutputSettings, {0x80, 0x00, 0x00, 0x45}).mid, 0xD3);
  const auto conf = c.ask(0x0C);
  EXPECT_EQ(be(conf.data, 102, 2), 38u);  // acc, gyr, Euler (9 floats) + counter
  EXPECT_EQ(be(conf.data, 106, 4), 0x80000045u);
  c.ask(xs::kGoToMeasurement);
  c.data.clear();
  c.run(0.5);
  ASSERT_FALSE(c.data.empty());
  const auto& p = c.data.back();
  EXPECT_EQ(p.mid, xs::kMtData);
  ASSERT_EQ(p.data.size(), 38u);
  const auto f = xs::NumberFormat::Float32;
  EXPECT_NEAR(xs::read_number(p.data.data() + 8, f), -9.81, 1e-5);   // NED body z down: gravity reads negative
  EXPECT_NEAR(xs::read_number(p.data.data() + 16, f), -0.2, 1e-6);   // gyr y, right
  EXPECT_NEAR(xs::read_number(p.data.data() + 32, f), 0.0, 1e-4);    // yaw: facing north is 0 in NED
  // Fixed point 12.20 and the default NWU frame: quaternion back, magnetometer still off.
  c.ask(xs::kGoToConfig);
  EXPECT_EQ(c.ask(xs::kSetOutputSettings, {0x00, 0x00, 0x01, 0x41}).mid, 0xD3);
  EXPECT_EQ(be(c.ask(0x0A).data, 0, 2), 6u * 4 + 4u * 4 + 2);
}

TEST(MtiTwin, PowerUpAndResetSendWakeUpAndMeasureUnlessAcknowledged) {
  sim::MtiTwinOptions o;
  o.power_up_at_first_step = true;
  MtiTwinClient c(o);
  EXPECT_TRUE(c.twin.booting());
  c.send(xs::kGoToConfig);  // lost: the device is still booting
  auto got = c.run(0.55);
  EXPECT_TRUE(got.empty());
  got = c.run(0.1);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].mid, xs::kWakeUp);
  c.run(0.2);  // nobody acknowledged: measurement with the stored configuration
  EXPECT_TRUE(c.twin.measuring());
  EXPECT_FALSE(c.data.empty());
  // Reset: acked, then the same boot; this time WakeUpAck keeps it in Config State.
  EXPECT_EQ(c.ask(xs::kReset).mid, 0x41);
  got = c.run(0.65);  // boots for 0.6 s, then waits 0.1 s for the ack
  ASSERT_FALSE(got.empty());
  EXPECT_EQ(got.back().mid, xs::kWakeUp);
  c.send(xs::kWakeUpAck);
  c.data.clear();
  c.run(1.0);
  EXPECT_FALSE(c.twin.measuring());
  EXPECT_TRUE(c.data.empty());
  EXPECT_EQ(c.twin.wakeups_acked(), 1u);
}

TEST(MtiTwin, ConfigurationIsNonVolatileAcrossAPowerCycle) {
  MtiTwinClient c;
  c.ask(xs::kGoToConfig);
  c.ask(xs::kSetOutputConfiguration, items({{0x1060, 0xFFFF}, {0x8020, 40}}));
  c.twin.power_cycle(c.now, 0.6);
  c.run(1.0);
  EXPECT_TRUE(c.twin.measuring());
  EXPECT_EQ(c.twin.configured_rate_hz(), 40);
}

TEST(MtiTwin, SampleTimeFineComesFromTheDriftingDeviceClock) {
  MtiTwinClient c;
  c.twin.set_clock_error_ppm(200);  // a fast crystal: more samples than host seconds say
  c.data.clear();
  c.run(100.0);
  ASSERT_GT(c.data.size(), 100u);
  // Default output: 1020, 1060, 2010 @ 100 Hz, E020: SampleTimeFine is item 2.
  auto stf = [](const test::XbusReply& p) { return be(p.data, 5 + 3, 4); };
  for (std::size_t i = 1; i < c.data.size(); ++i) ASSERT_EQ(stf(c.data[i]) - stf(c.data[i - 1]), 100u) << i;
  // 100 s of host time are 100.02 s of device time: two more samples than a host-clock device.
  EXPECT_EQ(c.data.size(), 10002u);
}
