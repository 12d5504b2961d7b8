// The SR3000 driver against hal_sim's fake libmesasr.so, loaded by path with dlopen like Mesa's:
// 100 frames checked pixel by pixel against the simulator's noise-free depth and its noise model,
// the wrap at c / (2 f) included; validity from the amplitude threshold; stamps at the middle of
// the integration; unplug and re-open; a missing library named in the error.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <thread>

#include "drivers/sr3000/test/fake_sr3000_rig.hpp"

using namespace robot;
using drivers::sr3000::Sr3000Camera;

namespace {

// Waits (wall clock) for the next frame from the driver.
bool next_frame(Sr3000Camera& cam, hal::TofPool::Lease& lease, double timeout_s = 2.0) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < until) {
    if (cam.read(lease) == hal::Status::Ok) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return false;
}

struct ErrorStats {
  std::uint64_t pixels = 0, outliers = 0;  // outliers: beyond 5 sigma of the noise model
  double sum = 0, sum_sq = 0, max_abs_m = 0;
  void add(double err_m, double sigma_m) {
    const double e = err_m / sigma_m;
    ++pixels;
    sum += e;
    sum_sq += e * e;
    if (std::abs(e) > 5) ++outliers;
    max_abs_m = std::max(max_abs_m, std::abs(err_m));
  }
  double mean() const { return sum / static_cast<double>(pixels); }
  double sd() const { return std::sqrt(sum_sq / static_cast<double>(pixels) - mean() * mean()); }
};

}  // namespace

TEST(Sr3000Fake, HundredFramesMatchTheSimulatorWithinItsNoiseIncludingTheWrap) {
  test::FakeSr3000Rig rig;
  std::string why;
  ASSERT_TRUE(rig.plug_in(why)) << why;
  Sr3000Camera cam(rig.params(), rig.clock);
  ASSERT_EQ(cam.configure(), hal::Status::Ok) << cam.error();
  ASSERT_EQ(cam.rows(), 144);
  ASSERT_EQ(cam.cols(), 176);
  ASSERT_EQ(cam.activate(), hal::Status::Ok);

  const sim::TofSpec& s = rig.camera.spec;
  const render::CameraIntrinsics k = s.intrinsics();
  const double wrap = cam.wrap_distance_m();
  EXPECT_NEAR(wrap, 7.4948, 1e-4);
  ErrorStats near, far;
  std::uint64_t validity_mismatch = 0, far_not_wrapped = 0, frames = 0;
  std::uint32_t last_seq = 0;
  hal::timestamp_ns last_stamp = 0;
  double worst_stamp_error_ms = 0;
  std::vector<double> stamp_error_ms;
  for (int f = 0; f < 100; ++f) {
    hal::TofPool::Lease lease;
    ASSERT_TRUE(next_frame(cam, lease)) << "frame " << f << " did not arrive";
    ASSERT_TRUE(rig.truth_ready.load());
    const hal::TofFrame& fr = lease.meta();
    ++frames;
    EXPECT_EQ(fr.sequence, last_seq + 1);
    EXPECT_GT(fr.timestamp_ns, last_stamp);
    last_seq = fr.sequence;
    last_stamp = fr.timestamp_ns;
    EXPECT_EQ(fr.modulation_frequency_hz, 20e6);
    EXPECT_FLOAT_EQ(fr.integration_time_ms, 10.0F);
    // The capture instant of this frame (the fake renders at the middle of the integration).
    const std::size_t capture = fr.sequence - 1;
    ASSERT_LT(capture, rig.captures.load());
    stamp_error_ms.push_back(std::abs(hal::to_seconds(fr.timestamp_ns - rig.capture_ns[capture])) * 1e3);
    worst_stamp_error_ms = std::max(worst_stamp_error_ms, stamp_error_ms.back());

    const auto* z = reinterpret_cast<const float*>(fr.depth_m.data);
    const auto* a = reinterpret_cast<const std::uint16_t*>(fr.amplitude.data);
    for (int y = 0; y < fr.depth_m.height; ++y)
      for (int x = 0; x < fr.depth_m.width; ++x) {
        const std::size_t i = static_cast<std::size_t>(y * fr.depth_m.width + x);
        const bool valid = std::isfinite(z[i]);
        const bool expected_valid = a[i] >= 300 && std::isfinite(rig.true_z[i]);
        if (valid != expected_valid) ++validity_mismatch;
        if (!valid || !expected_valid) continue;
        const double dx = (x - k.cx) / k.fx, dy = (y - k.cy) / k.fy, ray = std::sqrt(dx * dx + dy * dy + 1);
        const double range = rig.true_z[i] * ray;
        // The sensor model's range noise at this pixel's return, seen as z depth.
        const double sigma = s.depth_noise_m * std::sqrt(s.amplitude_at_1m / std::max<double>(a[i], 1.0)) / ray;
        const double expected_z = std::fmod(range, wrap) / ray;  // what a phase measurement can say
        (range < wrap ? near : far).add(z[i] - expected_z, sigma);
        if (range > wrap && std::abs(z[i] - rig.true_z[i]) < 0.5 * wrap / ray) ++far_not_wrapped;
      }
  }
  cam.deactivate();
  std::nth_element(stamp_error_ms.begin(), stamp_error_ms.begin() + 50, stamp_error_ms.end());
  const double median_stamp_error_ms = stamp_error_ms[50];
  std::printf("SR3000 on fake libmesasr: %llu frames; near wall (< wrap) %llu px, error mean %.3f sd %.3f sigma, "
              ">5 sigma %llu, max %.1f mm; far wall (beyond %.3f m) %llu px, mean %.3f sd %.3f sigma, >5 sigma %llu, "
              "max %.1f mm; validity mismatches %llu; stamp vs capture median %.2f ms, worst %.2f ms\n",
              static_cast<unsigned long long>(frames), static_cast<unsigned long long>(near.pixels), near.mean(), near.sd(),
              static_cast<unsigned long long>(near.outliers), near.max_abs_m * 1e3, wrap,
              static_cast<unsigned long long>(far.pixels), far.mean(), far.sd(), static_cast<unsigned long long>(far.outliers),
              far.max_abs_m * 1e3, static_cast<unsigned long long>(validity_mismatch), median_stamp_error_ms, worst_stamp_error_ms);
  EXPECT_EQ(validity_mismatch, 0u) << "valid must mean amplitude >= threshold and a surface";
  EXPECT_GT(near.pixels, 100u * 5000u);
  EXPECT_GT(far.pixels, 100u * 2000u);
  for (const ErrorStats* st : {&near, &far}) {
    EXPECT_NEAR(st->mean(), 0.0, 0.05);  // unbiased: the low bits masked, the step centred
    EXPECT_NEAR(st->sd(), 1.0, 0.1);     // the noise model's spread, no more
    EXPECT_LT(static_cast<double>(st->outliers), 1e-4 * static_cast<double>(st->pixels));
  }
  EXPECT_EQ(far_not_wrapped, 0u) << "beyond the wrap distance the camera reads range - wrap";
  // Stamped at the middle of the call instead, the median would be 5 ms off (10 ms integration in
  // a 20 ms acquisition); the worst case allows for a busy machine's scheduling.
  EXPECT_LT(median_stamp_error_ms, 1.5) << "frames are stamped at the middle of the integration";
  EXPECT_LT(worst_stamp_error_ms, 10.0);
  const auto counter = [&](const char* name) -> std::uint64_t {
    for (const hal::NamedCounter& c : cam.counters())
      if (std::string(c.name) == name) return c.get();
    return ~0ULL;
  };
  EXPECT_GE(counter("frames"), 100u);
  EXPECT_EQ(counter("acquire_failures"), 0u);
  EXPECT_EQ(counter("bad_images"), 0u);
}

TEST(Sr3000Fake, UnpluggedCameraIsClosedAndOpenedAgain) {
  test::FakeSr3000Rig rig;
  std::string why;
  ASSERT_TRUE(rig.plug_in(why)) << why;
  auto p = rig.params();
  p.reopen_interval_ms = 100;
  Sr3000Camera cam(p, rig.clock);
  ASSERT_EQ(cam.configure(), hal::Status::Ok) << cam.error();
  ASSERT_EQ(cam.activate(), hal::Status::Ok);
  hal::TofPool::Lease lease;
  ASSERT_TRUE(next_frame(cam, lease));
  lease.release();
  rig.plug(nullptr);  // the cable comes out
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(2);
  while (cam.link() != Sr3000Camera::Link::Closed && std::chrono::steady_clock::now() < until)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  EXPECT_EQ(cam.link(), Sr3000Camera::Link::Closed);
  while (cam.read(lease) == hal::Status::Ok) lease.release();  // frames from before the unplug
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_NE(cam.read(lease), hal::Status::Ok) << "no frames while unplugged";
  rig.plug(&rig.camera);  // and goes back in
  ASSERT_TRUE(next_frame(cam, lease, 3.0)) << "the driver opens the camera again";
  EXPECT_EQ(cam.link(), Sr3000Camera::Link::Streaming);
  cam.deactivate();
  std::uint64_t resets = 0, reopens = 0;
  for (const hal::NamedCounter& c : cam.counters()) {
    if (std::string(c.name) == "resets") resets = c.get();
    if (std::string(c.name) == "reopens") reopens = c.get();
  }
  EXPECT_EQ(resets, 1u);
  EXPECT_GE(reopens, 1u);
}

TEST(Sr3000Fake, MissingLibraryIsNamedAndNothingStarts) {
  hal::MonotonicClock clock;
  drivers::sr3000::Sr3000Params p;
  p.library = "/nonexistent/robotd-test/libmesasr.so";
  p.fx = p.fy = 200;
  p.cx = 88;
  p.cy = 72;
  Sr3000Camera cam(p, clock);
  EXPECT_EQ(cam.configure(), hal::Status::Unavailable);
  EXPECT_NE(cam.error().find("/nonexistent/robotd-test/libmesasr.so"), std::string::npos) << cam.error();
  EXPECT_NE(cam.error().find("libmesasr"), std::string::npos);
  EXPECT_EQ(cam.activate(), hal::Status::NotConfigured);
  hal::TofPool::Lease lease;
  EXPECT_EQ(cam.read(lease), hal::Status::NotConfigured);
}

TEST(Sr3000Fake, NoCameraOnUsbIsAClearError) {
  test::FakeSr3000Rig rig;
  std::string why;
  ASSERT_TRUE(rig.plug_in(why)) << why;
  rig.plug(nullptr);
  Sr3000Camera cam(rig.params(), rig.clock);
  EXPECT_EQ(cam.configure(), hal::Status::Unavailable);
  EXPECT_NE(cam.error().find("no SR3000 answered on USB"), std::string::npos) << cam.error();
}
