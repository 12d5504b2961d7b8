// Where each of robotd's threads runs: the pipelines at loops.pipelines (normal scheduling by
// default), the recorder with housekeeping, the IMU just under base I/O, and control a quarter
// period after base I/O in real time.
#include <gtest/gtest.h>

#include "app/robotd/robot_system.hpp"
#include "app/robotd/sim_config.hpp"

using namespace robot;

namespace {
app::RunOptions realtime() {
  app::RunOptions opt;
  opt.mode = app::ExecutionMode::Realtime;
  opt.print_status = false;
  return opt;
}
}  // namespace

TEST(LoopPlacement, PipelinesTakeTheirPlacementFromTheRobotFile) {
  app::RobotConfig cfg = app::load_sim_config("");
  cfg.pipelines = {30, 0};
  app::RobotSystem sys(cfg, realtime());
  ASSERT_NE(sys.find_loop("tof_pipeline"), nullptr);
  ASSERT_NE(sys.find_loop("odometry_fusion"), nullptr);
  for (const runtime::LoopRunner* r : {sys.find_loop("tof_pipeline"), sys.find_loop("odometry_fusion")}) {
    EXPECT_EQ(r->config().priority, 30) << r->config().name;
    EXPECT_EQ(r->config().cpu, 0) << r->config().name;
  }
  ASSERT_NE(sys.imu_runner(), nullptr);
  EXPECT_EQ(sys.imu_runner()->config().priority, cfg.base_io_loop.priority - 4);
}

TEST(LoopPlacement, ByDefaultPipelinesUseTheNormalSchedulerUnderEveryRealtimeLoop) {
  const app::RobotConfig cfg = app::load_sim_config("");
  app::RobotSystem sys(cfg, realtime());
  EXPECT_EQ(sys.find_loop("tof_pipeline")->config().priority, 0);
  EXPECT_EQ(sys.find_loop("odometry_fusion")->config().priority, 0);
  EXPECT_GT(sys.control_runner().config().priority, sys.imu_runner()->config().priority);
  EXPECT_GT(sys.base_io_runner().config().priority, sys.imu_runner()->config().priority);
}

TEST(LoopPlacement, ControlRunsAQuarterPeriodAfterBaseIo) {
  app::RobotConfig cfg = app::load_sim_config("");
  cfg.control_loop.rate_hz = 200;
  app::RobotSystem sys(cfg, realtime());
  EXPECT_EQ(sys.base_io_runner().config().phase_ns, 0);
  EXPECT_EQ(sys.control_runner().config().phase_ns, 1'250'000);
}

TEST(LoopPlacement, TheRecorderRunsWithHousekeeping) {
  app::RobotConfig cfg = app::load_sim_config("");
  cfg.housekeeping_loop.priority = 5;
  cfg.housekeeping_loop.cpu = 1;
  app::RunOptions opt = realtime();
  opt.record_path = ::testing::TempDir() + "/placement.mcap";
  app::RobotSystem sys(cfg, opt);
  ASSERT_EQ(sys.start_devices(), "");
  const runtime::LoopRunner* recorder = nullptr;
  for (const runtime::LoopRunner* r : sys.loops())
    if (std::string(r->config().name) == "recorder") recorder = r;
  ASSERT_NE(recorder, nullptr);
  EXPECT_EQ(recorder->config().priority, 5);
  EXPECT_EQ(recorder->config().cpu, 1);
}
