// robotd's camera roles through real drivers on their twins (app/config/hil_cameras.yaml): the
// ToF odometry pipeline fed by the SR3000 driver on hal_sim's fake libmesasr.so, against the same
// run with the simulated ToF device (driver: sim); the mono camera role fed by the Aravis driver
// (its plugin) on Aravis's fake GigE camera, which this test starts, beside the CAN, MTi and GPIO
// twins of hil.yaml; a missing vendor library; check-config on a driver the role cannot take.
// The drive twins supervise robotd as real drives do (an RPDO every 80 ms, else a quick stop and a
// latched fault): on a machine loaded by other builds a control-loop stall of 100 ms or more trips
// them in either run alike, and a run whose drives stopped it is run again, twice at most (said so).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <unistd.h>

#include "drivers/aravis/test/fake_gv_camera.hpp"
#include "tests/support/mini_json.hpp"
#include "tests/support/run_process.hpp"

using robot::test::Json;
using robot::test::JsonParser;

namespace {

constexpr const char* kSr3000Lines = "    driver: sr3000\n    sr3000: {library: libmesasr.so, integration_time_ms: 10, amplitude_threshold: 300}\n";
constexpr const char* kAravisLines = "    enabled: true\n    driver: aravis\n";
constexpr int kDurationS = 35;  // the square takes 22 s

std::string hil_cameras_file(const std::string& dir, const std::string& name, bool sim_tof, bool aravis,
                             const std::string& library = "libmesasr.so") {
  std::string cfg = robot::test::read_file(ROBOT_SOURCE_DIR "/app/config/hil_cameras.yaml");
  auto replace = [&](const std::string& from, const std::string& to) {
    const auto at = cfg.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) cfg.replace(at, from.size(), to);
  };
  if (sim_tof) replace(kSr3000Lines, "    driver: sim\n");
  if (library != "libmesasr.so") replace("library: libmesasr.so", "library: " + library);
  if (!aravis) {
    replace(kAravisLines, "    enabled: false\n");
    replace("    aravis: {camera: 127.0.0.1, pixel_format: Mono8, stream_buffers: 8, pool_slots: 4}\n", "");
  }
  const std::string path = dir + "/" + name + ".yaml";
  robot::test::write_file(path, cfg);
  return path;
}

Json run_robotd(const std::string& config, const std::string& dir) {
  const auto p = robot::test::run_args({ROBOTD_BIN, "--config", config, "--duration", std::to_string(kDurationS), "--report", dir, "--quiet"});
  EXPECT_EQ(p.exit_code, 0) << p.err;
  const std::string text = robot::test::read_file(dir + "/report.json");
  EXPECT_FALSE(text.empty()) << p.err;
  return text.empty() ? Json{} : JsonParser::parse(text);
}

// The run of a mission: again, up to twice, if the drive twins latched a fault (see above).
Json run_mission(const std::string& config, const std::string& dir) {
  Json j;
  for (int attempt = 0; attempt < 3; ++attempt) {
    j = run_robotd(config, dir + "-" + std::to_string(attempt));
    if (!j.has_path("safety.state") || j.at("safety.state").str != "drive_fault_latched") break;
    std::printf("[ camera hil ] %s: the drive twins stopped the robot (control loop late by up to %.0f ms): again\n",
                config.c_str(), j.at("control_loop.late_max_us").num / 1000);
  }
  return j;
}

bool within(double a, double b, double rel) { return std::abs(a - b) <= rel * std::max(std::abs(a), std::abs(b)); }

}  // namespace

TEST(RobotdCameraHil, TofOdometryThroughTheSr3000DriverMatchesTheSimulatedDevice) {
  const std::string dir = robot::test::make_temp_dir("camhil");
  const Json drv = run_mission(hil_cameras_file(dir, "sr3000", false, false), dir + "/sr3000");
  const Json sim = run_mission(hil_cameras_file(dir, "sim", true, false), dir + "/sim");
  ASSERT_TRUE(drv.has("tof_odometry") && drv["tof_odometry"].has("frames"));
  ASSERT_TRUE(sim.has("tof_odometry") && sim["tof_odometry"].has("frames"));
  // The driver really fed the pipeline: its counters are in the report, the simulated device's not.
  EXPECT_EQ(drv.at("camera_drivers.tof.driver").str, "sr3000");
  EXPECT_GT(drv.at("camera_drivers.tof.frames").num, 0.8 * 25 * kDurationS);
  EXPECT_EQ(drv.at("camera_drivers.tof.acquire_failures").num, 0.0);
  EXPECT_FALSE(drv["sensors"].has("tof"));
  EXPECT_TRUE(sim["sensors"].has("tof"));
  const Json& a = drv["tof_odometry"];
  const Json& b = sim["tof_odometry"];
  std::printf("[ camera hil ] tof_odometry  sr3000 driver | simulated device (%d s, real time)\n", kDurationS);
  for (const char* k : {"frames", "registrations", "invalid_registrations", "fused_registrations", "gated_registrations",
                        "late_registrations", "fused_final_error_m", "fused_yaw_error_deg", "camera_only_final_error_m", "camera_only_yaw_error_deg",
                        "fused_position_sigma_m"})
    std::printf("[ camera hil ]   %-28s %10.4f | %10.4f\n", k, a[k].num, b[k].num);
  std::printf("[ camera hil ]   %-28s %10.4f | %10.4f\n", "distance_travelled_m", drv["distance_travelled_m"].num,
              sim["distance_travelled_m"].num);
  std::printf("[ camera hil ]   %-28s %10.4f | %10.4f\n", "mission.time_s", drv.at("mission.time_s").num, sim.at("mission.time_s").num);
  ASSERT_TRUE(drv.at("mission.complete").b && sim.at("mission.complete").b) << "both runs must drive the whole square";
  // What the pipeline got and what the robot did: within 10 %.
  for (const char* k : {"frames", "registrations", "fused_registrations"})
    EXPECT_TRUE(within(a[k].num, b[k].num, 0.10)) << k << ": " << a[k].num << " vs " << b[k].num;
  EXPECT_TRUE(within(drv["distance_travelled_m"].num, sim["distance_travelled_m"].num, 0.10));
  EXPECT_TRUE(within(drv.at("mission.time_s").num, sim.at("mission.time_s").num, 0.10));
  // The fusion waits for the camera: a registration reaches it 40-60 ms after its frame through the
  // driver, and applied late it lands on the wrong pose (fused error up to 0.19 m where 0.03 m is
  // usual). On a loaded machine a frame may still come later than the wait: a few, not most.
  EXPECT_LE(a["late_registrations"].num, 0.02 * a["registrations"].num);
  EXPECT_LE(b["late_registrations"].num, 0.02 * b["registrations"].num);
  // The final errors are centimetres and tenths of a degree, and differ between two real-time runs
  // of the same simulated device by far more than 10 % (measured on this machine, simulated device:
  // fused 0.025 / 0.066 / 0.086 m and 0.02 / 0.37 / 1.84 deg): they must stay within that spread,
  // 10 cm / 2.5 deg (fused), 15 cm / 3 deg (camera only, which integrates every registration) or
  // 10 % of the larger, and the covariance within 10 % or 1 cm.
  auto near = [&](const char* k, double floor) {
    EXPECT_LE(std::abs(a[k].num - b[k].num), std::max(floor, 0.10 * std::max(a[k].num, b[k].num)))
        << k << ": " << a[k].num << " vs " << b[k].num;
  };
  near("fused_final_error_m", 0.10);
  near("fused_yaw_error_deg", 2.5);
  near("camera_only_final_error_m", 0.15);
  near("camera_only_yaw_error_deg", 3.0);
  near("fused_position_sigma_m", 0.01);
}

TEST(RobotdCameraHil, MonoCameraRoleThroughTheAravisDriverOnTheFakeGigECamera) {
  if (robot::test::find_fake_gv_camera().empty()) {
    std::printf("needs arv-fake-gv-camera-0.8 (package aravis-tools, scripts/dev setup)\n");
    std::exit(77);
  }
  if (::access(ROBOTD_PLUGIN_DIR "/librobotd_aravis.so", R_OK) != 0) {
    std::printf("needs the Aravis camera plugin (robotd built with libaravis-dev)\n");
    std::exit(77);
  }
  const std::string dir = robot::test::make_temp_dir("camhilgv");
  robot::test::FakeGvCamera camera(dir + "/fake_gv.log");
  ASSERT_TRUE(camera.start());
  ::usleep(500'000);  // the fake camera answers discovery once its socket is bound
  const Json j = run_robotd(hil_cameras_file(dir, "aravis", false, true), dir + "/run");
  const Json& m = j.at("camera_drivers.mono_camera");
  std::printf("[ camera hil ] mono_camera (aravis): %.0f frames in %d s (%.1f /s), failed %.0f, underruns %.0f, "
              "missing packets %.0f, connects %.0f\n",
              m["frames"].num, kDurationS, m["frames"].num / kDurationS, m["failed"].num, m["underruns"].num,
              m["missing_packets"].num, m["connects"].num);
  EXPECT_EQ(m["driver"].str, "aravis");
  EXPECT_GT(m["frames"].num, 0.8 * 15 * kDurationS);  // 15 Hz asked of the camera
  EXPECT_EQ(m["connects"].num, 1.0);
  // UDP on a loaded loopback may lose a packet now and then: counted, and at most 1 % of the frames.
  EXPECT_LE(m["failed"].num, 0.01 * m["frames"].num);
  EXPECT_FALSE(j["sensors"].has("mono_camera"));
  EXPECT_TRUE(j.has("tof_odometry"));  // the ToF through its driver beside it
}

TEST(RobotdCameraHil, MissingVendorLibraryIsAClearErrorNotACrash) {
  const std::string dir = robot::test::make_temp_dir("camhilnolib");
  const auto p = robot::test::run_args({ROBOTD_BIN, "--config", hil_cameras_file(dir, "nolib", false, false, "/nonexistent/libmesasr.so"),
                                        "--duration", "5", "--quiet"});
  EXPECT_EQ(p.term_signal, 0) << p.err;
  EXPECT_EQ(p.exit_code, 1) << p.err;
  EXPECT_NE(p.err.find("/nonexistent/libmesasr.so"), std::string::npos) << p.err;
}

TEST(RobotdCameraHil, CheckConfigRefusesADriverTheRoleCannotTake) {
  const std::string dir = robot::test::make_temp_dir("camhilcheck");
  std::string cfg = robot::test::read_file(ROBOT_SOURCE_DIR "/app/config/hil_cameras.yaml");
  cfg.replace(cfg.find("    driver: aravis\n"), std::string("    driver: aravis\n").size(), "    driver: bumblebee2\n");
  cfg.replace(cfg.find("    aravis: {camera"), cfg.find('\n', cfg.find("    aravis: {camera")) + 1 - cfg.find("    aravis: {camera"), "");
  robot::test::write_file(dir + "/bad.yaml", cfg);
  const auto p = robot::test::run_args({ROBOT_BIN, "check-config", dir + "/bad.yaml"});
  EXPECT_EQ(p.exit_code, 2);
  EXPECT_NE(p.err.find("sensors.mono_camera.driver"), std::string::npos) << p.err;
  EXPECT_NE(p.err.find("bumblebee2"), std::string::npos) << p.err;
  const auto ok = robot::test::run_args({ROBOT_BIN, "check-config", ROBOT_SOURCE_DIR "/app/config/hil_cameras.yaml"});
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
}

// A robotd whose camera plugin is missing (built without libaravis, or not installed) says which
// file it looked for and stops with exit 1 before driving anything.
TEST(RobotdCameraHil, MissingCameraPluginIsAClearErrorNotACrash) {
  const std::string dir = robot::test::make_temp_dir("camhilnoplugin");
  robot::test::RunSpec spec;
  spec.argv = {ROBOTD_BIN, "--config", hil_cameras_file(dir, "noplugin", false, true), "--duration", "5", "--quiet"};
  spec.env = {"ROBOTD_PLUGIN_DIR=" + dir + "/no-plugins-here"};
  const auto p = robot::test::run_process(spec);
  EXPECT_EQ(p.term_signal, 0) << p.err;
  EXPECT_EQ(p.exit_code, 1) << p.err;
  EXPECT_NE(p.err.find("sensors.mono_camera.driver aravis"), std::string::npos) << p.err;
  EXPECT_NE(p.err.find(dir + "/no-plugins-here/librobotd_aravis.so"), std::string::npos) << p.err;
}
