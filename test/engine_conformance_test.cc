// SPDX-License-Identifier: Apache-2.0
// One suite of analytic physics checks run over every registered engine (rest, free fall,
// stacking, friction on inclines, tipping, energy, interpenetration, contact normals, the rest
// certificate): a new engine gets it for free.

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <tuple>

#include "adom/contacts.h"
#include "adom/physics.h"
#include "adom/removal.h"
#include "adom/statics.h"
#include "test_utilities/scenes.h"

namespace adom {
namespace {

using testing::aligned_box;
using testing::deg;

Scene single(const Box& b) {
  Scene s;
  s.boxes.push_back(b);
  return s;
}

class Engine : public ::testing::TestWithParam<std::string> {
 protected:
  PhysicsParams params() const {
    PhysicsParams p;
    p.engine = GetParam();
    return p;
  }
  std::unique_ptr<Simulation> start(const Scene& s) const {
    auto sim = start_simulation(s, params());
    EXPECT_TRUE(sim) << sim.error();
    return std::move(sim).value();
  }
  Scene advanced(const Scene& s, double seconds) const {
    auto sim = start(s);
    sim->advance(seconds);
    return sim->scene();
  }
  // An engine with a fixed time step h integrates free fall with a first-order error of about
  // g h t / 2 (semi-implicit Euler); an adaptive one has no "timestep" parameter.
  double fixed_step() const {
    for (const ParamSpec& p : engine_registry().find(GetParam())->params)
      if (p.name == "timestep") return p.default_value;
    return 0.0;
  }
};

// An interval under half a fixed step still advances (by one step): a settle whose check interval
// is shorter than the engine's step (timestep 0.01 s, checks every 1 ms) once never advanced and
// never ended, wedging a core.
TEST_P(Engine, AnIntervalUnderHalfAStepStillAdvancesAndASettleOnItEnds) {
  PhysicsParams p = params();
  if (fixed_step() > 0) p.config["timestep"] = 0.01;
  const Scene box = single(aligned_box(1, {0.4, 0.3, 0.2}, 0, 0, 0.05));
  auto sim = start_simulation(box, p);
  ASSERT_TRUE(sim) << sim.error();
  (*sim)->advance(1e-3);
  EXPECT_GT((*sim)->time(), 0.0);
  EXPECT_LE((*sim)->time(), fixed_step() > 0 ? 0.01 + 1e-12 : 1e-3 + 1e-12);
  p.rest.check_interval = 1e-3;
  p.rest.max_time = 2.0;
  const SettleOutcome out = settle(box, p);
  EXPECT_TRUE(out.rest);  // dropped 5 cm, it lands and rests well within max_time
  EXPECT_LT(out.time, 2.0);
  // The rest it reports, checked apart from the engine: flat on the ground at half its height
  // (analytic, within the contact's few-mm sink at this coarse step), and in static balance.
  ASSERT_EQ(out.scene.boxes.size(), 1u);
  EXPECT_NEAR(out.scene.boxes[0].position.z(), 0.1, 5e-3);
  EXPECT_TRUE(static_equilibrium(out.scene).balanced());
}

TEST_P(Engine, BoxRestingOnTheGroundDriftsLessThanAMillimetreInFiveSeconds) {
  const Box b = aligned_box(1, {0.4, 0.3, 0.2}, 0.5, -0.2, 0.0);
  const Scene after = advanced(single(b), 5.0);
  EXPECT_LT((after.boxes[0].position - b.position).norm(), 1e-3);
}

TEST_P(Engine, LoneBoxOnTheGroundIsAtRestWithinHalfASecond) {
  const SettleOutcome out = settle(single(aligned_box(1, {0.4, 0.3, 0.2}, 0, 0, 0)), params());
  EXPECT_TRUE(out.rest);
  EXPECT_LE(out.time, 0.5);
}

TEST_P(Engine, ExactlyAlignedStackIsAtRestWithinHalfASecond) {
  Scene s;
  s.boxes.push_back(aligned_box(1, {0.4, 0.4, 0.2}, 0, 0, 0));
  s.boxes.push_back(aligned_box(2, {0.4, 0.4, 0.2}, 0, 0, 0.2));
  const SettleOutcome out = settle(s, params());
  EXPECT_TRUE(out.rest);
  EXPECT_LE(out.time, 0.5);
}

TEST_P(Engine, DroppedBoxComesToRestAtHalfItsHeight) {
  const double h = 0.2;
  Box b = aligned_box(1, {0.3, 0.3, h}, 0, 0, 0.5);  // bottom face 0.5 m up
  const SettleOutcome out = settle(single(b), params());
  ASSERT_TRUE(out.rest);
  EXPECT_NEAR(out.scene.boxes[0].position.z(), h / 2, 1e-3);
  // Free fall alone takes sqrt(2 * 0.5 / g) = 0.32 s.
  EXPECT_GT(out.time, 0.32);
}

// The phase report of a removal, against analytic settle times. A far box is removed from
// (a) a box dropped from 0.5 m: it falls sqrt(2 * 0.5 / g) = 0.319 s, and is at rest rest_hold
// (0.2 s) after it lands, plus at most 0.15 s while the compliant contact rings down and a
// check interval; (b) an exactly stacked pair: rest_hold, plus at most 0.05 s while the boxes
// sink into their contacts' compliance (simbody: 0.04 s), plus a check interval. The
// certificate then runs its certify_time, to a check interval.
TEST_P(Engine, PhaseReportOfARemovalHasTheAnalyticSettleTimes) {
  const RestCriteria c;
  const Box far = aligned_box(9, {0.2, 0.2, 0.2}, 3, 3, 0);
  Scene dropped = single(aligned_box(1, {0.3, 0.3, 0.2}, 0, 0, 0.5));
  dropped.boxes.push_back(far);
  Scene stack;
  stack.boxes.push_back(aligned_box(1, {0.4, 0.4, 0.2}, 0, 0, 0));
  stack.boxes.push_back(aligned_box(2, {0.4, 0.4, 0.2}, 0, 0, 0.2));
  stack.boxes.push_back(far);
  const double fall = std::sqrt(2 * 0.5 / kGravity);
  // The collapse is the fall (and any bounce); the settle after it, the rest criterion's hold.
  for (const auto& [scene, earliest, latest] :
       {std::tuple{dropped, fall - c.check_interval, fall + 0.15 + c.check_interval},
        std::tuple{stack, 0.0, 0.05 + c.check_interval}}) {
    const auto r = remove_box(scene, 9, params());
    ASSERT_TRUE(r) << r.error();
    ASSERT_TRUE(r->rest);
    ASSERT_EQ(r->phases.size(), 3u);
    EXPECT_EQ(r->phases[0].name, "collapse");
    EXPECT_GE(r->phases[0].time, earliest);
    EXPECT_LE(r->phases[0].time, latest);
    EXPECT_EQ(r->phases[1].name, "settle");
    EXPECT_NEAR(r->phases[1].time, c.rest_hold, c.check_interval + 1e-9);
    EXPECT_NEAR(r->phases[0].time + r->phases[1].time, r->settle_time, 1e-12);
    EXPECT_EQ(r->phases[2].name, "certify");
    EXPECT_NEAR(r->phases[2].time, c.certify_time, c.check_interval);
    for (const PhysicsPhase& p : r->phases) {
      EXPECT_GT(p.work, 0) << p.name;
      EXPECT_GT(p.seconds, 0.0) << p.name;
      EXPECT_EQ(p.engine, GetParam()) << p.name;
    }
  }
}

TEST_P(Engine, ThreeBoxStackStands) {
  Scene s;
  s.boxes.push_back(aligned_box(1, {0.5, 0.5, 0.2}, 0, 0, 0));
  s.boxes.push_back(aligned_box(2, {0.4, 0.4, 0.2}, 0.02, 0, 0.2));
  s.boxes.push_back(aligned_box(3, {0.3, 0.3, 0.2}, -0.02, 0.01, 0.4));
  const Scene after = advanced(s, 2.0);
  for (size_t i = 0; i < s.boxes.size(); ++i)
    EXPECT_LT((after.boxes[i].position - s.boxes[i].position).norm(), 1e-3) << "box " << i + 1;
}

using testing::Incline;
using testing::incline;

double slid(const Incline& inc, const Scene& after) {
  return (after.boxes[0].position - inc.scene.boxes[0].position).dot(inc.downhill);
}

TEST_P(Engine, BoxStaysPutOnA25DegreeInclineWithFriction06) {
  // Static friction holds: tan 25 = 0.47 < 0.6. True stiction, not slow creep.
  const Incline inc = incline(deg(25));
  auto sim = start(inc.scene);
  sim->advance(5.0);
  EXPECT_LT(std::abs(slid(inc, sim->scene())), 1e-4);
  EXPECT_TRUE(certify_rest(sim->scene(), params()).at_rest);
}

TEST_P(Engine, BoxSlidesOnA35DegreeInclineAtTheCoulombRate) {
  const double a = deg(35), t = 1.0;
  const Incline inc = incline(a);
  const double expected = 0.5 * kGravity * (std::sin(a) - 0.6 * std::cos(a)) * t * t;  // 0.40 m
  EXPECT_NEAR(slid(inc, advanced(inc.scene, t)), expected, 0.1 * expected);
}

// Coulomb's cone is round: the slope's direction must not matter. ODE's friction pyramid is not
// (it holds this box on a diagonal slope): a known deviation, pinned in ode_engine_test.cc.
TEST_P(Engine, BoxSlidesAtTheCoulombRateWhicheverWayTheSlopeFaces) {
  if (GetParam() == "ode") GTEST_SKIP() << "ODE's friction pyramid (docs/physics.md, \"ode\")";
  const double a = deg(35), t = 1.0;
  const double expected = 0.5 * kGravity * (std::sin(a) - 0.6 * std::cos(a)) * t * t;  // 0.40 m
  for (double azimuth : {deg(22.5), deg(45), deg(67.5), deg(135)}) {
    const Incline inc = incline(a, azimuth);
    EXPECT_NEAR(slid(inc, advanced(inc.scene, t)), expected, 0.1 * expected)
        << "slope facing " << azimuth * 180 / M_PI << " deg";
  }
}

TEST_P(Engine, AFrictionlessWallLetsTheBoxSlideAtGSinTheta) {
  const double a = deg(25), t = 0.8;
  Incline inc = incline(a);
  inc.scene.walls[0].friction = 0.0;
  const double expected = 0.5 * kGravity * std::sin(a) * t * t;  // 1.33 m
  EXPECT_NEAR(slid(inc, advanced(inc.scene, t)), expected, 0.05 * expected);
}

Scene overhang(double centroid_past_edge) {
  Scene s;
  s.boxes.push_back(aligned_box(1, {0.4, 0.4, 0.4}, 0, 0, 0));
  s.boxes.push_back(aligned_box(2, {0.4, 0.2, 0.1}, 0.2 + centroid_past_edge, 0, 0.4));
  return s;
}

TEST_P(Engine, BoxWhoseCentroidOverhangsItsSupportTipsAndIsNotCertifiedAtRest) {
  const Scene s = overhang(0.03);
  EXPECT_LT(advanced(s, 1.5).boxes[1].position.z(), 0.3);  // fell off the 0.4 m support
  const RestCertificate cert = certify_rest(s, params());
  EXPECT_FALSE(cert.at_rest);
  EXPECT_EQ(cert.drift.id, 2);
}

TEST_P(Engine, BoxWhoseCentroidIsOverItsSupportStaysAndIsCertifiedAtRest) {
  const Scene s = overhang(-0.03);
  const Scene after = advanced(s, 1.5);
  EXPECT_LT((after.boxes[1].position - s.boxes[1].position).norm(), 1e-3);
  EXPECT_LT(testing::angle_between(after.boxes[1].rotation().col(2), Eigen::Vector3d::UnitZ()),
            deg(0.5));
  EXPECT_TRUE(certify_rest(s, params()).at_rest);
}

TEST_P(Engine, EnergyDoesNotGrowAtRest) {
  Scene s;
  s.boxes.push_back(aligned_box(1, {0.5, 0.5, 0.2}, 0, 0, 0));
  s.boxes.push_back(aligned_box(2, {0.4, 0.4, 0.2}, 0.02, 0, 0.2));
  const SettleOutcome settled = settle(s, params());
  ASSERT_TRUE(settled.rest);
  auto sim = start(settled.scene);
  sim->advance(0.05);  // the contacts find their rest depth (engines differ in compliance)
  const double e0 = sim->energy();
  double highest = e0;
  for (int i = 0; i < 20; ++i) {
    sim->advance(0.1);
    highest = std::max(highest, sim->energy());
  }
  EXPECT_LE(highest, e0 + 1e-3) << "energy grew by " << highest - e0 << " J";
}

TEST_P(Engine, BoxesTouchingEdgeToEdgeAreNotThrownApart) {
  const Scene pair = testing::phantom_prone_pair();
  ASSERT_LT(max_penetration(pair), 1e-3);  // a touch, by adom's own contact geometry
  auto sim = start(pair);
  const double e0 = sim->energy();
  double fastest = 0.0, highest = e0;
  for (int i = 0; i < 10; ++i) {
    sim->advance(0.01);
    fastest = std::max(fastest, sim->max_speed());
    highest = std::max(highest, sim->energy());
  }
  EXPECT_LT(fastest, 2.0) << "m/s; free fall for 0.1 s gives 0.98";
  EXPECT_LE(highest, e0 + 1.0) << "J gained";
}

TEST_P(Engine, FallingBoxFollowsFreeFallAndConservesEnergy) {
  Box b = aligned_box(1, {0.3, 0.3, 0.2}, 0, 0, 1.0);
  b.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 1, 0).normalized()));
  auto sim = start(single(b));
  const double e0 = sim->energy(), t = 0.3;
  sim->advance(t);                                        // falls 0.44 m, still in the air
  const double step_error = kGravity * fixed_step() * t;  // m, see fixed_step()
  EXPECT_NEAR(sim->scene().boxes[0].position.z(), b.position.z() - 0.5 * kGravity * t * t,
              1e-4 + step_error);
  EXPECT_NEAR(sim->energy(), e0, 1e-3 * std::abs(e0) + b.mass() * kGravity * step_error);
}

TEST_P(Engine, InterpenetrationAtRestIsBelowAMillimetre) {
  Scene s;
  s.boxes.push_back(aligned_box(1, {0.5, 0.5, 0.3}, 0, 0, 0));
  s.boxes.push_back(aligned_box(2, {0.5, 0.3, 0.3}, 0.1, 0.05, 0.35));  // dropped 5 cm
  Box tilted = aligned_box(3, {0.4, 0.2, 0.2}, -0.1, 0.05, 0.9);
  tilted.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitX()));
  s.boxes.push_back(tilted);
  const SettleOutcome out = settle(s, params());
  ASSERT_TRUE(out.rest);
  EXPECT_LT(max_penetration(out.scene), 1e-3);
  EXPECT_TRUE(certify_rest(out.scene, params()).at_rest);
}

TEST_P(Engine, SettledStackTouchesAlongTheVerticalNormal) {
  Scene s;
  s.boxes.push_back(aligned_box(1, {0.5, 0.5, 0.2}, 0, 0, 0));
  s.boxes.push_back(aligned_box(2, {0.3, 0.3, 0.2}, 0.05, 0, 0.21));  // dropped 1 cm
  const SettleOutcome out = settle(s, params());
  ASSERT_TRUE(out.rest);
  const std::vector<BoxContacts> contacts = find_contacts(out.scene);
  ASSERT_EQ(contacts.size(), 2u);
  for (const BoxContacts& bc : contacts)
    for (const Contact& c : bc.contacts) {
      const Eigen::Vector3d down(0, 0, -1);
      const Eigen::Vector3d expected =
          bc.id == 2 || c.other == kGroundId ? down : Eigen::Vector3d(-down);
      EXPECT_LT(testing::angle_between(c.normal, expected), deg(1))
          << "box " << bc.id << " - " << c.other;
    }
}

TEST_P(Engine, EmptySceneSettlesAtOnce) {
  const SettleOutcome out = settle(Scene{}, params());
  EXPECT_TRUE(out.rest);
  EXPECT_TRUE(out.scene.boxes.empty());
}

TEST_P(Engine, UnknownAndOutOfRangeParametersAreNamed) {
  PhysicsParams p = params();
  p.config["colour"] = 1;
  EXPECT_NE(p.invalid_reason().find("colour"), std::string::npos);
  p = params();
  const ParamSpec& first = engine_registry().find(GetParam())->params.front();
  p.config[first.name] = first.max * 10 + 1;
  EXPECT_NE(p.invalid_reason().find(first.name), std::string::npos);
  EXPECT_EQ(params().invalid_reason(), "");
}

// The stop condition is polled per unit of engine work: one advance() of an hour of simulated
// time returns soon after it fires, and a settle and a certificate report themselves stopped.
TEST_P(Engine, AStopConditionEndsEvenOneLongAdvanceSoonAfterItFires) {
  const Scene falling = testing::support_and_lone_box();
  auto sim = start(falling);
  const auto t0 = std::chrono::steady_clock::now();
  sim->stop_when(StopCondition(t0 + std::chrono::milliseconds(50)));
  sim->advance(3600.0);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 2.0);
  EXPECT_TRUE(sim->stopped());
  EXPECT_LT(sim->time(), 3600.0);

  // Stopped after 20 polls, i.e. 20 units of work: the box, 10 m up, is still falling then.
  const Scene high = single(aligned_box(1, {0.4, 0.3, 0.2}, 0, 0, 10.0));
  const SettleOutcome out =
      settle(high, params(), {}, StopCondition({}, [n = 0]() mutable { return ++n > 20; }));
  EXPECT_TRUE(out.stopped);
  EXPECT_FALSE(out.rest);
  EXPECT_GT(out.scene.boxes[0].position.z(), 5.0);
  const RestCertificate cert =
      certify_rest(falling, params(), {}, StopCondition({}, [] { return true; }));
  EXPECT_TRUE(cert.stopped);
  EXPECT_FALSE(cert.at_rest);
}

// Polling changes nothing while the condition does not fire: the same trajectory to the bit.
TEST_P(Engine, AStopConditionThatNeverFiresChangesNoTrajectory) {
  Scene pile = testing::support_and_lone_box();
  pile.boxes[1].position.z() += 0.05;  // a drop, so that contacts come and go
  const Scene plain = advanced(pile, 0.5);
  auto sim = start(pile);
  sim->stop_when(StopCondition(std::chrono::steady_clock::now() + std::chrono::hours(1),
                               [] { return false; }));
  sim->advance(0.5);
  const Scene polled = sim->scene();
  for (size_t i = 0; i < pile.boxes.size(); ++i) {
    EXPECT_EQ(polled.boxes[i].position, plain.boxes[i].position) << i;
    EXPECT_EQ(polled.boxes[i].orientation.coeffs(), plain.boxes[i].orientation.coeffs()) << i;
  }
}

INSTANTIATE_TEST_SUITE_P(AllEngines, Engine, ::testing::ValuesIn(testing::engine_names()),
                         [](const auto& info) { return info.param; });

// Not engine-specific: the criteria and the parameter plumbing.

TEST(Physics, ACreepingBoxIsNotAtRest) {
  // Regularised Coulomb alone (no stiction springs) creeps down a 25 degree slope at about
  // slip_speed tan(25) / 0.6 = 7.8 mm/s, below rest_speed: the drift criterion must catch it.
  PhysicsParams p;
  p.engine = "simbody";
  p.config["tangential_stiffness"] = 0.0;
  p.rest.max_time = 2.0;
  const SettleOutcome out = settle(incline(deg(25)).scene, p);
  EXPECT_FALSE(out.rest);
  EXPECT_LT(out.max_speed, p.rest.rest_speed);
}

TEST(Physics, UnknownEngineAndBadRestCriteriaAreNamed) {
  PhysicsParams p;
  p.engine = "bullet";
  EXPECT_NE(p.invalid_reason().find("unknown physics engine 'bullet'"), std::string::npos);
  p = {};
  p.rest.max_time = -1;
  EXPECT_NE(p.invalid_reason().find("max_time"), std::string::npos);
  EXPECT_FALSE(set_physics_param(p, "engine", 1));
  ASSERT_TRUE(set_physics_param(p, "rest_hold", 0.5));
  EXPECT_EQ(p.rest.rest_hold, 0.5);
}

TEST(Physics, ParameterListHoldsEveryRestCriterionAndEngineKeyWithDefaults) {
  PhysicsParams p;
  p.engine = "mujoco";
  p.config["timestep"] = 1e-3;
  const auto list = physics_param_list(p);
  EXPECT_EQ(list.size(),
            rest_criteria_params().size() + engine_registry().find("mujoco")->params.size());
  auto value = [&](const std::string& key) {
    for (const auto& [k, v] : list)
      if (k == key) return v;
    return -1.0;
  };
  EXPECT_EQ(value("timestep"), 1e-3);
  EXPECT_EQ(value("max_time"), RestCriteria{}.max_time);
  EXPECT_EQ(value("noslip_iterations"), 20.0);
}

}  // namespace
}  // namespace adom
