// SPDX-License-Identifier: Apache-2.0
// The second hand (removal.h, Hold) in every engine: a held box is fixed in the world, carries
// what rests on it, and a hold saves the pile no lift-only order can take apart.

#include <gtest/gtest.h>

#include "adom/physics.h"
#include "adom/removal.h"
#include "test_utilities/scenes.h"

namespace adom {
namespace {

using testing::aligned_box;
using testing::counterweighted_plank;
using testing::support_and_lone_box;

class TwoHands : public ::testing::TestWithParam<std::string> {
 protected:
  PhysicsParams params() const {
    PhysicsParams p;
    p.engine = GetParam();
    return p;
  }
};

const BoxDisturbance& of(const Removal& r, int id) {
  for (const BoxDisturbance& b : r.disturbance.boxes)
    if (b.id == id) return b;
  throw std::runtime_error("no box " + std::to_string(id) + " in the removal");
}

// A box 1 m up with another on it: free, it falls; held, it stays exactly where it was (the
// engine never moves it) and the box on it comes to rest there and passes its certificate.
TEST_P(TwoHands, AHeldBoxStaysInTheAirAndCarriesALoad) {
  Scene s;
  s.boxes.push_back(aligned_box(1, {0.4, 0.4, 0.2}, 0, 0, 1.0));
  s.boxes.push_back(aligned_box(2, {0.3, 0.3, 0.2}, 0, 0, 1.2));
  auto sim = start_simulation(s, params());
  ASSERT_TRUE(sim) << sim.error();
  (*sim)->advance(0.3);
  // Free fall for 0.3 s: 0.44 m (g t^2 / 2), it has not reached the ground yet.
  EXPECT_NEAR((*sim)->scene().find(1)->position.z(), 1.1 - 0.5 * kGravity * 0.09, 0.02);

  s.held = {1};
  const SettleOutcome settled = settle(s, params());
  EXPECT_TRUE(settled.rest);
  EXPECT_EQ(settled.scene.find(1)->position, s.find(1)->position);
  EXPECT_EQ(settled.scene.find(1)->orientation.coeffs(), s.find(1)->orientation.coeffs());
  EXPECT_LT((settled.scene.find(2)->position - s.find(2)->position).norm(), 1e-3);
  EXPECT_EQ(settled.scene.held, std::vector<int>{1});
  const RestCertificate cert = certify_rest(settled.scene, params());
  EXPECT_TRUE(cert.at_rest) << cert.drift.distance << " m by box " << cert.drift.id;
}

TEST_P(TwoHands, TheCounterweightedPlankStands) {
  const RestCertificate cert = certify_rest(counterweighted_plank(), params());
  EXPECT_TRUE(cert.at_rest) << cert.drift.distance << " m by box " << cert.drift.id;
}

// Whichever box a single hand lifts first, another box falls: every lift-only order collapses.
TEST_P(TwoHands, EveryLiftOnlyFirstRemovalCollapses) {
  const Scene s = counterweighted_plank();
  for (const Box& b : s.boxes) {
    const auto r = remove_box(s, b.id, params());
    ASSERT_TRUE(r) << r.error();
    EXPECT_GT(r->disturbance.max_dU, 10.0) << "lifting box " << b.id;
  }
  // Lifting the plank drops the counterweight 0.1 m onto the support: m g h.
  const auto plank = remove_box(s, 2, params());
  const double weight = s.find(3)->mass() * kGravity;
  EXPECT_NEAR(of(*plank, 3).dU, weight * 0.1, 0.1 * weight * 0.1);
}

TEST_P(TwoHands, HoldingThePlankWhileTheCounterweightIsLiftedMovesNothing) {
  const Scene s = counterweighted_plank();
  const auto r = remove_box(s, 3, Hold{2}, params());
  ASSERT_TRUE(r) << r.error();
  EXPECT_TRUE(r->rest);
  EXPECT_EQ(r->removed, 3);
  EXPECT_EQ(r->held, 2);
  EXPECT_FALSE(r->released);
  ASSERT_EQ(r->after.boxes.size(), 1u);
  EXPECT_EQ(r->after.boxes[0].id, 1);
  EXPECT_TRUE(r->after.held.empty());
  // The hand-built support (a 0.4 m cube, 147 kg) starts exactly touching the ground and sinks
  // into its compliant contact: simbody 41 um (0.06 J), ode 0.1 mm (0.15 J); a collapse is 1 J.
  EXPECT_LT(r->disturbance.max_dU, 0.25);
  EXPECT_LT(r->disturbance.max_dS, 5e-4);
  std::vector<std::string> names;
  for (const PhysicsPhase& p : r->phases) names.push_back(p.name);
  EXPECT_EQ(names, (std::vector<std::string>{"held collapse", "held settle", "held certify",
                                             "collapse", "settle", "certify"}));
  EXPECT_NEAR(r->settle_time,
              r->phases[0].time + r->phases[1].time + r->phases[3].time + r->phases[4].time, 1e-9);
}

// A release is checked, not assumed: the plank let go without its counterweight tips off.
TEST_P(TwoHands, AReleasedBoxThatCannotStandFalls) {
  const Scene s = counterweighted_plank();
  const auto r = remove_box(s, 3, Hold{2, true}, params());
  ASSERT_TRUE(r) << r.error();
  EXPECT_TRUE(r->released);
  ASSERT_NE(r->after.find(2), nullptr);
  EXPECT_GT(of(*r, 2).dU, 50.0);
}

TEST_P(TwoHands, AReleasedBoxThatStandsStays) {
  const Scene s = support_and_lone_box();
  const auto r = remove_box(s, 2, Hold{1, true}, params());
  ASSERT_TRUE(r) << r.error();
  EXPECT_TRUE(r->rest);
  ASSERT_NE(r->after.find(1), nullptr);
  EXPECT_EQ(r->after.boxes.size(), 2u);
  EXPECT_LT(r->disturbance.max_dU, 0.25);  // the support sinking into the ground, as above
  EXPECT_LT(r->disturbance.max_dS, 5e-4);
}

// Holding a box nothing rests on (the lone box 3) while the support is lifted changes nothing:
// the carried box falls as it does with one hand, within 1 mJ or 1%.
TEST_P(TwoHands, AHoldThatChangesNothingGivesTheLiftsResult) {
  const Scene s = support_and_lone_box();
  const auto one = remove_box(s, 1, params());
  const auto two = remove_box(s, 1, Hold{3}, params());
  ASSERT_TRUE(one && two);
  EXPECT_EQ(two->after.find(3), nullptr);
  const double a = of(*one, 2).dU, b = of(*two, 2).dU;
  EXPECT_GT(a, 100.0);
  EXPECT_LE(std::abs(a - b), std::max(1e-3, 0.01 * a));
  EXPECT_EQ(one->rest, two->rest);
}

// A held part that does not come to rest (here: no time to) is where the removal ends: the second
// hand does not let go of a pile still moving, so the held box stays in the pile, not at rest.
TEST_P(TwoHands, AHeldPartStillMovingEndsTheRemovalWithTheBoxStillHeldInPlace) {
  PhysicsParams p = params();
  ASSERT_TRUE(set_physics_param(p, "max_time", 0.05));
  const Scene s = support_and_lone_box();
  const auto r = remove_box(s, 1, Hold{3}, p);
  ASSERT_TRUE(r) << r.error();
  EXPECT_FALSE(r->rest);
  ASSERT_NE(r->after.find(3), nullptr);
  EXPECT_EQ(r->after.find(3)->position, s.find(3)->position);
  EXPECT_TRUE(r->after.held.empty());
  std::vector<std::string> names;
  for (const PhysicsPhase& ph : r->phases) names.push_back(ph.name);
  EXPECT_EQ(names, (std::vector<std::string>{"held collapse", "held settle"}));
}

INSTANTIATE_TEST_SUITE_P(AllEngines, TwoHands, ::testing::ValuesIn(testing::engine_names()),
                         [](const auto& info) { return info.param; });

TEST(Hold, BadHoldsAreRefusedWithOneSentenceAndNoSimulation) {
  const Scene s = support_and_lone_box();
  EXPECT_EQ(invalid_hold_reason(s, 2, Hold{}), "");
  EXPECT_EQ(invalid_hold_reason(s, 2, Hold{2}),
            "the second hand cannot hold box 2, the box being lifted");
  EXPECT_EQ(invalid_hold_reason(s, 2, Hold{9}), "no box with id 9 in the scene to hold");
  EXPECT_EQ(invalid_hold_reason(s, 2, Hold{-4}), "the held box's id must be positive, not -4");
  const auto r = remove_box(s, 2, Hold{2}, PhysicsParams{});
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error(), "the second hand cannot hold box 2, the box being lifted");
}

}  // namespace
}  // namespace adom
