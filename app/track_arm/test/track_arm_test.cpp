// The arm model's YAML form, and robot track-arm on a short recording of the arm scenario.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include "app/config/arm_model_yaml.hpp"
#include "app/config/config_error.hpp"
#include "estimation/articulated_tracking/test/test_arm.hpp"
#include "tests/support/mini_json.hpp"
#include "tests/support/run_process.hpp"

namespace robot::app {
namespace {

TEST(ArmModelYaml, RoundTripIsExact) {
  articulated::ArmModel m = articulated::test::make_test_arm(3);
  m.links[1].length_known = false;
  m.joints[2].offset_m = Eigen::Vector3d(0.01, -0.02, 1.0 / 3.0);
  m.camera.k1 = -0.1;
  const articulated::ArmModel r = arm_model_from_yaml(arm_model_to_yaml(m), "test");
  ASSERT_EQ(r.joint_count(), m.joint_count());
  ASSERT_EQ(r.link_count(), m.link_count());
  ASSERT_EQ(r.feature_count(), m.feature_count());
  EXPECT_EQ(r.joints[2].offset_m, m.joints[2].offset_m);
  EXPECT_EQ(r.joints[1].axis, m.joints[1].axis);
  EXPECT_EQ(r.links[0].length_m, m.links[0].length_m);
  EXPECT_FALSE(r.links[1].length_known);
  EXPECT_EQ(r.links[1].texture_offset, m.links[1].texture_offset);
  for (int f = 0; f < m.feature_count(); ++f) {
    EXPECT_EQ(r.features[static_cast<std::size_t>(f)].lateral_m, m.features[static_cast<std::size_t>(f)].lateral_m);
    EXPECT_EQ(r.features[static_cast<std::size_t>(f)].from_end, m.features[static_cast<std::size_t>(f)].from_end);
  }
  EXPECT_EQ(r.camera.fx, m.camera.fx);
  EXPECT_EQ(r.camera.k1, m.camera.k1);
  EXPECT_NEAR((r.T_world_cam.matrix() - m.T_world_cam.matrix()).norm(), 0.0, 1e-12);
  EXPECT_EQ(r.texture.seed, m.texture.seed);
}

TEST(ArmModelYaml, DenavitHartenbergJointsBecomeTheChain) {
  // The same arm with its joints given as DH parameters: yaw about z, then the shoulder and elbow.
  std::string y = arm_model_to_yaml(articulated::test::make_test_arm(3));
  const std::size_t a = y.find("joints:\n"), b = y.find("links:\n");
  y.replace(a, b - a,
            "joints:\n"
            "  - {dh: {a_m: 0, d_m: 0, alpha_deg: 90, theta_deg: 0}}\n"
            "  - {dh: {a_m: 0.4, d_m: 0, alpha_deg: 0, theta_deg: 0}}\n"
            "  - {dh: {a_m: 0.32, d_m: 0.05, alpha_deg: 0, theta_deg: 0}}\n");
  const articulated::ArmModel m = arm_model_from_yaml(y, "dh.yaml");
  ASSERT_EQ(m.joint_count(), 3);
  EXPECT_EQ(m.joints[1].axis, Eigen::Vector3d::UnitZ());
  EXPECT_NEAR((m.joints[1].fixed_rotation - Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix()).norm(), 0, 1e-12);
  EXPECT_NEAR((m.joints[2].offset_m - Eigen::Vector3d(0, 0, 0)).norm(), 0, 1e-12);  // a_1 is link 0's length
  // A DH a_m that disagrees with the length of the link the joint carries is refused.
  std::string bad = y;
  bad.replace(bad.find("a_m: 0.4"), 8, "a_m: 0.5");
  try {
    arm_model_from_yaml(bad, "dh.yaml");
    FAIL() << "accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("a_m"), std::string::npos) << e.what();
  }
  // Round trip keeps the fixed rotations.
  const articulated::ArmModel r = arm_model_from_yaml(arm_model_to_yaml(m), "t");
  EXPECT_NEAR((r.joints[1].fixed_rotation - m.joints[1].fixed_rotation).norm(), 0, 1e-12);
}

TEST(ArmModelYaml, MistakesNameTheSourceAndKey) {
  const std::string good = arm_model_to_yaml(articulated::test::make_test_arm(3));
  auto error_of = [](const std::string& text) -> std::string {
    try {
      arm_model_from_yaml(text, "model.yaml");
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "";
  };
  std::string bad = good;
  bad.replace(bad.find("length_m: "), 10, "length_mm: ");
  EXPECT_NE(error_of(bad).find("length_m"), std::string::npos) << error_of(bad);
  EXPECT_NE(error_of(bad).find("model.yaml"), std::string::npos);
  bad = good;
  bad.replace(bad.find("min_deg: "), 9, "min_deg: 500, old_min_deg: ");
  EXPECT_NE(error_of(bad).find("min_deg"), std::string::npos) << error_of(bad);
  EXPECT_NE(error_of("joints: [unclosed").find("model.yaml"), std::string::npos);
  EXPECT_NE(error_of("- a list").find("mapping"), std::string::npos);
}

class TrackArmTool : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::string(test::make_temp_dir("track_arm"));
    const auto p = test::run_args({ROBOT_BIN, "sim", "arm", "--seconds", "8", "--seed", "2", "--out", *dir_ + "/a.mcap"});
    ASSERT_EQ(p.exit_code, 0) << p.err;
  }
  static std::string* dir_;
};
std::string* TrackArmTool::dir_ = nullptr;

TEST_F(TrackArmTool, TracksTheRecordedArmAndReportsTheIssueKeys) {
  const auto p = test::run_args({ROBOT_BIN, "track-arm", *dir_ + "/a.mcap", "--arm", "0", "--json", "--plot", *dir_ + "/p.png"});
  ASSERT_EQ(p.exit_code, 0) << p.err;
  const test::Json j = test::JsonParser::parse(test::last_line(p.out));
  EXPECT_EQ(j["frames"].num, 120);
  EXPECT_LT(j["joint_rms_error_deg"].num, 1.0);
  EXPECT_LT(j["joint_max_error_deg"].num, 3.0);
  EXPECT_GE(j["nees_within_3sigma_fraction"].num, 0.9);
  EXPECT_EQ(j["joint_rms_error_deg_per_joint"].arr.size(), 3u);
  EXPECT_GT(j["occluded_feature_frames"].num, 0);  // the post passes after 4 s
  EXPECT_GT(j["self_occluded_feature_frames"].num, 0);
  EXPECT_GT(j["ms_per_frame"].num, 0);
  EXPECT_GE(j["arm_span_px_max"].num, 150);
  EXPECT_FALSE(test::read_file(*dir_ + "/p.png").empty());
}

TEST_F(TrackArmTool, ModelFileReplacesTheRecordedOneAndItsMistakesExit2) {
  // A model file replaces the recorded model: one without joints is refused naming the file; one of
  // another 3-joint arm runs (and tracks nothing useful: the picture shows a different arm).
  const articulated::ArmModel m = articulated::test::make_test_arm(3);
  test::write_file(*dir_ + "/wrong.yaml", "name: x\nbase: {position_m: [0, 0, 0]}\njoints: []\n");
  auto p = test::run_args({ROBOT_BIN, "track-arm", *dir_ + "/a.mcap", "--arm", "0", "--model", *dir_ + "/wrong.yaml", "--json"});
  EXPECT_EQ(p.exit_code, 2);
  EXPECT_NE(p.err.find("wrong.yaml"), std::string::npos) << p.err;
  test::write_file(*dir_ + "/other.yaml", arm_model_to_yaml(m));
  p = test::run_args({ROBOT_BIN, "track-arm", *dir_ + "/a.mcap", "--arm", "0", "--model", *dir_ + "/other.yaml", "--json"});
  EXPECT_EQ(p.exit_code, 0) << p.err;
}

TEST_F(TrackArmTool, MissingTruncatedOrArmlessInputsExit2) {
  auto p = test::run_args({ROBOT_BIN, "track-arm", *dir_ + "/nothing.mcap", "--arm", "0", "--json"});
  EXPECT_EQ(p.exit_code, 2);
  EXPECT_NE(p.err.find("nothing.mcap"), std::string::npos) << p.err;
  p = test::run_args({ROBOT_BIN, "track-arm", *dir_ + "/a.mcap", "--arm", "5", "--json"});
  EXPECT_EQ(p.exit_code, 2);
  EXPECT_NE(p.err.find("arm 5"), std::string::npos) << p.err;
  // A recording cut in the middle: the reader says so, never a crash.
  const std::string whole = test::read_file(*dir_ + "/a.mcap");
  test::write_file(*dir_ + "/cut.mcap", whole.substr(0, whole.size() / 3));
  p = test::run_args({ROBOT_BIN, "track-arm", *dir_ + "/cut.mcap", "--arm", "0", "--json"});
  EXPECT_TRUE(p.exit_code == 0 || p.exit_code == 2) << p.exit_code;
  EXPECT_EQ(p.term_signal, 0);
  p = test::run_args({ROBOT_BIN, "track-arm", *dir_ + "/a.mcap", "--arm", "0", "--initial-error-deg", "abc"});
  EXPECT_EQ(p.exit_code, 2);
}

}  // namespace
}  // namespace robot::app

namespace robot::app {
namespace {

TEST(ArmTrackingPipeline, RobotdTracksTheArmOnItsCameraWithoutAllocating) {
  const std::string dir = test::make_temp_dir("arm_tracking_pipeline");
  const auto p = test::run_args({ROBOTD_BIN, "--sim", "arm_tracking", "--duration", "6", "--report", dir});
  ASSERT_EQ(p.exit_code, 0) << p.err;
  const test::Json r = test::JsonParser::parse(test::read_file(dir + "/report.json"));
  ASSERT_TRUE(r.has("arm_tracking")) << "no arm_tracking section";
  const test::Json& a = r["arm_tracking"];
  EXPECT_GE(a["frames"].num, 85);
  EXPECT_EQ(a["unhealthy_frames"].num, 0);
  EXPECT_TRUE(a["healthy"].b);
  EXPECT_EQ(a["joint_deg"].arr.size(), 3u);
  EXPECT_GT(a["mean_features_used"].num, 8);
  for (const test::Json& s : a["joint_sigma_deg"].arr) EXPECT_LT(s.num, 1.0);
  EXPECT_EQ(r.at("arm_tracking_loop.allocations_after_warmup").num, 0);
  EXPECT_GT(r.at("arm_tracking_loop.cycles").num, 100);
  // Off by default: the arm scenario alone runs no arm tracking.
  const std::string dir2 = test::make_temp_dir("arm_tracking_off");
  ASSERT_EQ(test::run_args({ROBOTD_BIN, "--sim", "arm", "--duration", "1", "--report", dir2}).exit_code, 0);
  const test::Json r2 = test::JsonParser::parse(test::read_file(dir2 + "/report.json"));
  EXPECT_TRUE(r2.has("arm_tracking"));
  EXPECT_EQ(r2["arm_tracking"].type, test::Json::Type::Null);
}

}  // namespace
}  // namespace robot::app
