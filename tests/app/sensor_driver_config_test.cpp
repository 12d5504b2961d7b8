// sensors.<role>.driver: which driver feeds each camera role, checked against what the driver can
// serve (a mono IIDC camera is no stereo head, a Bumblebee2 no mono camera), its own section read
// with the role's geometry, a section left over for another driver refused, and the real-device
// rule (a hardware robot may enable a camera role once a real driver feeds it).
#include <gtest/gtest.h>

#include <string>

#include "app/config/robot_config.hpp"
#include "tests/support/config_error.hpp"
#include "tests/support/run_process.hpp"

using namespace robot;

namespace {

// hil_cameras.yaml with the text `from` (which must be there) replaced by `to`.
std::string variant(const std::string& from, const std::string& to, const std::string& base = "hil_cameras.yaml") {
  std::string cfg = test::read_file(std::string(ROBOT_SOURCE_DIR "/app/config/") + base);
  const auto at = cfg.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) cfg.replace(at, from.size(), to);
  const std::string path = test::make_temp_dir("sensordrv") + "/robot.yaml";
  test::write_file(path, cfg);
  return path;
}

const std::string kMonoDriver = "    driver: aravis\n    aravis: {camera: 127.0.0.1, pixel_format: Mono8, stream_buffers: 8, pool_slots: 4}\n";

}  // namespace

TEST(SensorDriverConfig, HilCamerasFileNamesTheSr3000AndAravisWithTheRolesGeometry) {
  const app::RobotConfig c = app::load_robot_config(ROBOT_SOURCE_DIR "/app/config/hil_cameras.yaml");
  const app::SensorDrivers& d = c.drivers.sensors;
  EXPECT_EQ(d.tof.driver, "sr3000");
  EXPECT_EQ(d.tof.sr3000.library, "libmesasr.so");
  EXPECT_DOUBLE_EQ(d.tof.sr3000.modulation_hz, 20e6);
  EXPECT_GT(d.tof.sr3000.fx, 100.0);  // the role's intrinsics (176 px over 47.5 deg)
  EXPECT_EQ(d.mono.driver, "aravis");
  EXPECT_EQ(d.mono.aravis.camera, "127.0.0.1");
  EXPECT_EQ(d.mono.aravis.width, 320);
  EXPECT_DOUBLE_EQ(d.mono.aravis.frame_rate_hz, 15.0);
  EXPECT_TRUE(d.forward.simulated());
  EXPECT_TRUE(d.stereo.simulated());
}

TEST(SensorDriverConfig, ADriverThatCannotServeTheRoleIsRefusedNamingWhatCan) {
  const std::string bb = test::config_error_of(variant(kMonoDriver, "    driver: bumblebee2\n"));
  EXPECT_NE(bb.find("sensors.mono_camera.driver"), std::string::npos) << bb;
  EXPECT_NE(bb.find("stereo head"), std::string::npos) << bb;
  EXPECT_NE(bb.find("mono_camera takes sim, aravis, v4l2, dc1394"), std::string::npos) << bb;
  const std::string mono_on_stereo = test::config_error_of(
      variant("  stereo:          # rectified pair for person localisation\n    enabled: false\n",
              "  stereo:\n    enabled: false\n    driver: dc1394\n"));
  EXPECT_NE(mono_on_stereo.find("sensors.stereo.driver"), std::string::npos) << mono_on_stereo;
  EXPECT_NE(mono_on_stereo.find("mono camera driver and cannot feed stereo"), std::string::npos) << mono_on_stereo;
  EXPECT_NE(mono_on_stereo.find("stereo takes sim, bumblebee2"), std::string::npos) << mono_on_stereo;
  const std::string tof = test::config_error_of(variant("    driver: sr3000\n", "    driver: aravis\n"));
  EXPECT_NE(tof.find("cannot feed tof (tof takes sim, sr3000)"), std::string::npos) << tof;
  const std::string mhz = test::config_error_of(variant("    modulation_hz: 20.0e6", "    modulation_hz: 25.0e6"));
  EXPECT_NE(mhz.find("sensors.tof.modulation_hz"), std::string::npos) << mhz;
  EXPECT_NE(mhz.find("40, 30, 21, 20 or 19 MHz"), std::string::npos) << mhz;
  const std::string unknown = test::config_error_of(variant(kMonoDriver, "    driver: gige\n"));
  EXPECT_NE(unknown.find("'gige' is no driver robotd knows"), std::string::npos) << unknown;
}

TEST(SensorDriverConfig, SectionsAreCheckedAndALeftOverSectionIsRefused) {
  const std::string left_over = test::config_error_of(variant("    driver: aravis\n", "    driver: v4l2\n"));
  EXPECT_NE(left_over.find("sensors.mono_camera.aravis"), std::string::npos) << left_over;
  EXPECT_NE(left_over.find("driver is v4l2"), std::string::npos) << left_over;
  const std::string typo = test::config_error_of(variant("stream_buffers: 8", "stream_bufers: 8"));
  EXPECT_NE(typo.find("stream_bufers"), std::string::npos) << typo;
  // A Bumblebee2 needs both cameras' calibration; a rectifying rotation must be one.
  const std::string stereo_on = "  stereo:\n    enabled: true\n    driver: bumblebee2\n";
  const std::string no_cal = test::config_error_of(
      variant("  stereo:          # rectified pair for person localisation\n    enabled: false\n", stereo_on + "    bumblebee2: {guid: 0x00b09d01004a8f21}\n"));
  EXPECT_NE(no_cal.find("sensors.stereo.bumblebee2.left"), std::string::npos) << no_cal;
  const std::string cam = "{fx_px: 400, fy_px: 400, cx_px: 320, cy_px: 240, rectify_rotation: [1, 0, 0, 0, 1, 0, 0, 0.5, 1]}";
  const std::string bad_r = test::config_error_of(variant("  stereo:          # rectified pair for person localisation\n    enabled: false\n",
                                                          stereo_on + "    bumblebee2: {left: " + cam + ", right: " + cam + "}\n"));
  EXPECT_NE(bad_r.find("not a rotation"), std::string::npos) << bad_r;
  // ... and a good one loads, with the rectified pinhole from the role's keys.
  const std::string good = "{fx_px: 400, fy_px: 401, cx_px: 320, cy_px: 240, distortion_k1_k2_p1_p2_k3: [-0.3, 0.1, 0, 0, 0]}";
  const app::RobotConfig c = app::load_robot_config(variant("  stereo:          # rectified pair for person localisation\n    enabled: false\n",
                                                            stereo_on + "    bumblebee2: {guid: 0x00b09d01004a8f21, iso_speed_mbps: 800, left: " + good +
                                                                ", right: " + good + "}\n"));
  const auto& b = c.drivers.sensors.stereo.bumblebee2;
  EXPECT_EQ(b.camera.guid, 0x00b09d01004a8f21ULL);
  EXPECT_EQ(b.camera.video.iso_speed_mbps, 800);
  EXPECT_TRUE(b.right_first);
  EXPECT_EQ(b.rectified.width, 320);
  EXPECT_DOUBLE_EQ(b.left.fy, 401.0);
  EXPECT_DOUBLE_EQ(b.left.distortion[0], -0.3);
}

TEST(SensorDriverConfig, AHardwareRobotMayEnableACameraRoleItsDriverFeeds) {
  // hil.enabled false: the robot itself. A simulated ToF would be refused; the SR3000 driver is not.
  const std::string on_robot = variant("  enabled: true             # devices are twins", "  enabled: false            # devices are twins");
  std::string cfg = test::read_file(on_robot);
  cfg.replace(cfg.find("  tof:             # Mesa SR3000 through its driver (the scenario switches the role on)\n    enabled: false"),
              std::string("  tof:             # Mesa SR3000 through its driver (the scenario switches the role on)\n    enabled: false").size(),
              "  tof:\n    enabled: true");
  test::write_file(on_robot, cfg);
  EXPECT_EQ(test::config_error_of(on_robot), "");
  std::string sim_tof = cfg;
  sim_tof.replace(sim_tof.find("    driver: sr3000\n    sr3000: {library: libmesasr.so, integration_time_ms: 10, amplitude_threshold: 300}\n"),
                  std::string("    driver: sr3000\n    sr3000: {library: libmesasr.so, integration_time_ms: 10, amplitude_threshold: 300}\n").size(), "");
  test::write_file(on_robot, sim_tof);
  const std::string err = test::config_error_of(on_robot);
  EXPECT_NE(err.find("a simulated tof on a robot with real drives"), std::string::npos) << err;
}
