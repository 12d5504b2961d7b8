// ToF ego-motion on frames rendered from a textured room (estimation/render), against the known
// camera motion: accurate on overlapping frames, invalid on frames that do not overlap.
#include "estimation/tof_odometry/tof_ego_motion.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "estimation/render/procedural_texture.hpp"
#include "estimation/render/renderer.hpp"

using namespace robot;

namespace {
constexpr int kW = 176, kH = 144;

render::Scene room() {
  render::Scene s;
  for (std::uint64_t seed : {11u, 12u, 13u}) {
    render::ProceduralTextureParams p;
    p.seed = seed;
    p.base_period_px = 96;
    p.octaves = 6;
    p.speckles = 600;
    p.contrast = 0.3;
    s.textures.push_back(render::make_procedural_texture(p));
  }
  const double h = 2.5;
  s.rects.push_back(render::make_wall(4, -3, 4, 3, 0, h, 0, 150));     // ahead
  s.rects.push_back(render::make_wall(-1, 3, 4, 3, 0, h, 1, 150));     // left
  s.rects.push_back(render::make_wall(4, -3, -1, -3, 0, h, 1, 150));   // right
  render::add_box(s.rects, Eigen::Vector3d(2.5, 0.6, 0.4), Eigen::Vector3d(0.6, 0.5, 0.8), 0.3, 2, 250);
  render::add_box(s.rects, Eigen::Vector3d(2.8, -0.9, 0.5), Eigen::Vector3d(0.4, 0.7, 1.0), -0.2, 2, 250);
  s.rects.push_back(render::make_floor(-1, -3, 4, 3, 0, 2, 200));
  return s;
}

Eigen::Isometry3d base_to_optical() {
  // 0.45 m up, tilted 10 degrees down (as on the robot).
  Eigen::Isometry3d link = Eigen::Isometry3d::Identity();
  link.translation() = Eigen::Vector3d(0.25, 0, 0.45);
  link.linear() = Eigen::AngleAxisd(10 * M_PI / 180, Eigen::Vector3d::UnitY()).toRotationMatrix();
  Eigen::Matrix3d R;
  R << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  link.linear() = link.linear() * R;
  return link;
}

Eigen::Isometry3d base_pose(double x, double y, double yaw) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(x, y, 0);
  T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return T;
}

struct Frame {
  std::vector<float> depth;
  std::vector<std::uint16_t> amp;
  hal::TofFrame f;
};

Frame render_frame(render::Renderer& r, const render::Scene& s, const Eigen::Isometry3d& T_world_base, std::int64_t t_ns) {
  r.render(s, {}, T_world_base * base_to_optical());
  Frame fr;
  fr.depth.resize(kW * kH);
  fr.amp.resize(kW * kH);
  for (int i = 0; i < kW * kH; ++i) {
    const float z = r.depth_z_m()[static_cast<std::size_t>(i)];
    fr.depth[static_cast<std::size_t>(i)] = std::isfinite(z) ? z : std::nanf("");
    const double a = std::isfinite(z) ? 20000.0 * r.albedo()[static_cast<std::size_t>(i)] / (z * z) : 0.0;
    fr.amp[static_cast<std::size_t>(i)] = static_cast<std::uint16_t>(std::min(a, 65535.0));
  }
  fr.f.timestamp_ns = t_ns;
  fr.f.depth_m = {reinterpret_cast<std::uint8_t*>(fr.depth.data()), kW, kH, kW * 4, hal::PixelFormat::Float32};
  fr.f.amplitude = {reinterpret_cast<std::uint8_t*>(fr.amp.data()), kW, kH, kW * 2, hal::PixelFormat::Mono16};
  return fr;
}

struct Rig {
  render::Scene scene = room();
  render::Renderer renderer;
  tof::TofEgoMotion ego;
  Rig() {
    render::CameraIntrinsics k = render::CameraIntrinsics::from_hfov(kW, kH, 47.5 * M_PI / 180);
    renderer.configure(k);
    tof::TofIntrinsics ti{kW, kH, k.fx, k.fy, k.cx, k.cy};
    ego.configure(ti, base_to_optical());
  }
};
}  // namespace

TEST(TofEgoMotion, RecoversTheRobotsMotionBetweenOverlappingFrames) {
  Rig rig;
  // 4 cm forward, 1 cm left, 2 degrees left: one 25 Hz frame at about 1 m/s.
  const Frame a = render_frame(rig.renderer, rig.scene, base_pose(0, 0, 0), 0);
  tof::TofMotion m0 = rig.ego.step(a.f);
  EXPECT_FALSE(m0.has_previous);
  const Frame b = render_frame(rig.renderer, rig.scene, base_pose(0.04, 0.01, 2 * M_PI / 180), 40'000'000);
  const tof::TofMotion m = rig.ego.step(b.f);
  ASSERT_TRUE(m.valid()) << vision::to_string(m.registration.status) << " features " << m0.features << "/" << m.features << " matches " << m.matches << " pairs " << m.pairs_3d;
  EXPECT_GT(m.registration.inliers, 30);
  EXPECT_NEAR(m.planar.dx_m, 0.04, 0.003);
  EXPECT_NEAR(m.planar.dy_m, 0.01, 0.003);
  EXPECT_NEAR(m.planar.dyaw_rad * 180 / M_PI, 2.0, 0.15);
  EXPECT_LT(m.registration.rms_m, 0.01);
}

TEST(TofEgoMotion, FramesThatDoNotOverlapAreInvalid) {
  Rig rig;
  const Frame a = render_frame(rig.renderer, rig.scene, base_pose(0, 0, 0), 0);
  rig.ego.step(a.f);
  // Turned to face the other way: the left wall's far end, nothing in common with the first view.
  const Frame b = render_frame(rig.renderer, rig.scene, base_pose(0.5, 0, M_PI * 0.55), 40'000'000);
  const tof::TofMotion m = rig.ego.step(b.f);
  EXPECT_TRUE(m.has_previous);
  EXPECT_FALSE(m.valid()) << "inliers " << m.registration.inliers << " of " << m.pairs_3d;
}

TEST(TofEgoMotion, ALongGapIsNotRegisteredAcross) {
  Rig rig;
  const Frame a = render_frame(rig.renderer, rig.scene, base_pose(0, 0, 0), 0);
  rig.ego.step(a.f);
  const Frame b = render_frame(rig.renderer, rig.scene, base_pose(0.01, 0, 0), 2'000'000'000);  // 2 s later
  const tof::TofMotion m = rig.ego.step(b.f);
  EXPECT_FALSE(m.has_previous);
  EXPECT_FALSE(m.valid());
}

TEST(TofEgoMotion, NaNDepthEverywhereGivesNoRegistration) {
  Rig rig;
  Frame a = render_frame(rig.renderer, rig.scene, base_pose(0, 0, 0), 0);
  rig.ego.step(a.f);
  Frame b = render_frame(rig.renderer, rig.scene, base_pose(0.02, 0, 0), 40'000'000);
  for (float& z : b.depth) z = std::nanf("");
  const tof::TofMotion m = rig.ego.step(b.f);
  EXPECT_FALSE(m.valid());
  EXPECT_EQ(m.pairs_3d, 0);
}

TEST(TofEgoMotion, ReportsTheKeyframeItRegisteredAgainstAndTheMotionSinceIt) {
  Rig rig;
  const Frame a = render_frame(rig.renderer, rig.scene, base_pose(0, 0, 0), 0);
  const tof::TofMotion m0 = rig.ego.step(a.f);
  EXPECT_TRUE(m0.becomes_keyframe);  // the first frame is the first keyframe
  // 4 cm a frame: the second frame stays within the keyframe's limits (0.15 m, 4 deg), the
  // fifth (16 cm from the keyframe) ends the span and becomes the next keyframe.
  tof::TofMotion m;
  double dx_sum = 0;
  for (int i = 1; i <= 4; ++i) {
    const Frame f = render_frame(rig.renderer, rig.scene, base_pose(0.04 * i, 0, 0), 40'000'000LL * i);
    m = rig.ego.step(f.f);
    ASSERT_TRUE(m.valid()) << i;
    EXPECT_EQ(m.keyframe_ns, 0) << i;
    EXPECT_EQ(m.becomes_keyframe, i == 4) << i;
    dx_sum += m.planar.dx_m;
    EXPECT_NEAR(m.keyframe_delta.dx_m, 0.04 * i, 0.004) << i;
    EXPECT_NEAR(m.keyframe_delta.dx_m, dx_sum, 2e-5) << i;  // the frame motions compose to it
  }
  const Frame f = render_frame(rig.renderer, rig.scene, base_pose(0.2, 0, 0), 200'000'000);
  m = rig.ego.step(f.f);
  ASSERT_TRUE(m.valid());
  EXPECT_EQ(m.keyframe_ns, 160'000'000);
  EXPECT_NEAR(m.keyframe_delta.dx_m, 0.04, 0.004);
  const tof::PlanarMotion p = tof::summarize(m);
  EXPECT_EQ(p.keyframe_ns, m.keyframe_ns);
  EXPECT_EQ(p.keyframe_delta.dx_m, m.keyframe_delta.dx_m);
}
