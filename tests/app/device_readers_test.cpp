// A camera has one reader: two pipelines on the same camera are a configuration error naming both,
// not two pipelines that each silently see every other frame.
#include <gtest/gtest.h>

#include "app/config/config_error.hpp"
#include "app/robotd/robot_system.hpp"
#include "app/robotd/sim_config.hpp"

using namespace robot;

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
  app::RunOptions opt;
  opt.print_status = false;
  try {
    app::RobotSystem sys(cfg, opt);
    FAIL() << "two readers of the mono camera were accepted";
  } catch (const app::ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("arm_tracking"), std::string::npos) << what;
    EXPECT_NE(what.find("scene_reconstruction"), std::string::npos) << what;
    EXPECT_NE(what.find("mono camera"), std::string::npos) << what;
  }
  cfg.arm_tracking = false;
  EXPECT_NO_THROW(app::RobotSystem(cfg, opt));
}

TEST(DeviceReaders, TheObstacleStopWithoutTheMonoCameraIsRefusedNotDropped) {
  // A scenario (or robot file) that switches the scene reconstruction on and the camera off: the
  // robot would drive with no obstacle stop and say nothing.
  app::RobotConfig cfg = app::load_sim_config("corridor_blocked");
  ASSERT_TRUE(cfg.scene_reconstruction);
  cfg.sensors.mono.enabled = false;
  app::RunOptions opt;
  opt.print_status = false;
  try {
    app::RobotSystem sys(cfg, opt);
    FAIL() << "the scene reconstruction started without its camera";
  } catch (const app::ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("estimators.scene_reconstruction"), std::string::npos) << what;
    EXPECT_NE(what.find("mono_camera"), std::string::npos) << what;
  }
}
