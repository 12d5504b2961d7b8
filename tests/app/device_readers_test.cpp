// A camera has one reader: two pipelines on the same camera are a configuration error naming both,
// not two pipelines that each silently see every other frame.
#include <gtest/gtest.h>

#include "app/config/config_error.hpp"
#include "app/robotd/robot_system.hpp"
#include "app/robotd/sim_config.hpp"

using namespace robot;

namespace {
// The message of the configuration error starting a robot with cfg raises ("" if none).
std::string config_error_of(const app::RobotConfig& cfg) {
  app::RunOptions opt;
  opt.print_status = false;
  try {
    app::RobotSystem sys(cfg, opt);
  } catch (const app::ConfigError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(DeviceReaders, TheSecondClaimNamesTheFirstReader) {
  app::DeviceReaders r;
  int camera = 0, other = 0;
  EXPECT_EQ(r.claim(&camera, "scene_reconstruction"), "");
  EXPECT_EQ(r.claim(&other, "tof_odometry"), "");
  EXPECT_EQ(r.claim(&camera, "arm_tracking"), "scene_reconstruction");
}

TEST(DeviceReaders, TwoPipelinesOnTheMonoCameraAreRefused) {
  app::RobotConfig cfg = app::load_sim_config("arm");
  cfg.scene_reconstruction = true;
  cfg.arm_tracking = true;
  const std::string what = config_error_of(cfg);
  ASSERT_FALSE(what.empty()) << "two readers of the mono camera were accepted";
  EXPECT_NE(what.find("arm_tracking"), std::string::npos) << what;
  EXPECT_NE(what.find("scene_reconstruction"), std::string::npos) << what;
  EXPECT_NE(what.find("mono camera"), std::string::npos) << what;
  cfg.arm_tracking = false;
  EXPECT_EQ(config_error_of(cfg), "");
}

TEST(DeviceReaders, TheObstacleStopWithoutTheMonoCameraIsRefusedNotDropped) {
  // A scenario (or robot file) that switches the scene reconstruction on and the camera off: the
  // robot would drive with no obstacle stop and say nothing.
  app::RobotConfig cfg = app::load_sim_config("corridor_blocked");
  ASSERT_TRUE(cfg.scene_reconstruction);
  cfg.sensors.mono.enabled = false;
  const std::string what = config_error_of(cfg);
  ASSERT_FALSE(what.empty()) << "the scene reconstruction started without its camera";
  EXPECT_NE(what.find("estimators.scene_reconstruction"), std::string::npos) << what;
  EXPECT_NE(what.find("mono_camera"), std::string::npos) << what;
}
