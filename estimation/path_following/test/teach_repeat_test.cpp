// Teach and repeat on rendered frames: a camera driven down a textured corridor builds a map
// (with the 8-point solver robotd uses) whose chained scale agrees with the true key-image
// positions; the repeat, 0.3 m to the side, turned and in dimmer light, is localised between the
// key images around its true position at every frame; the teach step and the repeat step allocate
// nothing (the teach's key images and segments come from storage sized in configure()).
#include <gtest/gtest.h>

#include <cmath>

#include "app/runtime/alloc_counter.hpp"
#include "estimation/path_following/map_builder.hpp"
#include "estimation/path_following/route_follower.hpp"
#include "estimation/path_following/test/rendered_corridor.hpp"
#include "estimation/render/procedural_texture.hpp"
#include "estimation/render/renderer.hpp"
#include "estimation/render/scene.hpp"
#include "tests/support/allocation_counting.hpp"

namespace robot::path_following {
namespace {

constexpr float kDimGain = 0.35F;  // the teach's light times 0.35: the tracker still copes, SIFT alone does not

// The textured corridor, its camera, and a frame rendered at a pose with a gain and bias of its light.
struct CorridorRig {
  render::Scene scene = test::rendered_corridor(true);
  render::CameraIntrinsics k = render::CameraIntrinsics::from_hfov(320, 240, 70 * M_PI / 180);
  render::Renderer r;
  PinholeCamera cam{k.width, k.height, k.fx, k.fy, k.cx, k.cy};
  std::vector<std::uint8_t> img = std::vector<std::uint8_t>(static_cast<std::size_t>(k.width * k.height));
  CorridorRig() { r.configure(k); }
  void render_at(double x, double y, double yaw, std::uint64_t seed, float gain, float bias) {
    r.render(scene, {}, test::corridor_camera_at(x, y, yaw));
    r.to_grey(img.data(), k.width, gain, bias, 1.5F, seed);
  }
};

TEST(TeachRepeat, RepeatBesideTheTaughtPathIsLocalisedBetweenTheRightKeyImages) {
  CorridorRig rig;
  const render::CameraIntrinsics& k = rig.k;
  const PinholeCamera& cam = rig.cam;
  std::vector<std::uint8_t>& img = rig.img;
  auto render_at = [&](double x, double y, double yaw, std::uint64_t seed, float gain, float bias) { rig.render_at(x, y, yaw, seed, gain, bias); };
  MapBuilder teach;
  teach.configure(cam, TeachParams{});
  const double step_m = 0.08;
  const int frames = 150;  // 12 m
  ROBOT_CHECK_ALLOCATION_COUNTING(runtime::allocation_counting_active(), runtime::malloc_counting_active());
  std::uint64_t teach_allocations = 0;
  for (int i = 0; i < frames; ++i) {
    render_at(i * step_m, 0, 0, static_cast<std::uint64_t>(i), 1.0F, 0.0F);
    const std::uint64_t before = runtime::thread_allocations();
    teach.step(img.data(), k.width, i, i * 66'666'667LL);
    teach_allocations += runtime::thread_allocations() - before;  // key images included: they come from the pool
  }
  teach.finish();
  const KeyImageMap& map = teach.map();
  std::printf("teach: %zu key images, %d failed segments, %llu allocations in step()\n", map.keys.size(), teach.stats().failed_segments,
              static_cast<unsigned long long>(teach_allocations));
  ASSERT_GE(map.keys.size(), 4u);
  EXPECT_EQ(teach.stats().failed_segments, 0);
  EXPECT_EQ(teach_allocations, 0u);
  EXPECT_EQ(teach.stats().keys_beyond_capacity, 0);
  // Map units to metres from the first key pair's true distance: the chained scale must agree
  // with the true key-image positions along the whole map.
  const double unit_m = step_m * static_cast<double>(map.keys[1].frame_index - map.keys[0].frame_index) / map.keys[1].t_prev.norm();
  for (std::size_t j = 1; j < map.keys.size(); ++j) {
    const double true_m = step_m * static_cast<double>(map.keys[j].frame_index);
    const double est_m = map.pose_in_first(static_cast<int>(j)).translation().z() * unit_m;
    EXPECT_NEAR(est_m, true_m, 0.1 * true_m + 0.05) << "key " << j;
  }

  RouteFollower repeat;
  RepeatParams rp;
  repeat.configure(map, rp);
  int localised = 0, between = 0;
  std::uint64_t allocations = 0;
  const int repeat_frames = 135;
  for (int i = 0; i < repeat_frames; ++i) {
    const double x = i * step_m + 0.02;
    render_at(x, 0.3, 0.03, static_cast<std::uint64_t>(1000 + i), 0.8F, 15.0F);  // beside the path, dimmer
    const std::uint64_t before = runtime::thread_allocations();
    const RepeatOutput& o = repeat.step(img.data(), k.width);
    if (i >= 5) allocations += runtime::thread_allocations() - before;
    if (o.state != RepeatState::Tracking) continue;
    ++localised;
    const double xa = step_m * static_cast<double>(map.keys[static_cast<std::size_t>(o.prev_node)].frame_index);
    const double xb = step_m * static_cast<double>(map.keys[static_cast<std::size_t>(o.next_node)].frame_index);
    if (xa - 0.1 <= x && x <= xb + 0.1) ++between;
    else std::printf("frame %d at x %.2f: between keys at %.2f and %.2f (progress %.2f)\n", i, x, xa, xb, o.progress);
  }
  std::printf("repeat: %d of %d frames localised, %d between the right key images\n", localised, repeat_frames, between);
  EXPECT_EQ(localised, repeat_frames);
  EXPECT_GE(between, repeat_frames - 2);
  EXPECT_EQ(allocations, 0u);
}

// A view in dim light with few SIFT features (the repeat's light at a bare corner): the initial
// localisation stretches its contrast and searches again, and finds the right key image; without
// the stretch it finds too few matches and stays not localised.
TEST(TeachRepeat, ADimViewWithFewFeaturesIsLocalisedOnceItsContrastIsStretched) {
  CorridorRig rig;
  MapBuilder teach;
  teach.configure(rig.cam, TeachParams{});
  for (int i = 0; i < 100; ++i) {
    rig.render_at(i * 0.08, 0, 0, static_cast<std::uint64_t>(i), 1.0F, 0.0F);
    teach.step(rig.img.data(), rig.k.width, i, i * 66'666'667LL);
  }
  teach.finish();
  const KeyImageMap& map = teach.map();
  ASSERT_GE(map.keys.size(), 4u);
  auto first_state = [&](int few_features_for_stretch) {
    RouteFollower repeat;
    RepeatParams rp;
    rp.few_features_for_stretch = few_features_for_stretch;
    repeat.configure(map, rp);
    rig.render_at(4.0, 0.1, 0.02, 77, kDimGain, 10.0F);
    return repeat.step(rig.img.data(), rig.k.width);
  };
  const RepeatOutput off = first_state(0);
  EXPECT_NE(off.state, RepeatState::Tracking) << "the dim view must be too poor without the stretch, or this test proves nothing";
  const RepeatOutput on = first_state(RepeatParams{}.few_features_for_stretch);
  ASSERT_EQ(on.state, RepeatState::Tracking);
  const double xa = 0.08 * static_cast<double>(map.keys[static_cast<std::size_t>(on.prev_node)].frame_index);
  const double xb = 0.08 * static_cast<double>(map.keys[static_cast<std::size_t>(on.next_node)].frame_index);
  EXPECT_LE(xa - 0.1, 4.0);
  EXPECT_GE(xb + 0.1, 4.0);
}

}  // namespace
}  // namespace robot::path_following
