// SPDX-License-Identifier: Apache-2.0
// The paper's selectors on scenes whose right answer is known by hand.

#include <gtest/gtest.h>

#include "adom/generator.h"
#include "adom/removal.h"
#include "adom/selector_registry.h"
#include "test_utilities/scenes.h"

namespace adom {
namespace {

Selection select(const std::string& name, const Scene& s, const ParamValues& p = {}) {
  auto selector = default_registry().create(name, p);
  EXPECT_TRUE(selector) << selector.error();
  return (*selector)->rank(*observe(s, {}), StopCondition{});
}

double rank_of(const Selection& s, int id) {
  for (const Rank& r : s.ranks)
    if (r.id == id) return r.rank;
  return NAN;
}

TEST(Fig2, ChaPicksTheHigherBoxAndThePlankFalls) {
  const Scene s = testing::fig2_scene();
  const Selection cha = select("cha", s);
  ASSERT_EQ(cha.selected, 2);
  const auto removal = remove_box(s, 2, PhysicsParams{});
  ASSERT_TRUE(removal);
  double plank_du = 0;
  for (const BoxDisturbance& d : removal->disturbance.boxes)
    if (d.id == 3) plank_du = d.dU;
  EXPECT_GT(plank_du, 50.0);  // about 50 kg falling some 0.3 m
}

TEST(Fig2, KbaPicksThePlankAndSaysWhichWayToLiftIt) {
  const Selection kba = select("kba", testing::fig2_scene());
  ASSERT_EQ(kba.selected, 3);
  EXPECT_EQ(rank_of(kba, 1), 0.0);  // carries box 2
  EXPECT_EQ(rank_of(kba, 2), 0.0);  // carries the plank
  // Plank: ground (0, 0, -1) and the box edge (sin 35, 0, -cos 35): a lune 2 (pi - 35 deg).
  EXPECT_NEAR(rank_of(kba, 3), 2 * (testing::kPi - testing::deg(35)), 1e-3);
  ASSERT_TRUE(kba.direction);
  EXPECT_GT(kba.direction->z(), 0.5);
  EXPECT_LT(kba.direction->x(), 0.0);  // away from the box it leans on
}

TEST(Fig2, DbaPicksThePlank) {
  const Selection dba = select("dba", testing::fig2_scene());
  ASSERT_EQ(dba.selected, 3);
  EXPECT_LT(rank_of(dba, 3), 0.5);
}

TEST(Kba, GravityRuleMakesACarryingBoxImmovableAndMayRefuse) {
  Scene s;
  s.boxes.push_back(testing::aligned_box(1, {0.4, 0.4, 0.4}, 0, 0, 0));
  s.boxes.push_back(testing::aligned_box(2, {0.3, 0.3, 0.2}, 0, 0, 0.4));
  const Selection kba = select("kba", s);
  EXPECT_EQ(rank_of(kba, 1), 0.0);
  EXPECT_NEAR(rank_of(kba, 2), 2 * testing::kPi, 1e-9);
  EXPECT_EQ(kba.selected, 2);
}

TEST(Kba, AssumesAHiddenSupportUnlessToldNotTo) {
  ObserveOptions opt;
  opt.knowledge = Knowledge::kPartial;
  opt.viewpoint = Eigen::Vector3d(3, 0.2, 3);  // the overhanging lid hides the box under it
  Scene s;
  s.boxes.push_back(testing::aligned_box(1, {0.5, 0.5, 0.3}, 0, 0, 0));
  s.boxes.push_back(testing::aligned_box(2, {0.6, 0.6, 0.2}, 0, 0, 0.3));  // covers box 1
  const Observation obs = *observe(s, opt);
  ASSERT_EQ(obs.boxes.size(), 1u);
  ASSERT_TRUE(obs.boxes[0].contacts.empty());
  const Selection assumed = (*default_registry().create("kba"))->rank(obs, StopCondition{});
  EXPECT_NEAR(assumed.ranks[0].rank, 2 * testing::kPi, 1e-9);
  ASSERT_TRUE(assumed.direction);
  EXPECT_LT((*assumed.direction - Eigen::Vector3d::UnitZ()).norm(), 1e-12);
  const Selection strict =
      (*default_registry().create("kba", {{"assume_support", 0}}))->rank(obs, StopCondition{});
  EXPECT_NEAR(strict.ranks[0].rank, 4 * testing::kPi, 1e-9);
}

TEST(Kba, RefusesWhenEveryRankIsZero) {
  // A box on the ground carrying another (an observation built by hand): nothing is free.
  Observation obs;
  ObservedBox b;
  b.box = testing::aligned_box(1, {0.3, 0.3, 0.3}, 0, 0, 0);
  b.contacts.push_back({kGroundId, {0, 0, -1}, {0, 0, 0}, 0, {}});
  b.contacts.push_back({2, {0, 0, 1}, {0, 0, 0.3}, 0, {}});
  obs.boxes.push_back(b);
  const auto kba = default_registry().create("kba");
  const Selection s = (*kba)->rank(obs, StopCondition{});
  EXPECT_FALSE(s.selected);
  ASSERT_EQ(s.ranks.size(), 1u);
  EXPECT_EQ(s.ranks[0].rank, 0.0);
}

// 20 generated piles in four blocks of five, so that CTest can run the blocks in parallel. The
// shortcuts are engine-neutral; MuJoCo keeps this quick.
class DbaShortcuts : public ::testing::TestWithParam<int> {};

TEST_P(DbaShortcuts, DoNotChangeTheChoiceOnGeneratedPiles) {
  PhysicsParams physics;
  physics.engine = "mujoco";
  for (uint64_t seed = 5 * GetParam() + 1; seed <= 5 * GetParam() + 5; ++seed) {
    PileSpec spec;
    spec.seed = seed;
    spec.objects = 5;
    const auto pile = generate_pile(spec, physics);
    ASSERT_TRUE(pile);
    const Observation obs = *observe(pile->pile, {});
    const auto fast = default_registry().create("dba", {{"horizon", 0.5}}, {physics});
    const auto slow =
        default_registry().create("dba", {{"horizon", 0.5}, {"shortcuts", 0}}, {physics});
    const Selection a = (*fast)->rank(obs, StopCondition{});
    const Selection b = (*slow)->rank(obs, StopCondition{});
    EXPECT_EQ(a.selected, b.selected) << "seed " << seed;
    for (size_t i = 0; i < b.ranks.size(); ++i) {
      EXPECT_TRUE(b.ranks[i].exact);
      if (a.ranks[i].exact)
        EXPECT_EQ(a.ranks[i].rank, b.ranks[i].rank) << "seed " << seed;
      else
        EXPECT_LE(a.ranks[i].rank, b.ranks[i].rank) << "a bound above the true rank, seed " << seed;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(TwentyPiles, DbaShortcuts, ::testing::Range(0, 4));

// Rollouts in parallel give the serial run's answer on every engine, with and without the
// shortcuts: the choice, every rank to the bit and which ranks are exact (a stopped rollout's
// bound is the serial one, whatever finished first).
class DbaThreads : public ::testing::TestWithParam<PhysicsEngine> {};

TEST_P(DbaThreads, GiveTheSerialChoiceAndRanks) {
  PhysicsParams physics;
  physics.engine = "mujoco";
  PileSpec spec;
  spec.seed = 11;
  spec.objects = 6;
  const auto pile = generate_pile(spec, physics);
  ASSERT_TRUE(pile) << pile.error();
  physics.engine = GetParam().name;
  const Observation obs = *observe(pile->pile, {});
  for (int shortcuts : {0, 1}) {
    auto run = [&](int threads) {
      const auto dba = default_registry().create(
          "dba", {{"horizon", 0.5}, {"threads", threads}, {"shortcuts", shortcuts}}, {physics});
      return (*dba)->rank(obs, StopCondition{});
    };
    const Selection serial = run(1);
    ASSERT_TRUE(serial.selected);
    if (shortcuts == 1)  // the pile must exercise the shortcut for the test to mean anything
      EXPECT_TRUE(std::any_of(serial.ranks.begin(), serial.ranks.end(),
                              [](const Rank& r) { return !r.exact; }));
    for (int threads : {2, 3}) {
      const Selection parallel = run(threads);
      SCOPED_TRACE("shortcuts " + std::to_string(shortcuts) + ", threads " +
                   std::to_string(threads));
      EXPECT_EQ(parallel.selected, serial.selected);
      ASSERT_EQ(parallel.ranks.size(), serial.ranks.size());
      for (size_t i = 0; i < serial.ranks.size(); ++i) {
        EXPECT_EQ(parallel.ranks[i].id, serial.ranks[i].id);
        EXPECT_EQ(parallel.ranks[i].exact, serial.ranks[i].exact) << "box " << serial.ranks[i].id;
        EXPECT_EQ(parallel.ranks[i].rank, serial.ranks[i].rank) << "box " << serial.ranks[i].id;
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(AllEngines, DbaThreads, ::testing::ValuesIn(engine_registry().list()),
                         [](const auto& info) { return info.param.name; });

TEST(Dba, HonoursTheStopCondition) {
  std::atomic<bool> cancelled{true};
  const auto dba = default_registry().create("dba");
  const Selection s = (*dba)->rank(*observe(testing::fig2_scene(), {}),
                                   StopCondition{std::nullopt, [&] { return cancelled.load(); }});
  EXPECT_TRUE(s.stopped);
  EXPECT_FALSE(s.selected);
  EXPECT_LT(s.seconds, 1.0);
}

TEST(Registry, RejectsUnknownSelectorsAndParameters) {
  EXPECT_FALSE(default_registry().create("random"));
  EXPECT_FALSE(default_registry().create("kba", {{"colour", 1}}));
  EXPECT_FALSE(default_registry().create("dba", {{"horizon", -1}}));
  EXPECT_FALSE(default_registry().add(
      {"kba", "again", {}, [](const ParamValues&, const SelectorContext&) { return nullptr; }}));
  SelectorRegistry own;
  ASSERT_TRUE(own.add({"null", "makes nothing", {}, [](const ParamValues&, const SelectorContext&) {
                         return nullptr;
                       }}));
  EXPECT_FALSE(own.create("null"));
  PhysicsParams unknown;
  unknown.engine = "bullet";
  const auto dba = default_registry().create("dba", {}, {unknown});
  ASSERT_FALSE(dba);
  EXPECT_NE(dba.error().find("bullet"), std::string::npos);
  ParamValues v;
  EXPECT_TRUE(parse_param("horizon=0.5", v));
  EXPECT_EQ(v["horizon"], 0.5);
  EXPECT_FALSE(parse_param("horizon", v));
  EXPECT_FALSE(parse_param("horizon=soon", v));
}

TEST(Registry, IntegerAndBooleanParametersTakeOnlyTheirValues) {
  const auto half_thread = default_registry().create("dba", {{"threads", 1.5}});
  ASSERT_FALSE(half_thread);
  EXPECT_NE(half_thread.error().find("is integer"), std::string::npos) << half_thread.error();
  const auto half_true = default_registry().create("dba", {{"shortcuts", 0.5}});
  ASSERT_FALSE(half_true);
  EXPECT_NE(half_true.error().find("boolean (0 or 1)"), std::string::npos) << half_true.error();
  EXPECT_TRUE(default_registry().create("dba", {{"threads", 2}, {"shortcuts", 0}}));
  const SelectorInfo* dba = default_registry().find("dba");
  EXPECT_FALSE(dba->higher_wins);
  EXPECT_EQ(dba->rank_unit, "J");
  EXPECT_TRUE(default_registry().find("kba")->higher_wins);
  EXPECT_EQ(default_registry().find("kba")->rank_unit, "sr");
}

}  // namespace
}  // namespace adom
