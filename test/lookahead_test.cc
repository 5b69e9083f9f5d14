// SPDX-License-Identifier: Apache-2.0
// What lookahead promises beyond the planner conformance suite, on a pile where it matters.

#include <gtest/gtest.h>

#include <algorithm>

#include "adom/planner.h"
#include "adom/scene_io.h"
#include "adom/task.h"
#include "test_utilities/scenes.h"

namespace adom {
namespace {

Result<TaskOutcome> run_lookahead(const Scene& scene, ParamValues params, int max_steps) {
  PlannerChoice choice = *planner_choice_from_string("lookahead");
  choice.params = std::move(params);
  const PhysicsParams physics = testing::mujoco_physics();
  auto planner = default_planner_registry().create(choice, {physics});
  EXPECT_TRUE(planner) << planner.error();
  auto pile = simulated_pile(scene, physics);
  TaskOptions options;
  options.max_steps = max_steps;
  return run_task(*pile, **planner, default_planner_registry().find("lookahead")->traits, options);
}

// Pile 142 of the task results (docs/results/tasks) after its first 14 removals: box 7 cannot go
// without moving another box by more than 1 J, and every order lookahead sees puts it off behind
// safe removals, after which it brings the pile down. Removing it now costs a few joules, which
// the truth shows: the deferred removal, played out in the truth, costs a hundred times more.
// By default (`now` = 10: at once when ten times gentler) lookahead takes it at once; `now=0`
// keeps the order.
TEST(Lookahead, TakesNowAnUnsafeRemovalItWouldOnlyDefer) {
  const auto scene = load_scene(std::string(ADOM_TEST_DATA) + "/pile-142-after-14-removals.json");
  ASSERT_TRUE(scene) << scene.error();
  const TaskOutcome deferred = *run_lookahead(*scene, {{"now", 0}}, 5);
  const auto seven = std::find_if(deferred.steps.begin(), deferred.steps.end(),
                                  [](const TaskStep& t) { return t.removed == 7; });
  ASSERT_NE(seven, deferred.steps.end()) << "the case needs box 7 removed within 5 steps";
  ASSERT_NE(seven, deferred.steps.begin()) << "the case needs box 7 put off";
  for (auto t = deferred.steps.begin(); t != seven; ++t) EXPECT_FALSE(t->collapse()) << t->step;

  const TaskOutcome now = *run_lookahead(*scene, {}, 1);
  ASSERT_EQ(now.steps.size(), 1u);
  EXPECT_EQ(now.steps[0].removed, 7);
  EXPECT_FALSE(now.steps[0].plan.safe);
  EXPECT_NE(now.steps[0].plan.note.find("defers an unsafe removal"), std::string::npos);
  EXPECT_GT(now.steps[0].max_dU, kCollapseDU);
  EXPECT_LT(now.steps[0].max_dU * 100.0, seven->max_dU);
  // Ten times is the margin: at a thousand times the order is kept.
  EXPECT_NE(run_lookahead(*scene, {{"now", 1000}}, 1)->steps[0].removed, 7);
}

}  // namespace
}  // namespace adom
