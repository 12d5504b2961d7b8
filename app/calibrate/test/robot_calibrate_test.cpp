// robot calibrate on OpenCV's sample chessboard images (Debian's opencv-doc): intrinsics of the
// left camera, the stereo pair, and the refusals (no board anywhere, a truncated image).
#include <gtest/gtest.h>

#include <filesystem>

#include "tests/support/mini_json.hpp"
#include "tests/support/run_process.hpp"

using namespace robot;

namespace {
const std::string kData = "/usr/share/doc/opencv-doc/examples/data";
bool have_samples() { return std::filesystem::exists(kData + "/left01.jpg") && std::filesystem::exists(kData + "/right01.jpg"); }
}  // namespace

TEST(RobotCalibrate, LeftCameraFromOpenCvSamples) {
  // scripts/dev setup installs opencv-doc: a missing sample is a broken set-up, not a skip.
  ASSERT_TRUE(have_samples()) << "needs opencv-doc's sample images in " << kData << " (./scripts/dev setup)";
  const std::string dir = test::make_temp_dir("calib");
  const auto r = test::run_args({ROBOT_BIN, "calibrate", "--images", kData + "/left*.jpg", "--board", "9x6", "--square", "0.025",
                                 "--out", dir + "/left.yaml", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const test::Json j = test::JsonParser::parse(test::last_line(r.out));
  std::printf("robot calibrate left: rms_px %.4f, fx %.2f, worst %s\n", j["rms_px"].num, j.at("camera.fx_px").num,
              j.at("camera.worst_image").str.c_str());
  EXPECT_LT(j["rms_px"].num, 0.5);
  EXPECT_NEAR(j.at("camera.fx_px").num, 536, 10);
  EXPECT_EQ(j.at("camera.images_used").num, 13);  // left.jpg (a scene, no board) is skipped and named
  EXPECT_EQ(j.at("camera.per_image").arr.size(), 14u);
  EXPECT_FALSE(j.at("camera.per_image").arr[0].obj.at("board_found").b);
  const std::string yaml = test::read_file(dir + "/left.yaml");
  EXPECT_NE(yaml.find("mono_camera:"), std::string::npos);
  EXPECT_NE(yaml.find("distortion_k1_k2_p1_p2_k3:"), std::string::npos);
  EXPECT_GT(std::filesystem::file_size(dir + "/left_corners.png"), 10000u);
}

TEST(RobotCalibrate, StereoPairGivesBaseline) {
  // scripts/dev setup installs opencv-doc: a missing sample is a broken set-up, not a skip.
  ASSERT_TRUE(have_samples()) << "needs opencv-doc's sample images in " << kData << " (./scripts/dev setup)";
  const std::string dir = test::make_temp_dir("calib");
  const auto r = test::run_args({ROBOT_BIN, "calibrate", "--images", kData + "/left*.jpg", "--right", kData + "/right*.jpg", "--board",
                                 "9x6", "--square", "0.025", "--out", dir + "/stereo.yaml", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const test::Json j = test::JsonParser::parse(test::last_line(r.out));
  std::printf("robot calibrate stereo: rms_px %.4f, baseline_m %.4f, pairs %g\n", j["rms_px"].num, j["baseline_m"].num, j["pairs_used"].num);
  EXPECT_LT(j["rms_px"].num, 1.0);
  EXPECT_NEAR(j["baseline_m"].num, 0.084, 0.01);  // OpenCV's sample pair: about 8.4 cm (3.3 squares)
  EXPECT_EQ(j["pairs_used"].num, 13);
  EXPECT_NE(test::read_file(dir + "/stereo.yaml").find("baseline_m:"), std::string::npos);
}

TEST(RobotCalibrate, FolderWithoutABoardExits2) {
  // scripts/dev setup installs opencv-doc: a missing sample is a broken set-up, not a skip.
  ASSERT_TRUE(have_samples()) << "needs opencv-doc's sample images in " << kData << " (./scripts/dev setup)";
  const auto r = test::run_args({ROBOT_BIN, "calibrate", "--images", kData + "/box*.png", "--board", "9x6", "--square", "0.025", "--json"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("no 9x6 chessboard"), std::string::npos) << r.err;
  const auto none = test::run_args({ROBOT_BIN, "calibrate", "--images", "/nonexistent/*.jpg", "--square", "0.025"});
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_NE(none.err.find("no file matches"), std::string::npos) << none.err;
}

TEST(RobotCalibrate, TruncatedImageIsNamed) {
  // scripts/dev setup installs opencv-doc: a missing sample is a broken set-up, not a skip.
  ASSERT_TRUE(have_samples()) << "needs opencv-doc's sample images in " << kData << " (./scripts/dev setup)";
  const std::string dir = test::make_temp_dir("calib");
  const std::string whole = test::read_file(kData + "/left01.jpg");
  test::write_file(dir + "/cut.jpg", whole.substr(0, whole.size() / 2));
  const auto r = test::run_args({ROBOT_BIN, "calibrate", "--images", dir + "/cut.jpg", "--square", "0.025"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(dir + "/cut.jpg: a truncated JPEG"), std::string::npos) << r.err;
}
