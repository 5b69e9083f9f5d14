// SPDX-License-Identifier: Apache-2.0
// The guard around MuJoCo's box-box collider drops the phantom contact of the pair that showed
// it and nothing else: a pile it drops nothing in simulates exactly as unguarded MuJoCo would.

#include "physics/mujoco_box_box_guard.h"

#include <gtest/gtest.h>

#include "adom/generator.h"
#include "adom/physics.h"
#include "test_utilities/scenes.h"

namespace adom {
namespace {

PhysicsParams mujoco_params() {
  PhysicsParams p;
  p.engine = "mujoco";
  return p;
}

TEST(MujocoBoxBoxGuard, DropsThePhantomContactOfTheRecordedPair) {
  auto sim = start_simulation(testing::phantom_prone_pair(), mujoco_params());
  ASSERT_TRUE(sim) << sim.error();
  const long before = mujoco::phantom_contacts_dropped();
  (*sim)->advance(0.002);  // one step: the pose that makes the phantom
  EXPECT_GE(mujoco::phantom_contacts_dropped() - before, 1);
  EXPECT_LT((*sim)->max_speed(), 0.1);  // what gravity gives in a step, not 27 m/s
}

TEST(MujocoBoxBoxGuard, DropsNothingWhileAnOrdinaryPileIsGeneratedAndCertified) {
  PileSpec spec;
  spec.objects = 12;
  spec.seed = 3;
  const long before = mujoco::phantom_contacts_dropped();
  const auto pile = generate_pile(spec, mujoco_params());
  ASSERT_TRUE(pile) << pile.error();
  EXPECT_TRUE(pile->rest);
  EXPECT_EQ(mujoco::phantom_contacts_dropped() - before, 0);
}

}  // namespace
}  // namespace adom
