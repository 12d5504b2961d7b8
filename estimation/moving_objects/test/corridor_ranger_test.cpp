// The corridor ranger on synthetic rectified pairs with a known answer: a textured box at a known
// depth straight ahead is found at that depth, the same box beside the corridor and the far wall
// behind are not obstacles, a few stray points do not make one, a blank view is unhealthy, and a
// frame costs no allocation.
#include <gtest/gtest.h>

#include <cmath>

#include "app/runtime/alloc_counter.hpp"
#include "estimation/moving_objects/corridor_ranger.hpp"
#include "estimation/moving_objects/test/synthetic_images.hpp"
#include "tests/support/allocation_counting.hpp"

namespace mo = robot::moving_objects;
using mo::test::Grey;

namespace {

constexpr double kF = 260, kB = 0.12;

// A level camera 1 m up looking along base x (optical z forward, x right, y down).
Eigen::Isometry3d camera_on_base() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  T.translation() = Eigen::Vector3d(0.2, 0, 1.0);
  return T;
}

Eigen::Matrix3d shift(double dx) {
  Eigen::Matrix3d H = Eigen::Matrix3d::Identity();
  H(0, 2) = dx;
  return H;
}

// A wall at disparity 4 (7.8 m) and, when w > 0, a w x h box at disparity d, its top left at (x0, 40).
void pair(Grey& left, Grey& right, int x0, int w, int d, int h = 150) {
  mo::test::render_plane(left, Eigen::Matrix3d::Identity(), 4, 1.0, 1);
  mo::test::render_plane(right, shift(-4), 4, 1.0, 2);
  if (w > 0) {
    mo::test::paste_rect(left, x0, 40, w, h, 61, 0, 0, 0.8);
    mo::test::paste_rect(right, x0 - d, 40, w, h, 61, 0, 0, 0.8);
  }
}

mo::CorridorRanger ranger() {
  mo::CorridorRanger r;
  r.configure(320, 240, {kF, kF, 160, 120, kB}, camera_on_base(), {});
  return r;
}

}  // namespace

TEST(CorridorRanger, FindsABoxAheadAtItsDepthAndNotTheWallBehind) {
  Grey left(320, 240), right(320, 240);
  const int d = 26;  // 1.2 m from the camera, 1.4 m from base_link
  pair(left, right, 130, 70, d);
  mo::CorridorRanger r = ranger();
  const mo::CorridorRange c = r.range(left.data(), right.data(), 320);
  ASSERT_TRUE(c.healthy);
  ASSERT_TRUE(c.found);
  const double x_true = 0.2 + kF * kB / d;
  EXPECT_NEAR(c.distance_m, x_true, 0.06);
  EXPECT_GE(c.support, r.params().min_support);
  // Only the wall: matched, but beyond anything the stop cares about.
  pair(left, right, 0, 0, 0);
  const mo::CorridorRange w = r.range(left.data(), right.data(), 320);
  EXPECT_TRUE(w.healthy);
  EXPECT_FALSE(w.found);
  EXPECT_GT(w.matched, w.textured / 2);
}

TEST(CorridorRanger, ABoxBesideTheCorridorIsNotInTheWay) {
  Grey left(320, 240), right(320, 240);
  // At 1.2 m from the camera the corridor's 0.45 m half width spans 160 +- 97 px: a box from
  // x = 270 (0.51 m to the right) is outside it; the same box at x = 200 is inside.
  pair(left, right, 270, 45, 26);
  mo::CorridorRanger r = ranger();
  EXPECT_FALSE(r.range(left.data(), right.data(), 320).found);
  pair(left, right, 200, 45, 26);
  EXPECT_TRUE(r.range(left.data(), right.data(), 320).found);
}

TEST(CorridorRanger, AFewStrayPointsAreNoObstacleAndABlankViewIsUnhealthy) {
  Grey left(320, 240), right(320, 240);
  // A box too small to give min_support grid points (the grid is 4 x 6 px): a few stray matches.
  pair(left, right, 150, 9, 26, 13);
  mo::CorridorRange c = ranger().range(left.data(), right.data(), 320);
  EXPECT_FALSE(c.found) << c.in_corridor << " points in the corridor";
  // Nothing textured: not a clear corridor, an unhealthy report (the supervisor then creeps).
  Grey flat_l(320, 240), flat_r(320, 240);
  c = ranger().range(flat_l.data(), flat_r.data(), 320);
  EXPECT_FALSE(c.healthy);
  EXPECT_FALSE(c.found);
}

TEST(CorridorRanger, RangeAllocatesNothing) {
  ROBOT_CHECK_ALLOCATION_COUNTING(robot::runtime::allocation_counting_active(), robot::runtime::malloc_counting_active());
  Grey left(320, 240), right(320, 240);
  pair(left, right, 130, 70, 26);
  mo::CorridorRanger r = ranger();
  r.range(left.data(), right.data(), 320);
  const std::uint64_t before = robot::runtime::thread_allocations();
  for (int k = 0; k < 5; ++k) r.range(left.data(), right.data(), 320);
  EXPECT_EQ(robot::runtime::thread_allocations() - before, 0U);
}
