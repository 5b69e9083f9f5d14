// SPDX-License-Identifier: Apache-2.0
#include "adom/generator.h"

#include <gtest/gtest.h>

#include "adom/contacts.h"
#include "adom/random.h"
#include "adom/scene_io.h"
#include "adom/statics.h"

namespace adom {
namespace {

TEST(Random, SameSeedSameStreamAndUniformInRange) {
  Rng a(42), b(42);
  for (int i = 0; i < 1000; ++i) {
    const double x = a.uniform();
    EXPECT_EQ(x, b.uniform());
    EXPECT_GE(x, 0.0);
    EXPECT_LT(x, 1.0);
  }
}

TEST(Random, FirstValueOfTheStandardEngineIsFixed) {
  // std::mt19937_64 seeded with the default 5489 has a 10000th output fixed by the standard.
  std::mt19937_64 e;
  e.discard(9999);
  EXPECT_EQ(e(), 9981545732273789042ULL);
  Rng r(5489);
  EXPECT_EQ(r.next(), std::mt19937_64{}());
}

TEST(Random, IntegersCoverTheirRangeEvenly) {
  Rng r(7);
  std::vector<int> counts(21, 0);
  for (int i = 0; i < 21000; ++i) ++counts[r.uniform_int(5, 25) - 5];
  for (int c : counts) EXPECT_NEAR(c, 1000, 150);
}

TEST(Random, RotationsAreUnitAndUnbiased) {
  Rng r(9);
  Eigen::Vector3d mean_z = Eigen::Vector3d::Zero();
  for (int i = 0; i < 4000; ++i) {
    const Eigen::Quaterniond q = r.rotation();
    EXPECT_NEAR(q.norm(), 1.0, 1e-12);
    mean_z += q.toRotationMatrix().col(2);
  }
  EXPECT_LT((mean_z / 4000).norm(), 0.05);  // a uniform axis averages to zero
}

TEST(Random, DerivedSeedsDifferPerIndex) {
  EXPECT_NE(derive_seed(1, 0), derive_seed(1, 1));
  EXPECT_NE(derive_seed(1, 0), derive_seed(2, 0));
  EXPECT_EQ(derive_seed(5, 3), derive_seed(5, 3));
}

TEST(Generator, DropFollowsThePapersDistributionWithoutOverlap) {
  for (uint64_t seed = 1; seed <= 20; ++seed) {
    PileSpec spec;
    spec.seed = seed;
    const Scene s = drop_boxes(spec);
    EXPECT_GE(s.boxes.size(), 5u);
    EXPECT_LE(s.boxes.size(), 25u);
    EXPECT_EQ(s.walls.size(), 4u);
    for (const Box& b : s.boxes) {
      EXPECT_GE(b.volume(), 0.01 - 1e-12);
      EXPECT_LE(b.volume(), 0.09 + 1e-12);
      EXPECT_DOUBLE_EQ(b.density, 2300.0);
      EXPECT_LE(b.size.maxCoeff() / b.size.minCoeff(), 2.0 * std::sqrt(2.0) + 1e-9);
    }
    EXPECT_EQ(invalid_scene_reason(s, SceneLimits{.overlap_tolerance = 0.0}), "")
        << "seed " << seed;
    EXPECT_EQ(max_penetration(s), 0.0) << "seed " << seed;
  }
}

TEST(Generator, ObjectCountFlagIsHonoured) {
  PileSpec spec;
  spec.objects = 11;
  EXPECT_EQ(drop_boxes(spec).boxes.size(), 11u);
}

TEST(Generator, SameSeedGivesTheSamePileBitForBit) {
  PileSpec spec;
  spec.seed = 12345;
  spec.objects = 6;
  const auto a = generate_pile(spec, PhysicsParams{});
  const auto b = generate_pile(spec, PhysicsParams{});
  ASSERT_TRUE(a && b);
  EXPECT_EQ(scene_to_json(a->pile), scene_to_json(b->pile));
  spec.seed = 12346;
  EXPECT_NE(scene_to_json(generate_pile(spec, PhysicsParams{})->pile), scene_to_json(a->pile));
}

// Every engine's generated piles are certified at rest, and hold up when checked by a fresh
// simulation of the same engine and of every other engine: 2 s with all boxes free move no box
// by more than 1 mm in the same engine, 1 cm in another.
class GeneratedBy : public ::testing::TestWithParam<PhysicsEngine> {};

TEST_P(GeneratedBy, PilesStandOnTheirOwnInEveryEngine) {
  int carrying = 0;  // boxes carrying another (a contact normal pointing up to a box)
  for (uint64_t seed : {77, 78, 79}) {
    PileSpec spec;
    spec.seed = seed;
    spec.objects = 8;
    PhysicsParams physics;
    physics.engine = GetParam().name;
    const auto g = generate_pile(spec, physics);
    ASSERT_TRUE(g) << g.error();
    EXPECT_TRUE(g->rest);
    EXPECT_TRUE(g->certificate.at_rest);
    EXPECT_LE(g->certificate.drift.distance, physics.rest.certify_drift);
    EXPECT_TRUE(g->pile.walls.empty());
    EXPECT_EQ(invalid_scene_reason(g->pile), "");
    EXPECT_LT(max_penetration(g->pile), 1e-3);
    for (const PhysicsEngine& checker : engine_registry().list()) {
      PhysicsParams other;
      other.engine = checker.name;
      auto sim = std::move(start_simulation(g->pile, other)).value();
      sim->advance(2.0);
      // Its own engine holds the pile to the certificate's millimetre. Another contact model
      // sinks each layer by a different fraction of a millimetre, which tilts the top of a
      // tall stack by a millimetre or two (seed 79 from ode: 1.5 mm in mujoco); a fall is
      // centimetres, the bound issue 19 sets for piles that stand in every engine.
      const double bound = checker.name == GetParam().name ? 1e-3 : 1e-2;
      const Drift d = max_drift(g->pile, sim->scene());
      EXPECT_LT(d.distance, bound)
          << "seed " << seed << ": box " << d.id << " moved in " << checker.name;
    }
    for (const BoxContacts& bc : find_contacts(g->pile))
      carrying += std::any_of(bc.contacts.begin(), bc.contacts.end(), [](const Contact& c) {
        return c.other != kGroundId && c.normal.z() > 0.5;
      });
  }
  EXPECT_GT(carrying, 0) << "piles, not boxes side by side";
}

INSTANTIATE_TEST_SUITE_P(AllEngines, GeneratedBy, ::testing::ValuesIn(engine_registry().list()),
                         [](const auto& info) { return info.param.name; });

TEST(Generator, APileThatNeverComesToRestIsRefusedWithItsSeed) {
  PileSpec spec;
  spec.seed = 5;
  spec.objects = 6;
  PhysicsParams physics;
  physics.rest.max_time = 0.05;  // no settle can finish
  const auto g = generate_pile(spec, physics, CertifyPolicy{1, 1});
  ASSERT_FALSE(g);
  EXPECT_NE(g.error().find("seed 5"), std::string::npos) << g.error();
  EXPECT_NE(g.error().find("2 draws"), std::string::npos) << g.error();
}

// Certified by every engine. ode as Gazebo runs it (50 quickstep sweeps, its friction pyramid on
// fixed axes, which holds up to sqrt(2) mu N on a diagonal) certifies piles that are out of
// balance (docs/physics.md); with mujoco certifying too, such a draw is redrawn, and the pile
// that comes out stands in mujoco (a fresh 2 s run) and balances by the statics check, which
// shares nothing with either engine.
TEST(Generator, ADrawAnotherEngineRejectsIsRedrawn) {
  PileSpec spec;
  spec.seed = 77;
  spec.objects = 8;
  PhysicsParams loose;
  loose.engine = "ode";
  loose.config["iterations"] = 50;
  CertifyPolicy none;
  none.other_engines = std::vector<std::string>{};
  const auto alone = generate_pile(spec, loose, none);
  ASSERT_TRUE(alone) << alone.error();
  ASSERT_FALSE(static_equilibrium(alone->pile).balanced()) << "the case needs a bad pile";

  CertifyPolicy policy;
  policy.other_engines = {"mujoco", "ode"};  // its own engine is skipped
  const auto g = generate_pile(spec, loose, policy);
  ASSERT_TRUE(g) << g.error();
  EXPECT_GE(g->engine_rejections, 1);
  EXPECT_EQ(g->redraws, g->engine_rejections);
  const auto mujoco_checks =
      std::count_if(g->phases.begin(), g->phases.end(),
                    [](const PhysicsPhase& p) { return p.name == "certify:mujoco"; });
  EXPECT_EQ(mujoco_checks, g->redraws + 1);
  EXPECT_FALSE(std::any_of(g->phases.begin(), g->phases.end(),
                           [](const PhysicsPhase& p) { return p.name == "certify:ode"; }));
  EXPECT_TRUE(static_equilibrium(g->pile).balanced());
  PhysicsParams mujoco;
  mujoco.engine = "mujoco";
  auto sim = std::move(start_simulation(g->pile, mujoco)).value();
  sim->advance(2.0);
  EXPECT_LT(max_drift(g->pile, sim->scene()).distance, policy.other_drift);

  // By default mujoco certifies an ode pile: the same redraws, the same pile.
  const auto by_default = generate_pile(spec, loose);
  ASSERT_TRUE(by_default) << by_default.error();
  EXPECT_EQ(by_default->engine_rejections, g->engine_rejections);
  EXPECT_EQ(scene_to_json(by_default->pile), scene_to_json(g->pile));
}

// Every other engine certifies a pile unless the user says otherwise, cheapest first: a pile
// then stands in every contact model. Where they accept the draw the pile is the one a single
// engine makes (a certificate only filters), with the others' certificates in its phases.
TEST(Generator, EveryOtherEngineCertifiesByDefault) {
  using Engines = std::vector<std::string>;
  EXPECT_EQ(default_certify_engines("mujoco", "mujoco"), (Engines{"ode", "simbody"}));
  EXPECT_EQ(default_certify_engines("ode", "ode"), (Engines{"mujoco", "simbody"}));
  EXPECT_EQ(default_certify_engines("simbody", "simbody"), (Engines{"ode", "mujoco"}));
  EXPECT_EQ(default_certify_engines("simbody", "mujoco"), Engines{"ode"});  // + the drop engine
  EXPECT_FALSE(certify_engines_named({}));
  EXPECT_EQ(certify_engines_named({"none"}), Engines{});
  EXPECT_EQ(certify_engines_named({"ode", "simbody"}), (Engines{"ode", "simbody"}));
  EXPECT_EQ(certify_engines_named({"all"}), (Engines{"ode", "mujoco", "simbody"}));
  CertifyPolicy mixed;
  mixed.other_engines = certify_engines_named({"none", "ode"});
  EXPECT_NE(mixed.invalid_reason().find("'none'"), std::string::npos) << mixed.invalid_reason();
  mixed.other_engines = certify_engines_named({"ode", "all"});
  EXPECT_NE(mixed.invalid_reason().find("'all'"), std::string::npos) << mixed.invalid_reason();

  PileSpec spec;
  spec.seed = 3;
  spec.objects = 6;
  PhysicsParams mujoco;
  mujoco.engine = "mujoco";
  const auto g = generate_pile(spec, mujoco);
  ASSERT_TRUE(g) << g.error();
  ASSERT_EQ(g->engine_rejections, 0) << "the case needs a draw every engine accepts";
  std::vector<std::string> order;
  for (const auto& p : g->phases)
    if (p.name.rfind("certify:", 0) == 0) order.push_back(p.name + "/" + p.engine);
  EXPECT_EQ(order, (Engines{"certify:ode/ode", "certify:simbody/simbody"}));
  CertifyPolicy none;
  none.other_engines = certify_engines_named({"none"});
  const auto alone = generate_pile(spec, mujoco, none);
  ASSERT_TRUE(alone) << alone.error();
  EXPECT_FALSE(std::any_of(alone->phases.begin(), alone->phases.end(),
                           [](auto& p) { return p.name.rfind("certify:", 0) == 0; }));
  EXPECT_EQ(scene_to_json(g->pile), scene_to_json(alone->pile));
  // "all" names every engine, cheapest first; the pile's own certifies it anyway: the default.
  CertifyPolicy all;
  all.other_engines = certify_engines_named({"all"});
  const auto every = generate_pile(spec, mujoco, all);
  ASSERT_TRUE(every) << every.error();
  order.clear();
  for (const auto& p : every->phases)
    if (p.name.rfind("certify:", 0) == 0) order.push_back(p.name + "/" + p.engine);
  EXPECT_EQ(order, (Engines{"certify:ode/ode", "certify:simbody/simbody"}));
  EXPECT_EQ(scene_to_json(every->pile), scene_to_json(g->pile));
}

TEST(Generator, BadSpecsAreRefused) {
  PileSpec spec;
  spec.objects = -1;
  EXPECT_FALSE(generate_pile(spec, PhysicsParams{}));
  spec = {};
  spec.min_volume = 0;
  EXPECT_FALSE(generate_pile(spec, PhysicsParams{}));
}

// A clock that only tells the time, as a settle monitor sees it.
struct Clock : Simulation {
  double t = 0.0;
  void advance(double dt) override { t += dt; }
  double time() const override { return t; }
  Scene scene() const override { return {}; }
  double max_speed() const override { return 0.0; }
  double max_spin() const override { return 0.0; }
  double energy() const override { return 0.0; }
  long work() const override { return 0; }
};

TEST(GenerationClock, CountsEverySettleOfAGeneration) {
  GenerationClock clock;
  Clock first, second;
  first.advance(0.5);
  EXPECT_DOUBLE_EQ(clock(first), 0.5);
  first.advance(0.5);
  EXPECT_DOUBLE_EQ(clock(first), 1.0);
  second.advance(0.01);  // the next settle starts its own clock
  EXPECT_DOUBLE_EQ(clock(second), 1.01);
  second.advance(0.99);
  EXPECT_DOUBLE_EQ(clock(second), 2.0);
}

}  // namespace
}  // namespace adom
