// The robot file's imu section against what each MTi generation can do: the frame and number
// format it is asked for, MTData2 rates that divide 400 Hz, the legacy device's NWU/NED frames.
#include <gtest/gtest.h>

#include <string>

#include "app/config/config_error.hpp"
#include "app/config/robot_config.hpp"
#include "tests/support/config_error.hpp"
#include "tests/support/run_process.hpp"

using namespace robot;

namespace {
// hil.yaml with its imu lines replaced.
std::string imu_file(const std::string& rate, const std::string& protocol, const std::string& frame,
                     const std::string& format = "float32", const std::string& orientation_rate = "0") {
  std::string cfg = test::read_file(ROBOT_SOURCE_DIR "/app/config/hil.yaml");
  auto set = [&](const std::string& key, const std::string& value) {
    const auto at = cfg.find("  " + key + ": ", cfg.find("\nimu:"));
    EXPECT_NE(at, std::string::npos) << key;
    const auto end = cfg.find(' ', cfg.find(": ", at) + 2);
    cfg.replace(at, end - at, "  " + key + ": " + value);
  };
  set("rate_hz", rate);
  set("protocol", protocol);
  set("coordinates", frame);
  set("number_format", format);
  set("orientation_rate_hz", orientation_rate);
  const std::string path = test::make_temp_dir("imucfg") + "/robot.yaml";
  test::write_file(path, cfg);
  return path;
}

}  // namespace

TEST(ImuConfig, FrameFormatAndOrientationRateReachTheDriver) {
  const app::RobotConfig c = app::load_robot_config(imu_file("100", "mtdata2", "ned", "float64", "50"));
  EXPECT_EQ(c.drivers.mti.coordinates, drivers::xsens::CoordinateSystem::Ned);
  EXPECT_EQ(c.drivers.mti.number_format, drivers::xsens::NumberFormat::Float64);
  EXPECT_EQ(c.drivers.mti.orientation_rate_hz, 50);
  const app::RobotConfig l = app::load_robot_config(imu_file("30", "legacy_mtdata", "nwu", "fp1632", "0"));
  EXPECT_EQ(l.drivers.mti.protocol, drivers::xsens::MtiParams::Protocol::LegacyMtData);
  EXPECT_EQ(l.drivers.mti.coordinates, drivers::xsens::CoordinateSystem::Nwu);
}

TEST(ImuConfig, WhatTheDeviceCannotDoIsRefusedNamingTheKey) {
  EXPECT_NE(test::config_error_of(imu_file("30", "mtdata2", "enu")).find("rate_hz"), std::string::npos);
  EXPECT_NE(test::config_error_of(imu_file("100", "mtdata2", "enu", "float32", "200")).find("orientation_rate_hz"), std::string::npos);
  EXPECT_NE(test::config_error_of(imu_file("100", "legacy_mtdata", "enu")).find("coordinates"), std::string::npos);
  EXPECT_NE(test::config_error_of(imu_file("100", "legacy_mtdata", "ned", "float64")).find("number_format"), std::string::npos);
  EXPECT_NE(test::config_error_of(imu_file("100", "mtdata2", "up")).find("coordinates"), std::string::npos);
  EXPECT_EQ(test::config_error_of(imu_file("10", "legacy_mtdata", "ned")), "");  // 10 Hz: period 1152, skip factor 9
}
