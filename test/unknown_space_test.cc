// SPDX-License-Identifier: Apache-2.0
// The unknown space of partial (shadows) and perceived (OctoMap) knowledge on hand-built scenes
// whose visibility is plain geometry: a box hidden behind another lies wholly in it, the seen
// ground is free, nothing below the ground or inside a known box is unknown.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "adom/observation.h"
#include "adom/render.h"
#include "observe/inside_boxes.h"
#include "test_utilities/scenes.h"

namespace adom {
namespace {

using testing::aligned_box;

Observation seen(const Scene& s, Knowledge k, const Eigen::Vector3d& eye) {
  ObserveOptions o;
  o.knowledge = k;
  o.viewpoint = eye;
  auto obs = observe(s, o);
  EXPECT_TRUE(obs) << obs.error();
  return *obs;
}

// Points spread through a box's inside, shrunk by `inset` from its faces.
std::vector<Eigen::Vector3d> inside(const Box& b, double inset) {
  std::vector<Eigen::Vector3d> out;
  const Eigen::Vector3d h = b.half_size() - Eigen::Vector3d::Constant(inset);
  for (int i = -2; i <= 2; ++i)
    for (int j = -2; j <= 2; ++j)
      for (int k = -2; k <= 2; ++k)
        out.push_back(b.position + b.rotation() * h.cwiseProduct(Eigen::Vector3d(i, j, k) / 2.0));
  return out;
}

class UnknownSpaceTest : public ::testing::TestWithParam<Knowledge> {};

TEST_P(UnknownSpaceTest, ABoxHiddenBehindAnotherLiesWhollyInIt) {
  const Scene s = testing::hidden_behind();  // 2 behind 1, from (5, 0, 1)
  const Observation obs = seen(s, GetParam(), testing::kHiddenBehindCamera);
  ASSERT_EQ(obs.boxes.size(), 1u);
  ASSERT_TRUE(obs.unknown);
  for (const Eigen::Vector3d& p : inside(s.boxes[1], 0.02))
    EXPECT_TRUE(obs.unknown->unknown(p)) << p.transpose();
  // The space right behind the seen box, which the hidden box fills, borders its back face
  // (all but the first of four sample layers, inside the box's known skin at 3 cm cells).
  const double slab = 0.4 * 0.4 * 0.1;
  EXPECT_GT(unknown_beside(*obs.unknown, obs.boxes[0].box, 1, 0.1), 0.7 * slab);
}

TEST_P(UnknownSpaceTest, TheSeenGroundAndFacesAreFreeAndNothingBelowIsUnknown) {
  Scene s;
  s.boxes.push_back(aligned_box(1, Eigen::Vector3d::Constant(0.4), 0, 0, 0));
  const Eigen::Vector3d eye(3, 0, 1.5);
  const Observation obs = seen(s, GetParam(), eye);
  ASSERT_TRUE(obs.unknown);
  const UnknownSpace& u = *obs.unknown;
  // Between the camera and the box, and beside it: seen (the ray meets the ground beyond).
  for (double x : {0.3, 0.4, 0.45})
    for (double y : {-0.3, 0.0, 0.3}) EXPECT_FALSE(u.unknown({x, y, 0.05})) << x << " " << y;
  for (const Eigen::Vector3d& p : inside(s.boxes[0], 0.01)) EXPECT_FALSE(u.unknown(p));
  EXPECT_FALSE(u.unknown({-0.3, 0, -0.05}));  // below the ground
  // The faces the camera sees (+x, top) have (nearly: rays are cast one per cell they end in,
  // and can miss a cell between them) nothing unknown beside them, the back (-x) does: the ray
  // over its top back edge falls 1.1 m in 3 m, so 10 cm behind it only the top 4 cm are seen.
  const Box& b = obs.boxes[0].box;
  const double slab = 0.4 * 0.4 * 0.1;
  EXPECT_LT(unknown_beside(u, b, 0, 0.1), 0.03 * slab);
  EXPECT_LT(unknown_beside(u, b, 4, 0.1), 0.03 * slab);
  EXPECT_GT(unknown_beside(u, b, 1, 0.1), 0.65 * slab);
  EXPECT_FALSE(obs.boxes[0].supported_by_hidden);  // it stands on the seen ground
  EXPECT_TRUE(obs.boxes[0].may_carry_hidden);      // something could lean on its back
  const std::vector<int>& faces = obs.boxes[0].hidden_faces;
  EXPECT_NE(std::find(faces.begin(), faces.end(), 1), faces.end());
  EXPECT_EQ(std::find(faces.begin(), faces.end(), 0), faces.end());
  EXPECT_EQ(std::find(faces.begin(), faces.end(), 4), faces.end());
  // Every unknown cell is in the region, above the ground, and reads unknown.
  const std::vector<Eigen::Vector3d> cells = u.cells();
  ASSERT_FALSE(cells.empty());
  for (const Eigen::Vector3d& c : cells) {
    EXPECT_GT(c.z(), 0.0);
    EXPECT_TRUE(u.region().contains(c));
  }
  EXPECT_NEAR(u.volume(), cells.size() * std::pow(u.resolution(), 3), 1e-12);
}

INSTANTIATE_TEST_SUITE_P(PartialAndPerceived, UnknownSpaceTest,
                         ::testing::Values(Knowledge::kPartial, Knowledge::kPerceived),
                         [](const auto& i) { return std::string(to_string(i.param)); });

// Two views of hidden_behind, front and back: each box appears once, the one only the second
// view sees appears, and the second view sees what the first could not.
TEST_P(UnknownSpaceTest, ViewsFuseIntoOneObservation) {
  const Scene s = testing::hidden_behind();
  const Eigen::Vector3d back(-5, 0, 1);
  const Observation one = seen(s, GetParam(), testing::kHiddenBehindCamera);
  ObserveOptions o;
  o.knowledge = GetParam();
  o.viewpoint = testing::kHiddenBehindCamera;
  o.more_viewpoints = {back};
  const Observation both = *observe(s, o);
  ASSERT_EQ(both.boxes.size(), 2u);
  EXPECT_EQ(both.boxes[0].box.id, 1);
  EXPECT_EQ(both.boxes[1].box.id, 2);
  ASSERT_EQ(both.more_viewpoints.size(), 1u);
  EXPECT_EQ(both.more_viewpoints[0], back);
  // Box 1, seen from both sides, has one pose: the one of a view that saw it.
  o.viewpoint = back;
  o.more_viewpoints.clear();
  const Observation from_back = *observe(s, o);
  const Box& fused = both.boxes[0].box;
  const bool as_front = fused.position == one.find(1)->box.position;
  const bool as_back = from_back.find(1) && fused.position == from_back.find(1)->box.position;
  EXPECT_TRUE(as_front || as_back);
  ASSERT_TRUE(both.unknown && one.unknown);
  // The back of box 1, unknown from the front, is seen from behind (box 2 fills a quarter).
  EXPECT_LT(unknown_beside(*both.unknown, both.boxes[0].box, 1, 0.1),
            0.5 * unknown_beside(*one.unknown, one.boxes[0].box, 1, 0.1));
}

// The unknown space of `truth` seen from `eye` by a sensor that recognised only `known`, built as
// the observers build it: partial knowledge's shadows of an exact depth image, perceived
// knowledge's OctoMap of the same frame.
std::shared_ptr<const UnknownSpace> space_of(const Scene& truth, const std::vector<Box>& known,
                                             Knowledge k, const Eigen::Vector3d& eye) {
  const UnknownOptions options;
  const double cell =
      k == Knowledge::kPartial ? kDefaultShadowResolution : kDefaultOccupancyResolution;
  const CameraModel camera = *covering_camera(eye, unknown_region(known, options), cell);
  RenderOptions render;
  render.max_range = INFINITY;
  static Frame frame;  // occupancy_space reads it while it is built
  frame = render_frame(truth, camera, nullptr, render);
  return k == Knowledge::kPartial ? shadow_space(frame, camera, known, options)
                                  : occupancy_space({View{&frame, camera}}, known, options);
}

// How far `p` lies from the surface of `b`.
double from_surface(const Box& b, const Eigen::Vector3d& p) {
  const Eigen::Vector3d d =
      (b.rotation().transpose() * (p - b.position)).cwiseAbs() - b.half_size();
  return d.maxCoeff() > 0 ? d.cwiseMax(0.0).norm() : -d.maxCoeff();
}

// Box 2 (not recognised) on box 1's top, beside its +y face on the ground, or 0.15 m from it: what
// the camera saw of box 2 lies on box 2 alone (exactly for shadows; within half a cell diagonal
// for the OctoMap's cell centres), and box 1's faces it touches are exactly those it rests or
// leans on; only a touched upper face raises box 1's occlusion risk to 2.
TEST_P(UnknownSpaceTest, ASurfaceItDidNotRecogniseTouchesTheFacesItRestsOn) {
  const Box one = aligned_box(1, Eigen::Vector3d::Constant(0.4), 0, 0, 0);
  struct Case {
    Box two;
    std::vector<int> touched;
  };
  const std::vector<Case> cases{{aligned_box(2, {0.3, 0.3, 0.2}, 0, 0, 0.4), {4}},
                                {aligned_box(2, {0.3, 0.3, 0.2}, 0, 0.35, 0), {2}},
                                {aligned_box(2, {0.3, 0.3, 0.2}, 0, 0.5, 0), {}}};
  const double tolerance =
      GetParam() == Knowledge::kPartial ? 1e-3 : 0.5 * std::sqrt(3.0) * kDefaultOccupancyResolution;
  for (const Case& c : cases) {
    Scene truth;
    truth.boxes = {one, c.two};
    Observation obs;
    obs.knowledge = GetParam();
    obs.boxes.push_back({one});
    infer_contacts(obs, kDefaultContactTolerance);
    obs.unknown = space_of(truth, {one}, GetParam(), {3, 1, 1.5});
    const std::vector<Eigen::Vector3d>& surface = obs.unknown->unrecognised_surface();
    ASSERT_GT(surface.size(), 10u) << c.two.position.transpose();
    for (const Eigen::Vector3d& p : surface) {
      EXPECT_LT(std::abs(from_surface(c.two, p)), tolerance) << p.transpose();
      EXPECT_GT(from_surface(one, p), 0.25 * obs.unknown->resolution()) << p.transpose();
    }
    infer_hidden(obs, HiddenOptions{});
    EXPECT_EQ(obs.boxes[0].touched_faces, c.touched) << c.two.position.transpose();
    EXPECT_EQ(occlusion_risk(obs.boxes[0]) == 2, c.touched == std::vector<int>{4});
  }
}

// inside_any rejects points outside a sphere around each grown box before it rotates them into
// the box's frame: a shortcut that must give the plain test's verdict everywhere, near the
// corners (where the sphere is tightest) included.
TEST(UnknownSpace, InsideAnyAgreesWithThePlainBoxTest) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  Box b;
  b.size = {0.5, 0.2, 0.9};
  b.position = {0.3, -0.1, 0.45};
  b.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()));
  int inside = 0;
  for (double inflate : {-0.05, 0.0, 0.01, 0.1})
    for (int i = 0; i < 20000; ++i) {
      const Eigen::Vector3d local(unit(rng), unit(rng), unit(rng));
      const Eigen::Vector3d p =
          b.position +
          b.rotation() *
              (b.half_size() + Eigen::Vector3d::Constant(inflate + 0.02)).cwiseProduct(local);
      const Eigen::Vector3d q = b.rotation().transpose() * (p - b.position);
      const bool plain = (q.cwiseAbs() - b.half_size()).maxCoeff() < inflate;
      EXPECT_EQ(inside_any({b}, p, inflate), plain) << p.transpose() << " " << inflate;
      inside += plain;
    }
  EXPECT_GT(inside, 40000);  // both verdicts were asked for
}

TEST(UnknownSpace, FullKnowledgeHasNone) {
  const Observation obs = *observe(testing::hidden_behind(), {});
  EXPECT_FALSE(obs.unknown);
  for (const ObservedBox& b : obs.boxes) EXPECT_FALSE(b.may_carry_hidden || b.supported_by_hidden);
}

TEST(UnknownSpace, RefusesResolutionsOutsideItsRange) {
  for (double r : {0.0, -0.02, 1e-4, 0.5}) {
    ObserveOptions o;
    o.knowledge = Knowledge::kPartial;
    o.unknown.resolution = r;
    auto obs = observe(testing::hidden_behind(), o);
    ASSERT_FALSE(obs) << r;
    EXPECT_NE(obs.error().find("resolution"), std::string::npos) << obs.error();
  }
}

}  // namespace
}  // namespace adom
