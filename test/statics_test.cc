// SPDX-License-Identifier: Apache-2.0
// The static-equilibrium check against hand-solvable cases, then against the engines: a pile
// they certify at rest must be one that forces can hold.

#include "adom/statics.h"

#include <gtest/gtest.h>

#include "adom/generator.h"
#include "test_utilities/scenes.h"

namespace adom {
namespace {

using testing::aligned_box;
using testing::deg;

TEST(Statics, ABoxOnTheGroundAndAStackAreBalanced) {
  Scene s;
  s.boxes.push_back(aligned_box(1, {0.4, 0.3, 0.2}, 0, 0, 0));
  EXPECT_TRUE(static_equilibrium(s).balanced(1e-9));
  EXPECT_TRUE(static_equilibrium(testing::support_and_lone_box()).balanced(1e-9));
}

TEST(Statics, FrictionHoldsAt25DegreesAndNotAt35) {
  // tan 25 = 0.47 and tan 35 = 0.70 against mu 0.6 (0.55 for the inscribed octagonal pyramid).
  EXPECT_TRUE(static_equilibrium(testing::incline(deg(25)).scene).balanced());
  const StaticEquilibrium steep = static_equilibrium(testing::incline(deg(35)).scene);
  EXPECT_FALSE(steep.balanced());
  // The best the cone can do leaves sin 35 - 0.554 cos 35 of the weight unbalanced along the
  // slope (less, as the normal force may also tilt it: at least half of that).
  EXPECT_GT(steep.force_residual, 0.5 * (std::sin(deg(35)) - 0.554 * std::cos(deg(35))));
  EXPECT_EQ(steep.worst, 1);
}

TEST(Statics, ABoxWhoseCentroidOverhangsItsSupportTips) {
  for (const auto& [shift, stands] : {std::pair{0.15, true}, std::pair{0.25, false}}) {
    Scene s;
    s.boxes.push_back(aligned_box(1, {0.4, 0.4, 0.4}, 0, 0, 0));
    s.boxes.push_back(aligned_box(2, {0.4, 0.4, 0.2}, shift, 0, 0.4));  // support edge at 0.2
    const StaticEquilibrium e = static_equilibrium(s);
    EXPECT_EQ(e.balanced(), stands) << shift << ": torque " << e.torque_residual;
    if (!stands) EXPECT_EQ(e.worst, 2);
  }
}

TEST(Statics, AFloatingBoxIsNotBalanced) {
  Scene s;
  s.boxes.push_back(aligned_box(1, {0.4, 0.3, 0.2}, 0, 0, 0.5));
  const StaticEquilibrium e = static_equilibrium(s);
  EXPECT_NEAR(e.force_residual, 1.0, 1e-12);  // nothing touches it: all its weight is unbalanced
}

// What the engines certify at rest, forces can hold: the check shares nothing with them.
TEST(Statics, PilesCertifiedAtRestByEitherEngineAreBalanced) {
  for (const char* engine : {"mujoco", "simbody"}) {
    PhysicsParams physics;
    physics.engine = engine;
    for (uint64_t seed = 4001; seed <= 4003; ++seed) {
      PileSpec spec;
      spec.seed = seed;
      spec.max_objects = std::string(engine) == "simbody" ? 7 : 12;
      const auto pile = generate_pile(spec, physics);
      ASSERT_TRUE(pile) << pile.error();
      ASSERT_TRUE(pile->rest);
      const StaticEquilibrium e = static_equilibrium(pile->pile);
      EXPECT_TRUE(e.balanced(1e-2))
          << engine << " seed " << seed << ": box " << e.worst << " force " << e.force_residual
          << " torque " << e.torque_residual;
    }
  }
}

}  // namespace
}  // namespace adom
