// SPDX-License-Identifier: Apache-2.0
// A property of any correct box-box narrow phase: no contact is deeper than the two boxes
// overlap along that contact's normal (their support extents along it minus the centres' gap).
// MuJoCo 2.2.2's collider breaks it (physics/mujoco_box_box_guard.h); this checks the FCL one
// the simbody engine and adom's contact graph use, on random pairs brought just into touch.

#include "geometry/box_collision.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "adom/random.h"
#include "test_utilities/scenes.h"

namespace adom::geometry {
namespace {

double extent_along(const BoxGeom& g, const Eigen::Vector3d& n) {
  return (g.rotation.transpose() * n).cwiseAbs().dot(g.half);
}

double overlap_along(const BoxGeom& a, const BoxGeom& b, const Eigen::Vector3d& n) {
  return extent_along(a, n) + extent_along(b, n) - n.dot(b.center - a.center);
}

void expect_within_overlap(const BoxGeom& a, const BoxGeom& b, const PairContact& pc) {
  const double bound = overlap_along(a, b, pc.normal) + 1e-9;
  EXPECT_LE(pc.depth, bound);
  for (const ContactPoint& p : pc.points) EXPECT_LE(p.depth, bound);
}

TEST(BoxCollision, NoContactIsDeeperThanTheBoxesOverlapAlongItsNormal) {
  Rng rng(17);
  for (int i = 0; i < 20000; ++i) {
    const auto size = [&] {
      return Eigen::Vector3d(rng.uniform(0.1, 0.35), rng.uniform(0.1, 0.35),
                             rng.uniform(0.1, 0.35));
    };
    BoxGeom a{size(), rng.rotation().toRotationMatrix(), Eigen::Vector3d::Zero()};
    BoxGeom b{size(), rng.rotation().toRotationMatrix(), Eigen::Vector3d::Zero()};
    // Half the pairs face to face (equal or nearly equal attitudes): where MuJoCo's phantoms
    // come from.
    if (i % 2)
      b.rotation = a.rotation * Eigen::AngleAxisd(i % 4 == 1 ? 0.0 : rng.uniform(-1e-6, 1e-6),
                                                  Eigen::Vector3d::UnitZ())
                                    .toRotationMatrix();
    const Eigen::Vector3d dir = (rng.rotation() * Eigen::Vector3d::UnitX()).normalized();
    // Bisect for the distance along dir at which they just touch, then press in up to 1 mm.
    double inside = 0.0, outside = extent_along(a, dir) + extent_along(b, dir) + 1e-3;
    PairContact pc;
    for (int k = 0; k < 40; ++k) {
      const double mid = 0.5 * (inside + outside);
      b.center = mid * dir;
      (box_box_contact(a, b, pc) ? inside : outside) = mid;
    }
    b.center = (inside - rng.uniform(0.0, 1e-3)) * dir;
    ASSERT_TRUE(box_box_contact(a, b, pc));
    expect_within_overlap(a, b, pc);
    if (HasFailure()) return;
  }
}

TEST(BoxCollision, ThePairMujocoGivesAPhantomContactTouchesByATenthOfAMillimetre) {
  const Scene pair = adom::testing::phantom_prone_pair();
  const BoxGeom a = geom_of(pair.boxes[0]), b = geom_of(pair.boxes[1]);
  PairContact pc;
  ASSERT_TRUE(box_box_contact(a, b, pc));
  expect_within_overlap(a, b, pc);
  EXPECT_LT(pc.depth, 2e-4);
}

}  // namespace
}  // namespace adom::geometry
