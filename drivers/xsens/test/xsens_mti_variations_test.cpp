// The driver against what real MTi devices do: output in NED or NWU, float64 or fixed point,
// packets without some items, a device streaming its own configuration when the port opens, a
// WakeUp at open, the other generation on the line. The acceptance figures (max error of the
// samples against the motion the simulator fed) are printed.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "drivers/xsens/test/mti_rig.hpp"

using namespace robot;

namespace {
using C = drivers::xsens::XsensMti::Counter;
using S = drivers::xsens::XsensMti::State;
using drivers::xsens::CoordinateSystem;
using drivers::xsens::NumberFormat;

// A motion that visits every orientation and changes at every step: yaw, pitch and roll on
// incommensurate periods, with rates and accelerations of a few units.
void move(hal::ImuSample& s, double t) {
  const double yaw = 2.0 * std::sin(0.7 * t) + 0.3 * t, pitch = 1.2 * std::sin(1.3 * t), roll = 2.5 * std::sin(0.9 * t + 1);
  const double cy = std::cos(yaw / 2), sy = std::sin(yaw / 2), cp = std::cos(pitch / 2), sp = std::sin(pitch / 2),
               cr = std::cos(roll / 2), sr = std::sin(roll / 2);
  s.orientation_xyzw[0] = sr * cp * cy - cr * sp * sy;
  s.orientation_xyzw[1] = cr * sp * cy + sr * cp * sy;
  s.orientation_xyzw[2] = cr * cp * sy - sr * sp * cy;
  s.orientation_xyzw[3] = cr * cp * cy + sr * sp * sy;
  for (int i = 0; i < 3; ++i) {
    s.rate_of_turn_radps[i] = 1.5 * std::sin(2.1 * t + i);
    s.acceleration_mps2[i] = (i == 2 ? 9.81 : 0.0) + 3.0 * std::cos(1.7 * t + 2 * i);
  }
}

struct Errors {
  std::size_t samples = 0, with_orientation = 0;
  double vector = 0, angle_rad = 0;
};

// Streams `seconds` of moving truth and compares each sample the driver gave with the truth the
// twin sent for it (the pty loses nothing, so the last samples pair up one to one).
Errors run_against_truth(test::MtiRig& r, double seconds) {
  std::vector<hal::ImuSample> got;
  r.on_sample = [&](const hal::ImuSample& s, hal::timestamp_ns) { got.push_back(s); };
  r.twin.record_sent(true);
  const long steps = static_cast<long>(seconds * 1000);
  for (long i = 0; i < steps; ++i) {
    move(r.truth, static_cast<double>(i) * 1e-3);
    r.run(0.001);
  }
  Errors e;
  const auto& sent = r.twin.sent();
  const std::size_t n = std::min(got.size(), sent.size());
  for (std::size_t k = 0; k < n; ++k) {
    const hal::ImuSample& a = got[got.size() - n + k];
    const hal::ImuSample& b = sent[sent.size() - n + k];
    for (int i = 0; i < 3; ++i) {
      e.vector = std::max({e.vector, std::fabs(a.rate_of_turn_radps[i] - b.rate_of_turn_radps[i]),
                           std::fabs(a.acceleration_mps2[i] - b.acceleration_mps2[i])});
    }
    if (a.has_orientation) {
      ++e.with_orientation;
      // The rotation between the two, from the chord |a - b| (q and -q are the same rotation):
      // exact to ~1e-16 where acos of the dot product would stop at ~1e-8.
      double dot = 0, chord = 0;
      for (int i = 0; i < 4; ++i) dot += a.orientation_xyzw[i] * b.orientation_xyzw[i];
      for (int i = 0; i < 4; ++i) {
        const double d = a.orientation_xyzw[i] - (dot < 0 ? -1 : 1) * b.orientation_xyzw[i];
        chord += d * d;
      }
      e.angle_rad = std::max(e.angle_rad, 4 * std::asin(std::min(1.0, std::sqrt(chord) / 2)));
    }
  }
  e.samples = n;
  return e;
}

void start(test::MtiRig& r) {
  ASSERT_EQ(r.mti.configure(), hal::Status::Ok);
  ASSERT_EQ(r.mti.activate(), hal::Status::Ok);
  r.run(1.0);
  ASSERT_EQ(r.mti.machine_state(), S::Measuring);
}

void report(const char* what, const Errors& e) {
  std::printf("[acceptance] %s: %zu samples, max |rate|,|acc| error %.3g, max orientation error %.3g rad\n", what,
              e.samples, e.vector, e.angle_rad);
}
}  // namespace

TEST(XsensMtiVariations, NedFloat64SamplesAreRep103WithinFloatPrecision) {
  test::MtiRig r(test::RigOptions{.number_format = NumberFormat::Float64, .coordinates = CoordinateSystem::Ned});
  start(r);
  EXPECT_EQ(r.twin.output_configuration().items()[2].xdi, 0x2017);  // quaternion, NED, float64 as the device took it
  const Errors e = run_against_truth(r, 5.0);
  report("MTi-300 NED float64", e);
  EXPECT_GT(e.samples, 490u);
  EXPECT_EQ(e.with_orientation, e.samples);
  EXPECT_LT(e.vector, 1e-12);
  EXPECT_LT(e.angle_rad, 1e-12);
  EXPECT_EQ(r.counter(C::DecodeErrors), 0u);
  EXPECT_EQ(r.counter(C::ConfigMismatches), 0u);
}

TEST(XsensMtiVariations, NwuAndFixedPointSamplesAreRep103WithinTheFormatsResolution) {
  test::MtiRig r(test::RigOptions{.number_format = NumberFormat::Fp1220, .coordinates = CoordinateSystem::Nwu});
  start(r);
  const Errors e = run_against_truth(r, 3.0);
  report("MTi-300 NWU fp12.20", e);
  EXPECT_LT(e.vector, 1e-6);       // 2^-20 resolution
  EXPECT_LT(e.angle_rad, 1e-5);
  test::MtiRig r2(test::RigOptions{.number_format = NumberFormat::Fp1632, .coordinates = CoordinateSystem::Ned});
  start(r2);
  const Errors e2 = run_against_truth(r2, 3.0);
  report("MTi-300 NED fp16.32", e2);
  EXPECT_LT(e2.vector, 1e-9);
}

TEST(XsensMtiVariations, LegacyDeviceSamplesAreRep103WithinFloatPrecision) {
  test::MtiRig r(test::RigOptions{.legacy = true});  // its default frame, NWU
  start(r);
  EXPECT_EQ(r.twin.legacy_output().settings, 0x00000041u);  // counter, quaternion, magnetometer off
  const Errors e = run_against_truth(r, 5.0);
  report("2008 MTi NWU float32", e);
  EXPECT_GT(e.samples, 490u);
  EXPECT_LT(e.vector, 1e-5);  // float32: 2^-24 of values up to ~13
  EXPECT_LT(e.angle_rad, 1e-6);
  test::MtiRig n(test::RigOptions{.legacy = true, .coordinates = CoordinateSystem::Ned});
  start(n);
  const Errors en = run_against_truth(n, 3.0);
  report("2008 MTi NED float32", en);
  EXPECT_LT(en.vector, 1e-5);
  EXPECT_LT(en.angle_rad, 1e-6);
}

TEST(XsensMtiVariations, PacketsWithoutTheQuaternionAreSamplesWithoutOrientation) {
  test::MtiRig r(test::RigOptions{.rate_hz = 100, .orientation_rate_hz = 25});
  start(r);
  const Errors e = run_against_truth(r, 2.0);
  EXPECT_NEAR(static_cast<double>(e.with_orientation), e.samples / 4.0, 2);
  EXPECT_LT(e.vector, 1e-5);
  EXPECT_EQ(r.counter(C::DecodeErrors), 0u);
  EXPECT_EQ(r.counter(C::PartialPackets), 0u);
}

TEST(XsensMtiVariations, ADeviceStreamingItsOwnConfigurationAtOpenIsConfiguredFirst) {
  test::MtiRig r;
  r.run(0.5);  // the device streams quaternion-only packets before robotd opens the port
  ASSERT_GT(r.twin.data_frames_sent(), 40u);
  start(r);
  EXPECT_EQ(r.counter(C::DecodeErrors), 0u);
  EXPECT_EQ(r.counter(C::PartialPackets), 0u);  // none of its packets reached the decoder
  EXPECT_EQ(r.twin.output_configuration().items().size(), 5u);
  EXPECT_NEAR(r.last.acceleration_mps2[2], 9.81, 1e-5);
}

TEST(XsensMtiVariations, AWakeUpAtOpenIsAcknowledgedAndTheDeviceConfigured) {
  test::MtiRig r(test::RigOptions{.twin_powers_up = true});
  ASSERT_EQ(r.mti.configure(), hal::Status::Ok);
  ASSERT_EQ(r.mti.activate(), hal::Status::Ok);
  r.run(2.0);
  EXPECT_EQ(r.mti.machine_state(), S::Measuring);
  EXPECT_EQ(r.counter(C::WakeUps), 1u);
  EXPECT_EQ(r.twin.wakeups_acked(), 1u);
  EXPECT_GT(r.samples, 50u);
}

TEST(XsensMtiVariations, TheOtherGenerationOnTheLineIsNeverTakenForConfigured) {
  // An MTData2 driver on a 2008 MTi: SetOutputConfiguration is error 0x04, retried, started over.
  test::MtiRig r(test::RigOptions{});
  test::MtiRig legacy_twin(test::RigOptions{.legacy = true});
  drivers::xsens::MtiParams p = r.params(test::RigOptions{});
  p.port = legacy_twin.link;
  drivers::xsens::XsensMti wrong(p, legacy_twin.clock);
  ASSERT_EQ(wrong.configure(), hal::Status::Ok);
  ASSERT_EQ(wrong.activate(), hal::Status::Ok);
  for (int i = 0; i < 3000; ++i) {
    legacy_twin.clock.advance_to(legacy_twin.clock.now() + hal::kNsPerMs);
    legacy_twin.twin.step(legacy_twin.clock.now(), legacy_twin.truth);
    wrong.poll();
  }
  EXPECT_NE(wrong.machine_state(), S::Measuring);
  EXPECT_GE(wrong.counters()[static_cast<int>(C::DeviceErrors)].get(), 3u);
  EXPECT_GE(wrong.counters()[static_cast<int>(C::Restarts)].get(), 1u);
  EXPECT_EQ(wrong.counters()[static_cast<int>(C::Samples)].get(), 0u);
}
