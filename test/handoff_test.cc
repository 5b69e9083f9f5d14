// SPDX-License-Identifier: Apache-2.0
// Hand-off generation (issue 33): a pile dropped in one engine and settled on, certified, by the
// pile's own.

#include <gtest/gtest.h>

#include <algorithm>

#include "adom/generator.h"
#include "adom/scene_io.h"
#include "adom/statics.h"

namespace adom {
namespace {

std::vector<std::pair<std::string, std::string>> phases_of(const GeneratedPile& g) {
  std::vector<std::pair<std::string, std::string>> out;
  for (const PhysicsPhase& p : g.phases) out.emplace_back(p.name, p.engine);
  return out;
}

TEST(HandOff, ASimbodyPileIsDroppedInMujocoAndCertifiedByEveryEngine) {
  PileSpec spec;
  spec.seed = 11;
  spec.objects = 6;
  const PhysicsParams simbody;  // the default engine
  const auto g = generate_pile(spec, simbody);
  ASSERT_TRUE(g) << g.error();
  EXPECT_EQ(g->drop_engine, "mujoco");
  ASSERT_EQ(g->redraws, 0);
  ASSERT_EQ(g->resettles, 0);
  const std::vector<std::pair<std::string, std::string>> expected{
      {"drop", "mujoco"},     {"settle", "mujoco"},   {"handoff", "simbody"},
      {"certify", "simbody"}, {"certify:ode", "ode"}, {"certify:mujoco", "mujoco"}};
  EXPECT_EQ(phases_of(*g), expected);
  EXPECT_TRUE(g->rest);

  // Independently: the pile's own engine, started fresh on it, holds it to a millimetre, and
  // the forces of the statics check (no simulation) balance every box.
  auto sim = std::move(start_simulation(g->pile, simbody)).value();
  sim->advance(2.0);
  EXPECT_LT(max_drift(g->pile, sim->scene()).distance, 1e-3);
  EXPECT_TRUE(static_equilibrium(g->pile).balanced());
  // The hand-off moved the mujoco pile by what a contact model's sinking does, not a fall.
  EXPECT_LT(g->handoff_drift.distance, 0.02);
}

TEST(HandOff, DroppingInThePilesOwnEngineGivesThePileOfBefore) {
  // Made by the binary before hand-off existed (adom generate --objects 6 --seed 11, simbody).
  const auto before =
      load_scene(std::string(ADOM_TEST_DATA) + "/seed-11-6-simbody-dropped-in-simbody.json");
  ASSERT_TRUE(before) << before.error();
  PileSpec spec;
  spec.seed = 11;
  spec.objects = 6;
  CertifyPolicy own;
  own.drop_engine = "simbody";
  own.other_engines = std::vector<std::string>{};  // as before: no other engine certifies
  const auto g = generate_pile(spec, PhysicsParams{}, own);
  ASSERT_TRUE(g) << g.error();
  EXPECT_EQ(g->drop_engine, "simbody");
  EXPECT_EQ(g->handoff_drift.distance, 0.0);
  EXPECT_EQ(scene_to_json(g->pile), scene_to_json(*before));
  EXPECT_FALSE(std::any_of(g->phases.begin(), g->phases.end(),
                           [](const PhysicsPhase& p) { return p.name == "handoff"; }));
}

TEST(HandOff, OtherEnginesDropTheirOwnPilesByDefault) {
  EXPECT_EQ(default_drop_engine("simbody"), "mujoco");
  EXPECT_EQ(default_drop_engine("mujoco"), "mujoco");
  EXPECT_EQ(default_drop_engine("ode"), "ode");
  CertifyPolicy policy;
  EXPECT_EQ(policy.drop_engine_for("ode"), "ode");
  policy.drop_engine = "simbody";
  EXPECT_EQ(policy.drop_engine_for("mujoco"), "simbody");
}

TEST(HandOff, AnUnknownDropEngineIsRefusedBeforeAnythingRuns) {
  CertifyPolicy policy;
  policy.drop_engine = "bullet";
  PileSpec spec;
  spec.objects = 5;
  const auto g = generate_pile(spec, PhysicsParams{}, policy);
  ASSERT_FALSE(g);
  EXPECT_EQ(g.code(), ErrorCode::kInvalidArgument);
  EXPECT_NE(g.error().find("unknown drop engine 'bullet'"), std::string::npos) << g.error();
}

TEST(HandOff, AHandOffThatNeverComesToRestIsRedrawnThenRefused) {
  PileSpec spec;
  spec.seed = 5;
  spec.objects = 6;
  PhysicsParams physics;         // simbody, dropped in mujoco
  physics.rest.max_time = 0.05;  // no settle can finish, the hand-off's neither
  const auto g = generate_pile(spec, physics, CertifyPolicy{1, 1});
  ASSERT_FALSE(g);
  EXPECT_NE(g.error().find("2 draws"), std::string::npos) << g.error();
}

// The farthest any box gets from where `pile` has it, sampled every 0.05 s over `seconds` of a
// fresh simulation of the pile in `engine`, and whose.
Drift largest_excursion(const Scene& pile, const std::string& engine, double seconds) {
  auto sim = std::move(start_simulation(pile, PhysicsParams{engine, {}, {}})).value();
  Drift largest;
  while (sim->time() < seconds - 1e-9) {
    sim->advance(0.05);
    const Drift d = max_drift(pile, sim->scene());
    if (d.distance > largest.distance) largest = d;
  }
  return largest;
}

// Pile 264 of Table I's hand-off piles (seed 2013): mujoco's rest puts its box 18 where simbody
// swings it about 0.9 mm back and forth, once a second, below the rest criterion's 1 mm/s. The
// 1 s certificate passed it at a turning point; the creep bound over its last half does not.
TEST(HandOff, APileThatStillMovesAfterTheHandOffIsSettledOnNotRedrawn) {
  const auto before =
      load_scene(std::string(ADOM_TEST_DATA) + "/seed-2013-simbody-handoff-pile-264.json");
  ASSERT_TRUE(before) << before.error();
  PileSpec spec;
  spec.seed = 1321742423899697146ULL;  // the experiment's pile 264
  CertifyPolicy table1;                // the options Table I's hand-off piles were made with
  table1.other_engines = std::vector<std::string>{};
  CertifyPolicy unbounded = table1;
  unbounded.other_creep = 0.0;
  const auto old = generate_pile(spec, PhysicsParams{}, unbounded);
  ASSERT_TRUE(old) << old.error();
  EXPECT_EQ(scene_to_json(old->pile), scene_to_json(*before));  // no bound: the pile of before
  const Drift swing = largest_excursion(old->pile, "simbody", 2.0);
  EXPECT_EQ(swing.id, 18);
  EXPECT_GT(swing.distance, 5e-4);

  const auto g = generate_pile(spec, PhysicsParams{}, table1);
  ASSERT_TRUE(g) << g.error();
  EXPECT_TRUE(g->rest);
  EXPECT_EQ(g->redraws, 0);
  EXPECT_GT(g->resettles, old->resettles);
  // Independently of the certificate: simbody, started afresh, holds every box of the new pile
  // to a tenth of a millimetre over two seconds sampled twenty times a second.
  EXPECT_LT(largest_excursion(g->pile, "simbody", 2.0).distance, 1e-4);
}

// What a progress line says is left, by hand from the plan: drop and settle in the drop engine,
// the hand-off and the certificate in the pile's, then every other certificate.
TEST(HandOff, ProgressSaysWhatIsLeft) {
  PhysicsParams simbody;
  simbody.rest.max_time = 20;
  simbody.rest.certify_time = 1;
  CertifyPolicy policy;
  EXPECT_EQ(generation_left("drop", simbody, policy),
            "then mujoco settle (<= 20 s simulated), simbody handoff (<= 20 s simulated), "
            "simbody certify (1 s), ode certify (1 s), mujoco certify (1 s)");
  EXPECT_EQ(generation_left("certify", simbody, policy),
            "then ode certify (1 s), mujoco certify (1 s)");
  EXPECT_EQ(generation_left("resettle", simbody, policy),
            "then simbody certify (1 s), ode certify (1 s), mujoco certify (1 s)");
  EXPECT_EQ(generation_left("certify:mujoco", simbody, policy), "");
  PhysicsParams mujoco = simbody;
  mujoco.engine = "mujoco";
  policy.other_engines = {"ode"};
  EXPECT_EQ(generation_left("settle", mujoco, policy),
            "then mujoco certify (1 s), ode certify (1 s)");
}

}  // namespace
}  // namespace adom
