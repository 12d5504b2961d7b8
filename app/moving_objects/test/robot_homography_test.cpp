// `robot homography` on frames of the simulator's follow world with a known motion (a pure camera
// rotation induces an exact homography whatever the depths): the recovered H agrees with the true
// one to under 1 px mean transfer over the image; with 30 % or more of the corners on the walking
// people, the two-pass selection and RANSAC both stay under 1.5 px. Also: malformed inputs exit 2.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <string>

#include <png.h>

#include "app/moving_objects/test/sim_frames.hpp"
#include "estimation/moving_objects/ego_motion.hpp"
#include "tests/support/mini_json.hpp"
#include "tests/support/run_process.hpp"

namespace mo = robot::moving_objects;
using robot::test::JsonParser;

namespace {

std::string temp_dir() {
  static std::string dir = [] {
    char tmpl[] = "/tmp/robot_homography_test_XXXXXX";
    return std::string(mkdtemp(tmpl));
  }();
  return dir;
}

void write_grey_png(const std::string& path, const std::vector<std::uint8_t>& px, int w, int h) {
  FILE* f = std::fopen(path.c_str(), "wb");
  ASSERT_NE(f, nullptr);
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  png_init_io(png, f);
  png_set_IHDR(png, info, static_cast<png_uint_32>(w), static_cast<png_uint_32>(h), 8, PNG_COLOR_TYPE_GRAY, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int y = 0; y < h; ++y) png_write_row(png, const_cast<png_bytep>(px.data() + static_cast<std::ptrdiff_t>(y) * w));
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  std::fclose(f);
}

robot::test::ProcessResult run_robot(std::vector<std::string> args) {
  robot::test::RunSpec spec;
  spec.argv = std::move(args);
  spec.argv.insert(spec.argv.begin(), ROBOT_BIN);
  return robot::test::run_process(spec);
}

Eigen::Matrix3d run_tool(const std::string& a, const std::string& b, const std::string& method, robot::test::Json* out = nullptr) {
  const auto r = run_robot({"homography", a, b, "--method", method, "--json", "--opencv"});
  // Exit 1 is an estimate the tool calls unhealthy: expected of least squares on frames with movers.
  if (method == "least_squares") EXPECT_TRUE(r.exit_code == 0 || r.exit_code == 1) << r.err;
  else EXPECT_EQ(r.exit_code, 0) << r.err;
  const std::size_t nl = r.out.find_last_of('\n', r.out.size() >= 2 ? r.out.size() - 2 : 0);
  const robot::test::Json j = JsonParser::parse(r.out.substr(nl == std::string::npos ? 0 : nl + 1));
  Eigen::Matrix3d H;
  for (int i = 0; i < 9; ++i) H(i / 3, i % 3) = j["H"].arr.at(static_cast<std::size_t>(i)).num;
  EXPECT_DOUBLE_EQ(H(2, 2), 1.0);
  EXPECT_GT(j["inliers"].num, 0);
  EXPECT_GE(j["matches"].num, j["inliers"].num);
  if (out) *out = j;
  return H;
}

}  // namespace

TEST(RobotHomography, RecoversAKnownCameraRotationOnSimulatorFrames) {
  mo::test::FollowWorld world;
  // Standing at the start of the follow world looking down the room, the camera turns 2.5 deg
  // left and 1 deg down between the frames (the people have not started walking at t = 0).
  const Eigen::Isometry3d a = world.camera({-1.0, 0.5, 1.0}, 0.15, 0.09);
  const Eigen::Isometry3d b = world.camera({-1.0, 0.5, 1.0}, 0.15 + 2.5 * M_PI / 180, 0.09 + 1.0 * M_PI / 180, 0.004);
  const auto fa = world.render(a, 0.0, 1), fb = world.render(b, 0.0, 2);
  const std::string pa = temp_dir() + "/rot_a.png", pb = temp_dir() + "/rot_b.png";
  write_grey_png(pa, fa.grey, 320, 240);
  write_grey_png(pb, fb.grey, 320, 240);
  const Eigen::Matrix3d truth = world.rotation_homography(a, b);
  for (const char* method : {"two_pass", "ransac", "lmeds"}) {
    robot::test::Json j;
    const Eigen::Matrix3d H = run_tool(pa, pb, method, &j);
    const double err = mo::mean_transfer_difference(H, truth, 320, 240);
    double cv_err = -1;
    if (j.at("opencv.ok").b) {
      Eigen::Matrix3d C;
      for (int i = 0; i < 9; ++i) C(i / 3, i % 3) = j.at("opencv.H").arr.at(static_cast<std::size_t>(i)).num;
      cv_err = mo::mean_transfer_difference(C, truth, 320, 240);
    }
    std::printf("[ figures  ] known rotation, %s: mean transfer error %.3f px (%g matches, %g inliers); OpenCV findHomography "
                "(RANSAC) on the same matches %.3f px\n", method, err, j["matches"].num, j["inliers"].num, cv_err);
    std::fflush(stdout);  // before the next fork of the robot tool
    EXPECT_LT(err, 1.0) << method;
  }
}

TEST(RobotHomography, TwoPassAndRansacResistCornersOnWalkingPeople) {
  mo::test::FollowWorld world;
  // In the crossing at t = 9.7 s: the second person walks across about 2 m in front of the camera,
  // the first stands behind, 2 m further; the camera turns between the frames. Four views, turned
  // left towards both, that put 33-38 % of the tracked corners on the people.
  struct View {
    double x, yaw;
  };
  const View views[] = {{6.6, 0.3}, {6.9, 0.3}, {7.1, 0.35}, {6.75, 0.35}};
  const double t = 9.7, dt = 0.08;
  int k = 0;
  for (const View& v : views) {
    const Eigen::Isometry3d a = world.camera({v.x, 0.0, 1.0}, v.yaw, 0.09);
    const Eigen::Isometry3d b = world.camera({v.x, 0.0, 1.0}, v.yaw - 2.0 * M_PI / 180, 0.09 - 0.5 * M_PI / 180);
    const auto fa = world.render(a, t, 3), fb = world.render(b, t + dt, 4);
    const std::string pa = temp_dir() + "/people_a" + std::to_string(k) + ".png", pb = temp_dir() + "/people_b" + std::to_string(k) + ".png";
    ++k;
    write_grey_png(pa, fa.grey, 320, 240);
    write_grey_png(pb, fb.grey, 320, 240);
    // The share of the tracked corners that sit on a person (the library the tool runs, on the same frames).
    mo::EgoMotion ego;
    ego.configure(320, 240, [] {
      mo::EgoMotionParams p;
      p.corners.max_corners = 400;
      return p;
    }());
    ego.step(fa.grey.data(), 320);
    ego.step(fb.grey.data(), 320);
    int on_people = 0;
    for (const auto& p : ego.from()) {
      const std::uint32_t id = fa.ids[static_cast<std::size_t>(static_cast<int>(p.y + 0.5F) * 320 + static_cast<int>(p.x + 0.5F))];
      on_people += id >= robot::sim::kPersonIdBase && id < robot::sim::kArmIdBase;
    }
    const double share = static_cast<double>(on_people) / static_cast<double>(ego.from().size());
    std::printf("[ figures  ] camera at x %.2f m, yaw %.2f rad: %d of %zu tracked corners on the people (%.0f %%)\n", v.x, v.yaw, on_people,
                ego.from().size(), 100 * share);
    std::fflush(stdout);  // before the next fork of the robot tool
    EXPECT_GE(share, 0.295);
    const Eigen::Matrix3d truth = world.rotation_homography(a, b);
    const double ls = mo::mean_transfer_difference(run_tool(pa, pb, "least_squares"), truth, 320, 240);
    EXPECT_GT(ls, 1.0) << "least squares on all the corners should be dragged off by the people";
    for (const char* method : {"two_pass", "ransac"}) {
      const double err = mo::mean_transfer_difference(run_tool(pa, pb, method), truth, 320, 240);
      std::printf("[ figures  ]   %s: mean transfer error %.3f px (least squares on all: %.3f px)\n", method, err, ls);
      std::fflush(stdout);
      EXPECT_LT(err, 1.5) << method << " at x " << v.x << ", yaw " << v.yaw;
    }
  }
}

TEST(RobotHomography, BadInputsExitTwoNamingTheFile) {
  const std::string dir = temp_dir();
  {
    std::ofstream(dir + "/not_an_image.png") << "hello";
  }
  auto r = run_robot({"homography", dir + "/missing.png", dir + "/not_an_image.png", "--json"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("missing.png"), std::string::npos) << r.err;
  r = run_robot({"homography", dir + "/not_an_image.png", dir + "/not_an_image.png"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("not_an_image.png"), std::string::npos) << r.err;
  r = run_robot({"stereo", dir + "/missing_left.png", dir + "/missing_right.png", "--json"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("missing_left.png"), std::string::npos) << r.err;
  r = run_robot({"detect-motion", dir + "/nothing.avi", "--json"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("nothing.avi"), std::string::npos) << r.err;
  std::remove((dir + "/not_an_image.png").c_str());
}
