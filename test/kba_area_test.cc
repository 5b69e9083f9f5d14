// SPDX-License-Identifier: Apache-2.0
// The spherical polygon of free directions against analytic areas and a Monte Carlo estimate.

#include <gtest/gtest.h>

#include "adom/random.h"
#include "selectors/spherical_polygon.h"
#include "test_utilities/scenes.h"

namespace adom {
namespace {

using Eigen::Vector3d;
using testing::kPi;
constexpr double kTol = 1e-9;

double area(std::vector<Vector3d> n) { return kba::free_directions(n).area; }

TEST(KbaArea, AnalyticCases) {
  const Vector3d floor(0, 0, -1);
  EXPECT_NEAR(area({}), 4 * kPi, kTol);
  EXPECT_NEAR(area({floor}), 2 * kPi, kTol);
  EXPECT_NEAR(area({floor, {1, 0, 0}}), kPi, kTol);
  EXPECT_NEAR(area({floor, {1, 0, 0}, {0, 1, 0}}), kPi / 2, kTol);
  EXPECT_NEAR(area({floor, {1, 0, 0}, {-1, 0, 0}}), 0.0, kTol);
  EXPECT_NEAR(area({floor, {std::sqrt(0.5), 0, -std::sqrt(0.5)}}), 3 * kPi / 2, kTol);
  EXPECT_NEAR(area({floor, {0, 0, 1}, {1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}}), 0.0, kTol);
  EXPECT_NEAR(area({floor, {0, 0, 1}}), 0.0, kTol);  // opposite normals: a great circle
}

TEST(KbaArea, LuneOfTwoNormalsAtAngleA) {
  for (double a : {0.1, 0.7, 1.5, 2.5, 3.0}) {
    const Vector3d n2(std::sin(a), 0, -std::cos(a));
    EXPECT_NEAR(area({{0, 0, -1}, n2}), 2 * (kPi - a), 1e-9) << "a = " << a;
  }
}

TEST(KbaArea, DuplicatesAndScaleDoNotMatter) {
  EXPECT_NEAR(area({{0, 0, -2}, {0, 0, -1}, {1, 0, 0}, {3, 0, 0}}), kPi, kTol);
}

TEST(KbaArea, RedundantNormalsInsideTheHullDoNotMatter) {
  const Vector3d inner = Vector3d(1, 1, -1).normalized();  // inside the octant's dual triangle
  EXPECT_NEAR(area({{0, 0, -1}, {1, 0, 0}, {0, 1, 0}, inner}), kPi / 2, kTol);
}

TEST(KbaArea, CentroidIsTheMeanFreeDirection) {
  const auto floor = kba::free_directions({{0, 0, -1}});
  ASSERT_TRUE(floor.centroid);
  EXPECT_LT((*floor.centroid - Vector3d(0, 0, 1)).norm(), 1e-12);
  const auto corner = kba::free_directions({{0, 0, -1}, {1, 0, 0}});
  ASSERT_TRUE(corner.centroid);
  EXPECT_LT((*corner.centroid - Vector3d(-1, 0, 1).normalized()).norm(), 1e-12);
  EXPECT_FALSE(kba::free_directions({{0, 0, -1}, {1, 0, 0}, {-1, 0, 0}}).centroid);
}

// Uniform directions from the deterministic Rng: a normal Gaussian is not needed, the 3-ball
// rejection gives uniform directions with +, * and sqrt only.
Vector3d random_direction(Rng& rng) {
  for (;;) {
    const Vector3d v(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
    const double n2 = v.squaredNorm();
    if (n2 <= 1.0 && n2 > 1e-6) return v / std::sqrt(n2);
  }
}

TEST(KbaArea, AgreesWithMonteCarloOnRandomNormalSets) {
  Rng rng(2013);
  constexpr int kSamples = 200000;
  std::vector<Vector3d> samples(kSamples);
  for (Vector3d& d : samples) d = random_direction(rng);
  int nonempty = 0;
  for (int set = 0; set < 40; ++set) {
    std::vector<Vector3d> normals;
    const int count = 2 + static_cast<int>(rng.uniform_int(0, 4));
    // Half the sets cluster around the floor normal, so that many have free directions.
    for (int i = 0; i < count; ++i) {
      Vector3d n = random_direction(rng);
      if (set % 2 == 0) n = (n + Vector3d(0, 0, -1.5)).normalized();
      normals.push_back(n);
    }
    int inside = 0;
    Vector3d mean = Vector3d::Zero();
    for (const Vector3d& d : samples) {
      bool free = true;
      for (const Vector3d& n : normals) free = free && d.dot(n) <= 0.0;
      if (free) ++inside, mean += d;
    }
    const auto exact = kba::free_directions(normals);
    EXPECT_NEAR(exact.area / (4 * kPi), static_cast<double>(inside) / kSamples, 1e-2)
        << "set " << set;
    if (exact.area > 0.5) {
      ++nonempty;
      ASSERT_TRUE(exact.centroid);
      EXPECT_LT(testing::angle_between(*exact.centroid, mean), testing::deg(2)) << "set " << set;
    }
  }
  EXPECT_GT(nonempty, 10);
}

}  // namespace
}  // namespace adom
