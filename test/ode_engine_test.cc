// SPDX-License-Identifier: Apache-2.0
// What the conformance suite cannot see of the ode engine: its two steppers agree with each other
// and with statics, its process-wide state (quickstep's random generator, the threading
// implementation) does not leak between simulations running in parallel, and where its
// friction pyramid departs from Coulomb's cone.

#include <dlfcn.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <thread>
#include <vector>

#include "adom/generator.h"
#include "adom/physics.h"
#include "adom/statics.h"
#include "physics/ode_random.h"
#include "test_utilities/scenes.h"

// ODE's generator API (ode/misc.h), declared here so the test needs no ODE compile flags.
extern "C" {
unsigned long dRand();
unsigned long dRandGetSeed();
void dRandSetSeed(unsigned long);
int dRandInt(int);
}

namespace adom {
namespace {

PhysicsParams ode(int stepper) {
  PhysicsParams p;
  p.engine = "ode";
  p.config["stepper"] = stepper;
  return p;
}

// Three boxes dropped onto each other: contacts come and go for the whole half second.
Scene tumbling() {
  Scene s = testing::support_and_lone_box();
  for (Box& b : s.boxes) b.position.z() += 0.05 * b.id;
  s.boxes[1].orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()));
  return s;
}

Scene simulated(const Scene& s, const PhysicsParams& p, double seconds) {
  auto sim = std::move(start_simulation(s, p)).value();
  sim->advance(seconds);
  return sim->scene();
}

void expect_same(const Scene& a, const Scene& b) {
  for (size_t i = 0; i < a.boxes.size(); ++i) {
    EXPECT_EQ(a.boxes[i].position, b.boxes[i].position) << "box " << a.boxes[i].id;
    EXPECT_EQ(a.boxes[i].orientation.coeffs(), b.boxes[i].orientation.coeffs());
  }
}

// Quickstep draws from ODE's one global generator: a simulation must give the same trajectory
// alone and while others step in other threads, in either stepper.
TEST(OdeEngine, ParallelSimulationsGiveTheTrajectoryOfASerialOne) {
  for (int stepper : {0, 1}) {
    const Scene alone = simulated(tumbling(), ode(stepper), 0.5);
    Scene first, second;
    std::thread a([&] { first = simulated(tumbling(), ode(stepper), 0.5); });
    std::thread b([&] { second = simulated(tumbling(), ode(stepper), 0.5); });
    a.join();
    b.join();
    SCOPED_TRACE("stepper " + std::to_string(stepper));
    expect_same(first, alone);
    expect_same(second, alone);
  }
}

// adom's dRand is ODE's own generator with a state per thread, and libode's draws reach it: two
// threads drawing through libode's dRandInt at once each get the sequence of one thread alone,
// and libode's process-wide state is never touched.
TEST(OdeRandom, IsOdesGeneratorWithOneStatePerThread) {
  ASSERT_TRUE(ode_random::per_thread());
  // libode's own dRand, looked up in the library rather than through the program's symbols.
  void* lib = dlopen("libode.so.8", RTLD_NOW | RTLD_NOLOAD);
  ASSERT_NE(lib, nullptr) << dlerror();
  const auto odes = reinterpret_cast<unsigned long (*)()>(dlsym(lib, "dRand"));
  ASSERT_NE(odes, nullptr);
  ASSERT_NE(odes, &dRand);
  dRandSetSeed(12345);
  ode_random::thread_state() = 12345;
  for (int i = 0; i < 10000; ++i) ASSERT_EQ(dRand(), odes()) << "draw " << i;
  dlclose(lib);

  const unsigned long global = dRandGetSeed();
  const auto draws = [] {
    ode_random::thread_state() = 7;
    std::vector<int> v;
    for (int i = 0; i < 200000; ++i) v.push_back(dRandInt(97));
    return v;
  };
  const std::vector<int> alone = draws();
  std::vector<int> first, second;
  std::thread a([&] { first = draws(); });
  std::thread b([&] { second = draws(); });
  a.join();
  b.join();
  EXPECT_EQ(first, alone);
  EXPECT_EQ(second, alone);
  EXPECT_EQ(dRandGetSeed(), global);
}

// A pile either stepper certifies at rest is balanced by contact forces inside the friction
// cones (the statics LP, independent of the engine). Quickstep needs its 200 iterations for this:
// at Gazebo's 50, seeds 77 and 79 of 8 boxes came to "rest" out of balance (docs/physics.md).
TEST(OdeEngine, APileEitherStepperCertifiesIsStaticallyBalanced) {
  for (int stepper : {0, 1}) {
    PileSpec spec;
    spec.objects = 10;
    spec.seed = 2013;
    const auto g = generate_pile(spec, ode(stepper));
    ASSERT_TRUE(g) << g.error();
    EXPECT_TRUE(g->certificate.at_rest) << "stepper " << stepper;
    const StaticEquilibrium statics = static_equilibrium(g->pile);
    EXPECT_LT(std::max(statics.force_residual, statics.torque_residual), 1e-6)
        << "stepper " << stepper;
  }
}

// Both steppers model the same physics: a box sliding down a 35 degree incline covers the
// Coulomb distance in either (the conformance suite checks the default stepper only).
TEST(OdeEngine, QuickstepAndWorldStepSlideAlike) {
  const testing::Incline inc = testing::incline(testing::deg(35));
  const double world =
      (simulated(inc.scene, ode(0), 1.0).boxes[0].position - inc.scene.boxes[0].position)
          .dot(inc.downhill);
  const double quick =
      (simulated(inc.scene, ode(1), 1.0).boxes[0].position - inc.scene.boxes[0].position)
          .dot(inc.downhill);
  EXPECT_NEAR(quick, world, 0.01 * world);
}

// The deviation the conformance suite's round-cone test skips for ode, pinned so that it is
// noticed when it goes (docs/physics.md, "ode"): ODE bounds each of its two friction axes by
// mu N, so a slope of tan 35 deg = 1.17 mu facing 45 deg between the axes holds the box
// (the pyramid allows up to sqrt(2) mu N there), while one facing along an axis lets it slide.
// Gazebo, where the paper ran, uses the same pyramid.
TEST(OdeEngine, ItsPyramidHoldsABoxOnADiagonalSlopeThatCoulombsConeLetsSlide) {
  const auto slid = [](double azimuth) {
    const testing::Incline inc = testing::incline(testing::deg(35), testing::deg(azimuth));
    return (simulated(inc.scene, ode(1), 1.0).boxes[0].position - inc.scene.boxes[0].position)
        .dot(inc.downhill);
  };
  EXPECT_GT(slid(0), 0.35);             // m: Coulomb's 0.40
  EXPECT_LT(std::abs(slid(45)), 1e-3);  // held
}

}  // namespace
}  // namespace adom
