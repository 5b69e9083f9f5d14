// SPDX-License-Identifier: Apache-2.0
// Whole tasks (task.h) and what the planners promise beyond their conformance suite: a stop is
// not an answer while boxes remain, okba chooses as KBA where nothing is unknown, retrieval takes
// only what it must, the oracle's shortcuts keep its verdicts, and bad input changes nothing.

#include "adom/task.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "adom/experiment.h"
#include "adom/generator.h"
#include "adom/selector_registry.h"
#include "test_utilities/cli_run.h"
#include "test_utilities/scenes.h"

namespace adom {
namespace {

using testing::aligned_box;

PhysicsParams mujoco() { return testing::mujoco_physics(); }

std::unique_ptr<Planner> planner(const std::string& label, ParamValues params = {}) {
  PlannerChoice choice = *planner_choice_from_string(label);
  choice.params = std::move(params);
  auto p = default_planner_registry().create(choice, {mujoco()});
  EXPECT_TRUE(p) << p.error();
  return std::move(p).value();
}

const PlannerTraits& traits_of(const std::string& label) {
  return default_planner_registry().find(planner_choice_from_string(label)->name)->traits;
}

Result<TaskOutcome> run(const Scene& scene, const std::string& label, TaskOptions options = {},
                        const StopCondition& stop = {}, const StepSink& sink = {}) {
  auto pile = simulated_pile(scene, mujoco());
  auto p = planner(label);
  return run_task(*pile, *p, traits_of(label), options, stop, sink);
}

ObservedBox observed(const Box& box, std::vector<Contact> contacts) {
  ObservedBox b;
  b.box = box;
  b.contacts = std::move(contacts);
  return b;
}

Contact contact(int other, Eigen::Vector3d normal) {
  Contact c;
  c.other = other;
  c.normal = normal.normalized();
  c.points = {Eigen::Vector3d::Zero()};
  return c;
}

// Box 1 rests on the ground and on a surface tilted 2.5 deg from it: its free directions are a
// lune of 2 (pi - 2.5 deg), 0.087 sr less than box 2's hemisphere, within okba's 0.1 sr margin.
TEST(Okba, ChoosesAsKbaWhereNothingIsUnknown) {
  const double tilt = testing::deg(2.5);
  Observation obs;
  obs.boxes.push_back(
      observed(aligned_box(1, {0.3, 0.3, 0.3}, 0, 0, 0),
               {contact(0, {0, 0, -1}), contact(0, {std::sin(tilt), 0, -std::cos(tilt)})}));
  obs.boxes.push_back(observed(aligned_box(2, {0.3, 0.3, 0.3}, 1, 0, 0), {contact(0, {0, 0, -1})}));
  const auto kba = std::move(default_registry().create("kba")).value();
  const auto okba = std::move(default_registry().create("okba")).value();
  const Selection k = kba->rank(obs, {}), o = okba->rank(obs, {});
  ASSERT_EQ(k.selected, 2);
  EXPECT_NEAR(k.ranks[1].rank - k.ranks[0].rank, 2 * tilt, 1e-6);
  EXPECT_EQ(o.selected, k.selected);  // the lower id used to win the near-tie
}

// A lone box tilted 10 deg whose support the camera did not see: the inferred hidden supports on
// its side faces have normals pointing 10 deg up. They hold it; it carries nothing.
TEST(Okba, RemovesALoneTiltedBoxHeldByHiddenSupports) {
  Box b = aligned_box(4, {0.4, 0.3, 0.2}, 0, 0, 0.05);
  b.orientation = testing::about_y(testing::deg(10));
  ObservedBox ob = observed(b, {});
  ob.supported_by_hidden = true;
  const Eigen::Matrix3d R = b.rotation();
  // Held from below and from one side, whose face's normal points 10 deg up.
  for (const Eigen::Vector3d& n : {Eigen::Vector3d(-R.col(0)), Eigen::Vector3d(-R.col(2))})
    ob.hidden_supports.push_back(contact(kUnseenId, n));
  ASSERT_GT(-R.col(0).z(), 0.05);
  Observation obs;
  obs.knowledge = Knowledge::kPerceived;
  obs.boxes.push_back(ob);
  const Selection s = (*default_registry().create("okba"))->rank(obs, {});
  EXPECT_EQ(s.selected, 4);
  EXPECT_GT(s.ranks[0].rank, 0.0);
}

// Two boxes each with a box resting on it (as their contacts say): KBA ranks both 0 and refuses.
Observation everything_carries() {
  Observation obs;
  obs.boxes.push_back(observed(aligned_box(1, {0.3, 0.3, 0.3}, 0, 0, 0),
                               {contact(0, {0, 0, -1}), contact(2, {0, 0, 1})}));
  obs.boxes.push_back(
      observed(aligned_box(2, {0.3, 0.3, 0.3}, 0, 0, 0.3), {contact(1, {0, 0, 1})}));
  return obs;
}

TEST(Greedy, TakesTheLeastLoadedBoxWhenItsSelectorRefuses) {
  const Observation obs = everything_carries();
  ASSERT_FALSE((*default_registry().create("kba"))->rank(obs, {}).selected);
  const Plan plan = planner("greedy:kba")->next({obs, {}, nullptr}, {});
  EXPECT_EQ(plan.choice, 2);  // nothing rests on 2 by its own contacts' account... and it is top
  EXPECT_FALSE(plan.safe);
  EXPECT_NE(plan.note.find("no safe option"), std::string::npos);
}

// A planner that records what it was handed and answers unsafe.
class Spy final : public Planner {
 public:
  std::string name() const override { return "spy"; }
  Plan next(const PlanInput& in, const StopCondition&) override {
    saw_truth = in.truth != nullptr;
    Plan p;
    p.choice = in.observation.boxes.front().box.id;
    p.safe = false;
    p.note = "spy: nothing is safe";
    return p;
  }
  bool saw_truth = false;
};

TEST(Task, HandsTheTruthOnlyToAPlannerThatDeclaresIt) {
  for (const bool uses_truth : {false, true}) {
    auto pile = simulated_pile(testing::support_and_lone_box(), mujoco());
    Spy spy;
    PlannerTraits traits;
    traits.uses_truth = uses_truth;
    TaskOptions options;
    options.max_steps = 1;
    ASSERT_TRUE(run_task(*pile, spy, traits, options));
    EXPECT_EQ(spy.saw_truth, uses_truth);
  }
}

TEST(Task, GoesOnPastAnUnsafeChoiceUnlessToldToStop) {
  TaskOptions options;
  auto pile = simulated_pile(testing::support_and_lone_box(), mujoco());
  Spy spy;
  const TaskOutcome on = *run_task(*pile, spy, {}, options);
  EXPECT_TRUE(on.cleared);
  EXPECT_EQ(on.steps.size(), 3u);
  options.stop_when_unsafe = true;
  auto again = simulated_pile(testing::support_and_lone_box(), mujoco());
  const TaskOutcome stopped = *run_task(*again, spy, {}, options);
  EXPECT_TRUE(stopped.steps.empty());
  EXPECT_EQ(stopped.stop_reason, "spy: nothing is safe");
  EXPECT_EQ(again->truth()->boxes.size(), 3u);
}

TEST(Task, LeavesThePileConsistentWhenCancelledMidway) {
  PileSpec spec;
  spec.seed = 21;
  spec.objects = 8;
  const Scene scene = generate_pile(spec, mujoco())->pile;
  // Cancelled by the caller after two steps, and by the stop condition inside a later step.
  auto pile = simulated_pile(scene, mujoco());
  auto p = planner("greedy:kba");
  const TaskOutcome two =
      *run_task(*pile, *p, {}, {}, {}, [](const TaskStep& t) { return t.step < 2; });
  ASSERT_EQ(two.steps.size(), 2u);
  EXPECT_EQ(two.stop_reason, "cancelled");
  EXPECT_EQ(scene_to_json(*pile->truth()), scene_to_json(*two.steps[1].after));
  int polls = 0;
  const StopCondition later(std::nullopt, [&] { return ++polls > 400; });
  auto pile2 = simulated_pile(scene, mujoco());
  const TaskOutcome cut = *run_task(*pile2, *planner("greedy:kba"), {}, {}, later);
  EXPECT_TRUE(cut.stopped);
  ASSERT_LT(cut.steps.size(), scene.boxes.size());
  const Scene expected = cut.steps.empty() ? scene : *cut.steps.back().after;
  EXPECT_EQ(scene_to_json(*pile2->truth()), scene_to_json(expected));
}

TEST(Task, RefusesABadTargetAndChangesNothing) {
  const Scene scene = testing::support_and_lone_box();
  for (const std::optional<int> target : {std::optional<int>(99), std::optional<int>()}) {
    TaskOptions options;
    options.goal = {Task::kRetrieve, target};
    auto pile = simulated_pile(scene, mujoco());
    auto p = planner("retrieve");
    auto out = run_task(*pile, *p, {}, options);
    ASSERT_FALSE(out);
    EXPECT_EQ(out.code(), ErrorCode::kInvalidArgument);
    EXPECT_EQ(pile->truth()->boxes.size(), 3u);
  }
  // A box removed earlier is no longer a target.
  auto pile = simulated_pile(scene, mujoco());
  ASSERT_TRUE(pile->remove(3, Hold{}, Eigen::Vector3d::UnitZ(), {}, {}));
  TaskOptions options;
  options.goal = {Task::kRetrieve, 3};
  EXPECT_NE(invalid_task_reason(*pile, options).find("not a box of the pile"), std::string::npos);
  options.goal = {Task::kClear, 1};
  EXPECT_NE(invalid_task_reason(*pile, options), "");
}

TEST(Retrieval, OfAFreeTargetTakesOneRemoval) {
  for (const std::string label : {"retrieve", "lookahead", "oracle"}) {
    TaskOptions options;
    options.goal = {Task::kRetrieve, 3};  // the lone box
    const TaskOutcome out = *run(testing::support_and_lone_box(), label, options);
    ASSERT_EQ(out.steps.size(), 1u) << label;
    EXPECT_EQ(out.steps[0].removed, 3) << label;
    EXPECT_TRUE(out.target_removed) << label;
  }
}

TEST(Retrieval, RemovesOnlyWhatRestsOnTheTarget) {
  for (const std::string label : {"retrieve", "lookahead", "oracle"}) {
    TaskOptions options;
    options.goal = {Task::kRetrieve, 1};  // the support, carrying box 2; box 3 stands apart
    const TaskOutcome out = *run(testing::support_and_lone_box(), label, options);
    ASSERT_EQ(out.steps.size(), 2u) << label;
    EXPECT_EQ(out.steps[0].removed, 2) << label;
    EXPECT_EQ(out.steps[1].removed, 1) << label;
    EXPECT_EQ(out.boxes_left, 1) << label;
  }
}

// A greedy planner ignores the goal, so its retrieval is its clearing cut at the target's removal:
// docs/results/tasks reads greedy DBA's retrievals off its clearings on that ground.
TEST(Retrieval, InGreedyOrderIsTheClearingCutAtTheTarget) {
  PileSpec spec;
  spec.seed = 22;
  spec.objects = 8;
  const Scene scene = generate_pile(spec, mujoco())->pile;
  const std::optional<int> target = draw_target(scene);
  ASSERT_TRUE(target);
  const TaskOutcome clear = *run(scene, "greedy:kba");
  TaskOptions options;
  options.goal = {Task::kRetrieve, target};
  const TaskOutcome retrieval = *run(scene, "greedy:kba", options);
  ASSERT_TRUE(retrieval.target_removed);
  ASSERT_GT(retrieval.steps.size(), 1u) << "the case needs a target that is not taken first";
  ASSERT_LT(retrieval.steps.size(), clear.steps.size());
  EXPECT_EQ(retrieval.steps.back().removed, *target);
  for (size_t i = 0; i < retrieval.steps.size(); ++i) {
    EXPECT_EQ(retrieval.steps[i].removed, clear.steps[i].removed) << i;
    EXPECT_EQ(retrieval.steps[i].sum_dU, clear.steps[i].sum_dU) << i;
    EXPECT_EQ(retrieval.steps[i].sum_dS, clear.steps[i].sum_dS) << i;
  }
}

TEST(Retrieval, DrawsTheBoxCarryingTheMostMass) {
  EXPECT_EQ(draw_target(testing::support_and_lone_box()), 1);
  Scene apart;
  apart.boxes.push_back(aligned_box(6, {0.3, 0.3, 0.3}, 0, 0, 0.001));
  apart.boxes.push_back(aligned_box(2, {0.3, 0.3, 0.3}, 1, 0, 0.0));
  EXPECT_EQ(draw_target(apart), 2);  // nothing carries: the lowest box
}

// The oracle's shortcuts (subset states with dead sets remembered; rollouts ended at 1 J) must
// reach the verdicts plain re-simulation reaches.
TEST(Oracle, ShortcutsKeepItsVerdicts) {
  int exists = 0, none = 0;
  // Piles of 7 boxes on mujoco: in seeds 32 and 35 every order has a collapse, in 30 one has none.
  for (uint64_t seed : {30u, 32u, 35u}) {
    PileSpec spec;
    spec.seed = seed;
    spec.objects = 7;
    const Scene scene = generate_pile(spec, mujoco())->pile;
    const Observation obs = *observe(scene, {});
    const Plan fast = planner("oracle", {{"seconds", 600}})->next({obs, {}, &scene}, {});
    const Plan plain =
        planner("oracle", {{"seconds", 600}, {"subset_states", 0}, {"early_stop", 0}})
            ->next({obs, {}, &scene}, {});
    ASSERT_TRUE(fast.collapse_free.has_value()) << seed;
    EXPECT_EQ(fast.collapse_free, plain.collapse_free) << seed;
    EXPECT_EQ(fast.choice, plain.choice) << seed;
    (*fast.collapse_free ? exists : none)++;
  }
  EXPECT_EQ(exists, 1);
  EXPECT_EQ(none, 2);
}

// A budget of rollouts ends the search as time does, but at the same place on every machine: an
// order of 7 removals needs 7 rollouts at least, so 6 cannot find it; a budget it never reaches
// finds what the unbounded search finds.
TEST(Oracle, ABudgetOfRolloutsEndsTheSearchWhereverItRuns) {
  PileSpec spec;
  spec.seed = 30;  // an order without a collapse exists (above)
  spec.objects = 7;
  const Scene scene = generate_pile(spec, mujoco())->pile;
  const Observation obs = *observe(scene, {});
  const Plan unbounded = planner("oracle", {{"seconds", 600}})->next({obs, {}, &scene}, {});
  ASSERT_EQ(unbounded.collapse_free, true);
  const Plan ample =
      planner("oracle", {{"seconds", 600}, {"rollouts", 100000}})->next({obs, {}, &scene}, {});
  EXPECT_EQ(ample.collapse_free, true);
  EXPECT_EQ(ample.choice, unbounded.choice);
  EXPECT_EQ(ample.states, unbounded.states);
  const Plan short_of_it =
      planner("oracle", {{"seconds", 600}, {"rollouts", 6}})->next({obs, {}, &scene}, {});
  EXPECT_FALSE(short_of_it.collapse_free.has_value());  // undecided
  EXPECT_FALSE(short_of_it.stopped);
  ASSERT_TRUE(short_of_it.choice);  // the gentlest removal, as when time runs out
  EXPECT_NE(short_of_it.note.find("within its budget"), std::string::npos) << short_of_it.note;
  const Plan again =
      planner("oracle", {{"seconds", 600}, {"rollouts", 6}})->next({obs, {}, &scene}, {});
  EXPECT_EQ(again.choice, short_of_it.choice);
  EXPECT_EQ(again.states, short_of_it.states);
}

TEST(Planners, RefuseBadNamesParametersAndSelectors) {
  auto& r = default_planner_registry();
  const auto unknown = r.create({"greedyy", {}, {}});
  ASSERT_FALSE(unknown);
  EXPECT_NE(unknown.error().find("known: greedy, lookahead"), std::string::npos);
  EXPECT_FALSE(r.create({"lookahead", {{"depth", 0}}, {}}));
  EXPECT_FALSE(r.create({"lookahead", {{"width", 2.5}}, {}}));
  EXPECT_FALSE(r.create({"lookahead", {{"wdth", 2}}, {}}));
  EXPECT_FALSE(r.create({"oracle", {}, {"kba", {}}}));     // it uses no selector
  EXPECT_FALSE(r.create({"lookahead", {}, {"kba", {}}}));  // KBA's sr are no disturbance
  EXPECT_FALSE(r.create({"greedy", {}, {"kbaa", {}}}));
  EXPECT_FALSE(planner_choice_from_string("greedy:"));
  EXPECT_EQ(planner_choice_from_string("greedy:dba")->label(), "greedy:dba");
}

TEST(TaskRows, RoundTripThroughCsv) {
  TaskRow a;
  a.pile = 3, a.seed = 77, a.objects = 9, a.planner = "lookahead:osea";
  a.knowledge = Knowledge::kPerceived, a.target = 4, a.step = 2, a.removed = 5, a.safe = false;
  a.collapse_free = true, a.seconds = 0.125, a.states = 13, a.views = 2, a.max_dU = 1.0 / 3;
  a.sum_dU = 0.7, a.sum_dS = 1e-17, a.boxes_left = 7, a.rest = false, a.held = 6;
  TaskRow end = a;
  end.removed.reset(), end.collapse_free.reset(), end.target.reset(), end.held.reset();
  end.step = 3, end.cleared = true, end.stop_reason = "no order, none found";
  const auto rows = *task_rows_from_csv(task_rows_to_csv({a, end}));
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(task_rows_to_csv(rows), task_rows_to_csv({a, end}));
  EXPECT_EQ(rows[0].max_dU, a.max_dU);
  EXPECT_EQ(rows[0].collapse_free, true);
  EXPECT_FALSE(rows[1].removed);
  EXPECT_EQ(rows[1].stop_reason, "no order; none found");
  EXPECT_EQ(rows[0].held, 6);
  EXPECT_FALSE(rows[1].held);
  EXPECT_FALSE(task_rows_from_csv("1,2,3\n"));
  // A file from before the second hand (no `held` column) reads as one hand.
  const auto old = task_rows_from_csv("1,11,2,oracle,full,,1,5,1,1,2,3,1,0.5,0.5,0,1,1,0,0,\n");
  ASSERT_TRUE(old) << old.error();
  EXPECT_EQ((*old)[0].removed, 5);
  EXPECT_FALSE((*old)[0].held);
}

TEST(TaskCli, ClearsAndRetrievesWithJsonSteps) {
  const auto dir = testing::scratch();
  const std::string scene = (dir / "support.json").string();
  ASSERT_TRUE(write_text_file(scene, scene_to_json(testing::support_and_lone_box())));
  const auto cleared = testing::adom("clear --scene " + scene + " --engine mujoco");
  ASSERT_EQ(cleared.code, 0) << cleared.err;
  const auto j = nlohmann::json::parse(cleared.out);
  EXPECT_TRUE(j["cleared"]);
  ASSERT_EQ(j["steps"].size(), 3u);
  EXPECT_EQ(j["steps"][0]["removed"], 2);  // the carried box first
  EXPECT_TRUE(j["steps"][0].contains("maxDU"));
  EXPECT_TRUE(j["steps"][0].contains("sumDU"));
  const auto got = testing::adom("retrieve --scene " + scene + " --target 1 --engine mujoco");
  ASSERT_EQ(got.code, 0) << got.err;
  EXPECT_TRUE(nlohmann::json::parse(got.out)["targetRemoved"]);
  for (const std::string bad :
       {"retrieve --scene " + scene + " --target 9", "clear --scene " + scene + " --planner nope",
        "clear --scene " + scene + " --planner lookahead --param depth=0"}) {
    const auto r = testing::adom(bad);
    EXPECT_EQ(r.code, 2) << bad << ": " << r.err;
    EXPECT_TRUE(r.out.empty()) << bad;
  }
  const auto listed = nlohmann::json::parse(testing::adom("planners").out);
  bool oracle_reads_truth = false;
  for (const auto& p : listed["planners"])
    if (p["name"] == "oracle") oracle_reads_truth = p["traits"]["usesTruth"];
  EXPECT_TRUE(oracle_reads_truth);
}

}  // namespace
}  // namespace adom
