// Analytic checks of the physics model: rest, free fall, stacking, friction on an incline,
// tipping, energy and interpenetration.

#include <gtest/gtest.h>

#include <cmath>

#include "adom/contacts.h"
#include "adom/physics.h"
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

Scene advanced(const Scene& s, double seconds) {
  Simulation sim(s, PhysicsParams{});
  sim.advance(seconds);
  return sim.scene();
}

TEST(Physics, BoxRestingOnTheGroundDriftsLessThanAMillimetreInFiveSeconds) {
  const Box b = aligned_box(1, {0.4, 0.3, 0.2}, 0.5, -0.2, 0.0);
  const Scene after = advanced(single(b), 5.0);
  EXPECT_LT((after.boxes[0].position - b.position).norm(), 1e-3);
}

TEST(Physics, DroppedBoxComesToRestAtHalfItsHeight) {
  const double h = 0.2;
  Box b = aligned_box(1, {0.3, 0.3, h}, 0, 0, 0.5);  // bottom face 0.5 m up
  const SettleOutcome out = settle(single(b), PhysicsParams{});
  ASSERT_TRUE(out.rest);
  EXPECT_NEAR(out.scene.boxes[0].position.z(), h / 2, 1e-3);
  // Free fall alone takes sqrt(2 * 0.5 / g) = 0.32 s.
  EXPECT_GT(out.time, 0.32);
}

TEST(Physics, ThreeBoxStackStands) {
  Scene s;
  s.boxes.push_back(aligned_box(1, {0.5, 0.5, 0.2}, 0, 0, 0));
  s.boxes.push_back(aligned_box(2, {0.4, 0.4, 0.2}, 0.02, 0, 0.2));
  s.boxes.push_back(aligned_box(3, {0.3, 0.3, 0.2}, -0.02, 0.01, 0.4));
  const Scene after = advanced(s, 2.0);
  for (size_t i = 0; i < s.boxes.size(); ++i)
    EXPECT_LT((after.boxes[i].position - s.boxes[i].position).norm(), 1e-3) << "box " << i + 1;
}

// A box on a fixed incline through the origin, 2 m up the slope, its bottom face on the plane.
struct Incline {
  Scene scene;
  Eigen::Vector3d downhill;
};

Incline incline(double angle) {
  const Eigen::Vector3d up(-std::sin(angle), 0, std::cos(angle));
  const Eigen::Vector3d along(std::cos(angle), 0, std::sin(angle));
  Incline inc{{}, -along};
  inc.scene.walls.push_back(Plane{up, 0.0});
  Box b;
  b.id = 1;
  b.size = {0.3, 0.3, 0.2};
  b.orientation = testing::about_y(-angle);
  b.position = 2.0 * along + 0.1 * up;
  inc.scene.boxes.push_back(b);
  return inc;
}

TEST(Physics, BoxHoldsOnA25DegreeInclineWithFriction06) {
  const Incline inc = incline(deg(25));
  const Scene after = advanced(inc.scene, 1.5);
  const double slid = (after.boxes[0].position - inc.scene.boxes[0].position).dot(inc.downhill);
  // Regularised friction creeps at about slip_speed * tan(25)/0.6 = 0.8 mm/s (docs/physics.md).
  EXPECT_LT(slid, 3e-3);
}

TEST(Physics, BoxSlidesOnA35DegreeInclineAtTheCoulombRate) {
  const double a = deg(35), t = 1.0;
  const Incline inc = incline(a);
  const Scene after = advanced(inc.scene, t);
  const double slid = (after.boxes[0].position - inc.scene.boxes[0].position).dot(inc.downhill);
  const double expected = 0.5 * kGravity * (std::sin(a) - 0.6 * std::cos(a)) * t * t;  // 0.40 m
  EXPECT_NEAR(slid, expected, 0.1 * expected);
}

TEST(Physics, AFrictionlessWallLetsTheBoxSlideAtGSinTheta) {
  const double a = deg(25), t = 0.8;
  Incline inc = incline(a);
  inc.scene.walls[0].friction = 0.0;
  const Scene after = advanced(inc.scene, t);
  const double slid = (after.boxes[0].position - inc.scene.boxes[0].position).dot(inc.downhill);
  const double expected = 0.5 * kGravity * std::sin(a) * t * t;  // 1.33 m
  EXPECT_NEAR(slid, expected, 0.05 * expected);
}

Scene overhang(double centroid_past_edge) {
  Scene s;
  s.boxes.push_back(aligned_box(1, {0.4, 0.4, 0.4}, 0, 0, 0));
  s.boxes.push_back(aligned_box(2, {0.4, 0.2, 0.1}, 0.2 + centroid_past_edge, 0, 0.4));
  return s;
}

TEST(Physics, BoxWhoseCentroidOverhangsItsSupportTips) {
  const Scene s = overhang(0.03);
  const Scene after = advanced(s, 1.5);
  EXPECT_LT(after.boxes[1].position.z(), 0.3);  // fell off the 0.4 m support
}

TEST(Physics, BoxWhoseCentroidIsOverItsSupportStays) {
  const Scene s = overhang(-0.03);
  const Scene after = advanced(s, 1.5);
  EXPECT_LT((after.boxes[1].position - s.boxes[1].position).norm(), 1e-3);
  EXPECT_LT(testing::angle_between(after.boxes[1].rotation().col(2), Eigen::Vector3d::UnitZ()), deg(0.5));
}

TEST(Physics, EnergyDoesNotGrowAtRest) {
  Scene s;
  s.boxes.push_back(aligned_box(1, {0.5, 0.5, 0.2}, 0, 0, 0));
  s.boxes.push_back(aligned_box(2, {0.4, 0.4, 0.2}, 0.02, 0, 0.2));
  const SettleOutcome settled = settle(s, PhysicsParams{});
  ASSERT_TRUE(settled.rest);
  Simulation sim(settled.scene, PhysicsParams{});
  const double e0 = sim.energy();
  double highest = e0;
  for (int i = 0; i < 20; ++i) {
    sim.advance(0.1);
    highest = std::max(highest, sim.energy());
  }
  EXPECT_LE(highest, e0 + 1e-3) << "energy grew by " << highest - e0 << " J";
}

TEST(Physics, FallingBoxLosesNoMoreEnergyThanContactCanTake) {
  // Before touching down, only gravity acts: energy is conserved to integrator accuracy.
  Box b = aligned_box(1, {0.3, 0.3, 0.2}, 0, 0, 1.0);
  b.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 1, 0).normalized()));
  Simulation sim(single(b), PhysicsParams{});
  const double e0 = sim.energy();
  sim.advance(0.3);  // falls 0.44 m, still in the air
  EXPECT_NEAR(sim.energy(), e0, 1e-3 * std::abs(e0));
  EXPECT_NEAR(sim.scene().boxes[0].position.z(), b.position.z() - 0.5 * kGravity * 0.09, 1e-4);
}

TEST(Physics, InterpenetrationAtRestIsBelowAMillimetre) {
  Scene s;
  s.boxes.push_back(aligned_box(1, {0.5, 0.5, 0.3}, 0, 0, 0));
  s.boxes.push_back(aligned_box(2, {0.5, 0.3, 0.3}, 0.1, 0.05, 0.35));  // dropped 5 cm
  Box tilted = aligned_box(3, {0.4, 0.2, 0.2}, -0.1, 0.05, 0.9);
  tilted.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitX()));
  s.boxes.push_back(tilted);
  const SettleOutcome out = settle(s, PhysicsParams{});
  ASSERT_TRUE(out.rest);
  EXPECT_LT(max_penetration(out.scene), 1e-3);
}

TEST(Physics, EmptySceneSettlesAtOnce) {
  const SettleOutcome out = settle(Scene{}, PhysicsParams{});
  EXPECT_TRUE(out.rest);
  EXPECT_TRUE(out.scene.boxes.empty());
}

TEST(Physics, BadParametersAreNamed) {
  PhysicsParams p;
  p.integrator = "leapfrog";
  EXPECT_NE(p.invalid_reason().find("integrator"), std::string::npos);
  p = {};
  p.max_time = -1;
  EXPECT_NE(p.invalid_reason().find("max_time"), std::string::npos);
  EXPECT_EQ(PhysicsParams{}.invalid_reason(), "");
}

}  // namespace
}  // namespace adom
