// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <set>

#include "adom/observation.h"
#include "test_utilities/scenes.h"

namespace adom {
namespace {

using testing::aligned_box;

TEST(Observe, FullKnowledgeSeesEveryBoxAndContact) {
  const Scene s = testing::hidden_behind();
  const auto obs = observe(s, {});
  ASSERT_TRUE(obs) << obs.error();
  ASSERT_EQ(obs->boxes.size(), 2u);
  EXPECT_EQ(obs->boxes[0].contacts.size(), 2u);  // ground and box 2
}

TEST(Observe, BoxHiddenBehindAnotherIsNotObservable) {
  const Scene s = testing::hidden_behind();
  EXPECT_EQ(visible_vertices(s, 1, testing::kHiddenBehindCamera), 0);
  EXPECT_GE(visible_vertices(s, 0, testing::kHiddenBehindCamera), 5);
  ObserveOptions opt;
  opt.knowledge = Knowledge::kPartial;
  opt.viewpoint = testing::kHiddenBehindCamera;
  const auto obs = observe(s, opt);
  ASSERT_TRUE(obs) << obs.error();
  ASSERT_EQ(obs->boxes.size(), 1u);
  EXPECT_EQ(obs->boxes[0].box.id, 1);
  // The contact with the hidden box is unknown; the ground contact is kept.
  ASSERT_EQ(obs->boxes[0].contacts.size(), 1u);
  EXPECT_EQ(obs->boxes[0].contacts[0].other, kGroundId);
}

TEST(Observe, HiddenContactsKnownKeepsTheContactWithTheHiddenBox) {
  ObserveOptions opt;
  opt.knowledge = Knowledge::kPartial;
  opt.viewpoint = testing::kHiddenBehindCamera;
  opt.hidden_contacts_known = true;
  const auto obs = observe(testing::hidden_behind(), opt);
  ASSERT_TRUE(obs) << obs.error();
  ASSERT_EQ(obs->boxes.size(), 1u);  // box 2 stays hidden; only what box 1 touches is known
  std::set<int> others;
  for (const Contact& c : obs->boxes[0].contacts) others.insert(c.other);
  EXPECT_EQ(others, (std::set<int>{kGroundId, 2}));
}

TEST(Observe, ABoxSeesOnlyItsNearSideVertices) {
  Scene s;
  s.boxes.push_back(aligned_box(1, {0.4, 0.4, 0.4}, 0, 0, 0));
  // Level with the middle of the +x face: the 4 vertices of that face only.
  EXPECT_EQ(visible_vertices(s, 0, {5, 0, 0.2}), 4);
  // From above a corner: 7 of 8 (all but the far bottom one).
  EXPECT_EQ(visible_vertices(s, 0, {5, 5, 5}), 7);
}

TEST(Observe, DefaultViewpointLooksFromTheSideAndAbove) {
  const Scene s = testing::hidden_behind();
  const Eigen::Vector3d eye = default_viewpoint(s);
  const Eigen::Vector3d centre = s.bounds().center();
  EXPECT_GT(eye.x() - centre.x(), 1.0);
  EXPECT_GT(eye.z(), centre.z());
  EXPECT_NEAR((eye - centre).normalized().z(), 0.5, 1e-9);  // 30 deg above the horizon
}

TEST(Observe, BadViewpointsAreRefused) {
  ObserveOptions opt;
  opt.knowledge = Knowledge::kPartial;
  opt.viewpoint = Eigen::Vector3d(1, 1, -1);
  EXPECT_FALSE(observe(testing::hidden_behind(), opt));
  opt.viewpoint = Eigen::Vector3d(0, 0, 0.2);  // inside box 1
  const auto inside = observe(testing::hidden_behind(), opt);
  ASSERT_FALSE(inside);
  EXPECT_NE(inside.error().find("inside box 1"), std::string::npos);
  opt.viewpoint = Eigen::Vector3d(NAN, 0, 1);
  EXPECT_FALSE(observe(testing::hidden_behind(), opt));
}

TEST(Observe, KnowledgeNamesParse) {
  EXPECT_EQ(*knowledge_from_string("partial"), Knowledge::kPartial);
  EXPECT_FALSE(knowledge_from_string("psychic"));
}

}  // namespace
}  // namespace adom
