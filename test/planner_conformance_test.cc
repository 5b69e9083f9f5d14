// SPDX-License-Identifier: Apache-2.0
// One suite run over every registered planner, built in or loaded from a plug-in (the example
// plug-in in build/plugins): a new planner gets it for free.

#include <gtest/gtest.h>

#include "adom/generator.h"
#include "adom/observation.h"
#include "adom/plugin_loader.h"
#include "adom/task.h"
#include "test_utilities/scenes.h"

namespace adom {
namespace {

using testing::aligned_box;

PhysicsParams mujoco() { return testing::mujoco_physics(); }

// Planner plug-ins register into the default registry; loaded once, before the names are listed.
std::vector<std::string> registered() {
  static const bool loaded = [] {
    static SelectorRegistry selectors;  // the plug-ins' selectors go elsewhere
    RigDrivers drivers;
    if (auto r = load_plugins(ADOM_PLUGIN_DIR, selectors, drivers); !r) ADD_FAILURE() << r.error();
    return true;
  }();
  (void)loaded;
  std::vector<std::string> names;
  for (const PlannerInfo& i : default_planner_registry().list()) names.push_back(i.name);
  return names;
}

class PlannerConformance : public ::testing::TestWithParam<std::string> {
 protected:
  std::unique_ptr<Planner> make() const {
    auto p = default_planner_registry().create({GetParam(), {}, {}}, {mujoco()});
    EXPECT_TRUE(p) << p.error();
    return std::move(p).value();
  }
  const PlannerTraits& traits() const {
    return default_planner_registry().find(GetParam())->traits;
  }
  TaskOutcome clear(const Scene& scene, const StopCondition& stop = {}, int hands = 1) const {
    auto pile = simulated_pile(scene, mujoco());
    auto planner = make();
    TaskOptions options;
    options.hands = hands;
    auto out = run_task(*pile, *planner, traits(), options, stop);
    EXPECT_TRUE(out) << out.error();
    return std::move(out).value();
  }
};

// Three boxes stacked, ids out of order: 5 at the bottom, 3 on it, 8 on top.
Scene stack() {
  Scene s;
  s.boxes.push_back(aligned_box(5, {0.5, 0.5, 0.2}, 0, 0, 0));
  s.boxes.push_back(aligned_box(3, {0.4, 0.4, 0.2}, 0, 0, 0.2));
  s.boxes.push_back(aligned_box(8, {0.3, 0.3, 0.2}, 0, 0, 0.4));
  return s;
}

TEST_P(PlannerConformance, RemovesALoneBox) {
  Scene s;
  s.boxes.push_back(aligned_box(7, {0.3, 0.2, 0.1}, 0, 0, 0));
  const TaskOutcome out = clear(s);
  ASSERT_EQ(out.steps.size(), 1u);
  EXPECT_EQ(out.steps[0].removed, 7);
  EXPECT_TRUE(out.cleared);
  EXPECT_EQ(out.stop_reason, "");
}

TEST_P(PlannerConformance, TakesAStackOffTopFirst) {
  const TaskOutcome out = clear(stack());
  ASSERT_EQ(out.steps.size(), 3u);
  EXPECT_EQ(out.steps[0].removed, 8);
  EXPECT_EQ(out.steps[1].removed, 3);
  EXPECT_EQ(out.steps[2].removed, 5);
  EXPECT_TRUE(out.cleared);
  // Nothing falls when a stack comes off from the top: what moves is the contacts' compliance
  // (the 74 kg middle box rising 33 um on mujoco is 0.024 J), far below a collapse.
  EXPECT_LT(out.max_dU(), 0.1);
  EXPECT_EQ(out.collapses(), 0);
}

TEST_P(PlannerConformance, HonoursADeadlineThatHasPassed) {
  auto pile = simulated_pile(stack(), mujoco());
  auto planner = make();
  const StopCondition past(std::chrono::steady_clock::now() - std::chrono::seconds(1));
  auto out = run_task(*pile, *planner, traits(), {}, past);
  ASSERT_TRUE(out) << out.error();
  EXPECT_TRUE(out->stopped);
  EXPECT_TRUE(out->steps.empty());
  EXPECT_EQ(pile->truth()->boxes.size(), 3u);  // nothing removed
}

TEST_P(PlannerConformance, StopsWorkWhenTold) {
  // A planner that simulates or searches polls its stop condition; one that only ranks may
  // answer at once, but never with a box that is not there.
  auto planner = make();
  const Scene s = stack();
  const Observation obs = *observe(s, {});
  const StopCondition cancelled(std::nullopt, [] { return true; });
  const Plan plan = planner->next({obs, {}, &s}, cancelled);
  if (traits().simulates || traits().searches) {
    EXPECT_TRUE(plan.stopped);
    EXPECT_FALSE(plan.choice);
  } else if (plan.choice) {
    EXPECT_TRUE(s.find(*plan.choice));
  }
}

TEST_P(PlannerConformance, GivesTheSameSequenceFromTheSameSeed) {
  PileSpec spec;
  spec.seed = 11;
  spec.objects = 7;
  const GeneratedPile pile = *generate_pile(spec, mujoco());
  const TaskOutcome a = clear(pile.pile), b = clear(pile.pile);
  ASSERT_EQ(a.steps.size(), b.steps.size());
  for (size_t i = 0; i < a.steps.size(); ++i) {
    EXPECT_EQ(a.steps[i].removed, b.steps[i].removed) << "step " << i + 1;
    EXPECT_EQ(a.steps[i].sum_dU, b.steps[i].sum_dU) << "step " << i + 1;
  }
  EXPECT_TRUE(a.cleared);
}

TEST_P(PlannerConformance, AnswersAnEmptyObservationWithNothing) {
  auto planner = make();
  const Scene empty;
  const Plan plan = planner->next({Observation{}, {}, &empty}, {});
  EXPECT_FALSE(plan.choice);
}

// A retrieval whose target no sensor sees yet (behind the boxes it does see): removing what is
// seen is the way to it, however few boxes that is, and the planner must say which (lookahead
// once searched past the last seen box, found no order that reached the target, and stopped).
TEST_P(PlannerConformance, DigsTowardsATargetOutOfSight) {
  Scene seen;
  seen.boxes.push_back(aligned_box(2, {0.3, 0.3, 0.3}, 0, 0, 0));
  seen.boxes.push_back(aligned_box(3, {0.3, 0.3, 0.3}, 1, 0, 0));
  Scene truth = seen;
  truth.boxes.push_back(aligned_box(9, {0.3, 0.3, 0.3}, -1, 0, 0));
  const Observation obs = *observe(seen, {});
  auto planner = make();
  const Plan plan = planner->next({obs, {Task::kRetrieve, 9}, &truth}, {});
  EXPECT_FALSE(plan.stopped) << plan.note;
  ASSERT_TRUE(plan.choice) << plan.note;
  EXPECT_TRUE(truth.find(*plan.choice)) << *plan.choice;
}

// The suite cannot pass by loading nothing: the example plug-in is in it.
TEST(PlannerConformanceSuite, CoversThePluginPlanners) {
  const auto names = registered();
  EXPECT_NE(std::find(names.begin(), names.end(), "highest"), names.end());
  EXPECT_NE(std::find(names.begin(), names.end(), "oracle"), names.end());
}

// A task with two hands: a planner whose traits say one hand never holds; one with two clears
// the counterweighted plank, which no lift-only order takes apart, without a collapse.
TEST_P(PlannerConformance, HoldsOnlyWithTwoHandsAndThenClearsTheCounterweightedPlank) {
  const TaskOutcome out = clear(testing::counterweighted_plank(), {}, 2);
  EXPECT_TRUE(out.cleared) << out.stop_reason;
  int held = 0;
  for (const TaskStep& t : out.steps) held += t.held != 0;
  if (traits().hands < 2) {
    EXPECT_EQ(held, 0);
    EXPECT_GT(out.collapses(), 0);  // the floor of one hand
    return;
  }
  EXPECT_EQ(out.collapses(), 0) << out.steps.size() << " steps, " << out.max_dU() << " J at most";
  EXPECT_GE(held, 1);
  // With one hand the same planner cannot avoid the collapse, and holds nothing.
  const TaskOutcome one = clear(testing::counterweighted_plank(), {}, 1);
  EXPECT_GT(one.collapses(), 0);
  for (const TaskStep& t : one.steps) EXPECT_EQ(t.held, 0);
}

INSTANTIATE_TEST_SUITE_P(EveryPlanner, PlannerConformance, ::testing::ValuesIn(registered()),
                         [](const ::testing::TestParamInfo<std::string>& i) { return i.param; });

}  // namespace
}  // namespace adom
