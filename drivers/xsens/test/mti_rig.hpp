#pragma once
// The MTi driver and its twin on a pty, stepped on a simulated clock as the IMU loop steps them,
// shared by the driver tests. Simulated time: an hour of uptime costs no hour of wall time.
#include <functional>
#include <string>

#include "drivers/hal/clock.hpp"
#include "drivers/xsens/xsens_mti.hpp"
#include "hal_sim/twins/mti_twin.hpp"
#include "tests/support/run_process.hpp"

namespace robot::test {

struct RigOptions {
  bool legacy = false;  // the driver speaks legacy MTData, and the twin is a 2008-generation MTi
  int rate_hz = 100;
  double data_timeout_s = 0.2;
  int orientation_rate_hz = 0;
  drivers::xsens::NumberFormat number_format = drivers::xsens::NumberFormat::Float32;
  // Enu by default for MTData2; a legacy rig asks for the 2008 MTi's own default, NWU.
  drivers::xsens::CoordinateSystem coordinates = drivers::xsens::CoordinateSystem::Enu;
  bool twin_powers_up = false;  // the twin boots (WakeUp) at the first step instead of already measuring
};

struct MtiRig {
  using Counter = drivers::xsens::XsensMti::Counter;

  hal::SimClock clock{1'000'000'000};
  std::string link = make_temp_dir("mti") + "/ttyMTI";
  sim::MtiTwin twin;
  drivers::xsens::XsensMti mti;
  hal::ImuSample truth;
  hal::ImuSample last;
  std::uint64_t samples = 0;
  // Called with every sample the driver hands out and the (simulated) time it was read.
  std::function<void(const hal::ImuSample&, hal::timestamp_ns)> on_sample;

  explicit MtiRig(const RigOptions& o = {}) : twin(link, twin_options(o)), mti(params(o), clock) {
    truth.rate_of_turn_radps[2] = 0.3;
    truth.acceleration_mps2[2] = 9.81;
  }
  static sim::MtiTwinOptions twin_options(const RigOptions& o) {
    sim::MtiTwinOptions t;
    t.generation = o.legacy ? sim::MtiGeneration::Legacy2008 : sim::MtiGeneration::Mti300;
    t.power_up_at_first_step = o.twin_powers_up;
    return t;
  }
  drivers::xsens::MtiParams params(const RigOptions& o) const {
    drivers::xsens::MtiParams p;
    if (o.legacy) p.protocol = drivers::xsens::MtiParams::Protocol::LegacyMtData;
    p.coordinates = o.legacy && o.coordinates == drivers::xsens::CoordinateSystem::Enu ? drivers::xsens::CoordinateSystem::Nwu
                                                                                         : o.coordinates;
    p.number_format = o.number_format;
    p.orientation_rate_hz = o.orientation_rate_hz;
    p.port = link;
    p.rate_hz = o.rate_hz;
    p.data_timeout_s = o.data_timeout_s;
    p.reopen_interval_s = 0.2;
    return p;
  }
  // Advances simulated time in steps of step_ms, stepping twin and driver like the loops do.
  void run(double seconds, int step_ms = 1) {
    const auto steps = static_cast<long>(seconds * 1000 / step_ms);
    for (long i = 0; i < steps; ++i) {
      clock.advance_to(clock.now() + step_ms * hal::kNsPerMs);
      twin.step(clock.now(), truth);
      mti.poll();
      hal::ImuSample s;
      while (mti.read(s) == hal::Status::Ok) {
        ++samples;
        last = s;
        if (on_sample) on_sample(s, clock.now());
      }
    }
  }
  std::uint64_t counter(Counter c) const { return mti.counters()[static_cast<int>(c)].get(); }
};

}  // namespace robot::test
