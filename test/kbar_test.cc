// SPDX-License-Identifier: Apache-2.0
// kbar (KBA with rotations) and its first-order twist LP against hand-computed cases.

#include <gtest/gtest.h>

#include <cmath>

#include "adom/observe.h"
#include "adom/physics.h"
#include "adom/removal.h"
#include "adom/selector_registry.h"
#include "adom/statics.h"
#include "test_utilities/scenes.h"

namespace adom {
namespace {

using testing::deg;

// The four bottom corners of a 0.4 x 0.4 x 0.2 m box on a plane tilted by `slope` about y
// (rising along +x), centroid 0.1 m above the plane's origin.
struct OnSlope {
  Eigen::Vector3d centroid;
  std::vector<TwistContact> corners;
};
OnSlope on_slope(double slope) {
  const Eigen::Vector3d along(std::cos(slope), 0, std::sin(slope)),
      up(-std::sin(slope), 0, std::cos(slope));
  OnSlope b{0.1 * up, {}};
  for (double x : {-0.2, 0.2})
    for (double y : {-0.2, 0.2}) b.corners.push_back({x * along + Eigen::Vector3d(0, y, 0), up});
  return b;
}

TEST(FreeDescent, ABoxOnItsFaceCannotGoDown) {
  const OnSlope flat = on_slope(0.0);
  EXPECT_NEAR(free_descent(flat.centroid, 0.3, flat.corners, false), 0.0, 1e-9);
  EXPECT_NEAR(free_descent(flat.centroid, 0.3, flat.corners, true), 0.0, 1e-9);
}

// On a 20 deg slope a sticking box stays; a sliding one goes down the slope, its centroid at most
// tan 20 = 0.364 m/s down for |v_x| <= 1 (the face keeps v . n >= 0: v_z >= v_x tan 20).
TEST(FreeDescent, OnASlopeFrictionDecides) {
  const OnSlope slope = on_slope(deg(20));
  EXPECT_NEAR(free_descent(slope.centroid, 0.3, slope.corners, false), 0.0, 1e-9);
  EXPECT_NEAR(free_descent(slope.centroid, 0.3, slope.corners, true), std::tan(deg(20)), 1e-9);
}

// Held by one edge below and beside its centroid, a box tips about the edge even when its
// contacts stick: w = 1 / scale about the edge (y) moves the centroid, 0.1 m beside and 0.1 m
// above the edge, down by 0.1 / scale.
TEST(FreeDescent, AnEdgeBesideTheCentroidLetsTheBoxTip) {
  const Eigen::Vector3d centroid(0.1, 0, 0.1);
  const std::vector<TwistContact> edge{{{0, -0.2, 0}, Eigen::Vector3d::UnitZ()},
                                       {{0, 0.2, 0}, Eigen::Vector3d::UnitZ()}};
  EXPECT_NEAR(free_descent(centroid, 0.5, edge, false), 0.1 / 0.5, 1e-9);
  // A wall on the far side, at the top, stops the tip.
  std::vector<TwistContact> walled = edge;
  walled.push_back({{0.2, 0, 0.2}, -Eigen::Vector3d::UnitX()});
  walled.push_back({{0.2, 0.2, 0.2}, -Eigen::Vector3d::UnitX()});
  EXPECT_NEAR(free_descent(centroid, 0.5, walled, false), 0.0, 1e-9);
}

Selection select(const std::string& name, const Scene& scene) {
  auto selector = default_registry().create(name);
  EXPECT_TRUE(selector) << selector.error();
  const auto seen = observe(scene, ObserveOptions{});
  EXPECT_TRUE(seen) << seen.error();
  return (*selector)->rank(*seen, StopCondition{});
}

double rank_of(const Selection& s, int id) {
  for (const Rank& r : s.ranks)
    if (r.id == id) return r.rank;
  return -1.0;
}

// The paper's Fig. 5b: KBA ranks the support free (its contact with the board is sideways) and,
// of two lunes of pi sr, takes it; kbar sees that the board would tip and takes the board.
// The physics agrees: lifting the support drops the board, lifting the board moves nothing.
TEST(Kbar, Fig5bTheSupportOfALeaningBoardIsNotFree) {
  const Scene s = testing::fig5b_scene();
  PhysicsParams mujoco;
  mujoco.engine = "mujoco";
  ASSERT_TRUE(certify_rest(s, mujoco).at_rest);
  const Selection kba = select("kba", s), kbar = select("kbar", s);
  EXPECT_NEAR(rank_of(kba, 1), M_PI, 1e-6);
  EXPECT_NEAR(rank_of(kba, 2), M_PI, 1e-6);
  EXPECT_EQ(kba.selected, 1);
  EXPECT_EQ(rank_of(kbar, 1), 0.0);
  EXPECT_NEAR(rank_of(kbar, 2), M_PI, 1e-6);
  EXPECT_EQ(kbar.selected, 2);
  ASSERT_TRUE(kbar.direction);
  EXPECT_GT(kbar.direction->z(), 0.0);
  EXPECT_GT(remove_box(s, 1, mujoco)->disturbance.max_dU, 1.0);
  EXPECT_LT(remove_box(s, 2, mujoco)->disturbance.max_dU, 1.0);
}

// Where no removal frees a neighbour, kbar ranks as KBA does: the support carrying a box is 0 in
// both, the carried and the lone box keep KBA's areas.
TEST(Kbar, RanksAsKbaWhereNothingTips) {
  const Scene s = testing::support_and_lone_box();
  const Selection kba = select("kba", s), kbar = select("kbar", s);
  ASSERT_EQ(kba.ranks.size(), kbar.ranks.size());
  for (size_t i = 0; i < kba.ranks.size(); ++i)
    EXPECT_EQ(kba.ranks[i].rank, kbar.ranks[i].rank) << "box " << kba.ranks[i].id;
  EXPECT_EQ(kba.selected, kbar.selected);
}

}  // namespace
}  // namespace adom
