// SPDX-License-Identifier: Apache-2.0
#include "adom/contacts.h"

#include <gtest/gtest.h>

#include "test_utilities/scenes.h"

namespace adom {
namespace {

using testing::aligned_box;
using testing::angle_between;
using testing::deg;

const Contact* contact_with(const std::vector<BoxContacts>& all, int id, int other) {
  for (const BoxContacts& bc : all) {
    if (bc.id != id) continue;
    for (const Contact& c : bc.contacts)
      if (c.other == other) return &c;
  }
  return nullptr;
}

size_t contact_count(const std::vector<BoxContacts>& all, int id) {
  for (const BoxContacts& bc : all)
    if (bc.id == id) return bc.contacts.size();
  return 0;
}

TEST(Contacts, BoxOnGroundHasOneDownwardPatchWithFourCorners) {
  Scene s;
  s.boxes.push_back(aligned_box(7, {0.4, 0.3, 0.2}, 1.0, 2.0, 0.0));
  const auto all = find_contacts(s);
  ASSERT_EQ(contact_count(all, 7), 1u);
  const Contact* c = contact_with(all, 7, kGroundId);
  ASSERT_NE(c, nullptr);
  EXPECT_LT(angle_between(c->normal, {0, 0, -1}), deg(1));
  EXPECT_EQ(c->points.size(), 4u);
  EXPECT_NEAR(c->point.x(), 1.0, 1e-9);
  EXPECT_NEAR(c->point.y(), 2.0, 1e-9);
  EXPECT_NEAR(c->point.z(), 0.0, 1e-9);
}

TEST(Contacts, BoxOnBoxNormalsPointFromEachBoxToTheOther) {
  Scene s;
  s.boxes.push_back(aligned_box(1, {0.5, 0.5, 0.2}, 0, 0, 0));
  s.boxes.push_back(aligned_box(2, {0.3, 0.3, 0.2}, 0.05, 0, 0.2));
  const auto all = find_contacts(s);
  ASSERT_EQ(contact_count(all, 1), 2u);
  ASSERT_EQ(contact_count(all, 2), 1u);
  const Contact* up = contact_with(all, 1, 2);
  const Contact* down = contact_with(all, 2, 1);
  ASSERT_TRUE(up && down);
  EXPECT_LT(angle_between(up->normal, {0, 0, 1}), deg(1));
  EXPECT_LT(angle_between(down->normal, {0, 0, -1}), deg(1));
  EXPECT_NEAR(up->point.z(), 0.2, 1e-4);
  EXPECT_NEAR(up->point.x(), 0.05, 1e-4);  // the patch is the upper box's footprint
  EXPECT_GE(up->points.size(), 4u);
}

TEST(Contacts, BoxAgainstAWallGetsAHorizontalNormal) {
  Scene s;
  s.boxes.push_back(aligned_box(1, {0.1, 1.0, 1.0}, 0.55, 0, 0));  // a wall, face at x = 0.5
  s.boxes.push_back(aligned_box(2, {0.4, 0.4, 0.4}, 0.3, 0, 0));   // face at x = 0.5
  const auto all = find_contacts(s);
  const Contact* c = contact_with(all, 2, 1);
  ASSERT_NE(c, nullptr);
  EXPECT_LT(angle_between(c->normal, {1, 0, 0}), deg(1));
  EXPECT_NEAR(c->point.x(), 0.5, 1e-3);
  EXPECT_NE(contact_with(all, 2, kGroundId), nullptr);
}

TEST(Contacts, TiltedPlankRestingOnAnEdgeTakesThePlankFaceNormal) {
  const auto p = testing::leaning_plank(deg(30));
  const auto all = find_contacts(p.scene);
  const Contact* on_support = contact_with(all, 2, 1);
  const Contact* support_side = contact_with(all, 1, 2);
  const Contact* foot = contact_with(all, 2, kGroundId);
  ASSERT_TRUE(on_support && support_side && foot);
  EXPECT_LT(angle_between(on_support->normal, -p.plank_up), deg(1));
  EXPECT_LT(angle_between(support_side->normal, p.plank_up), deg(1));
  EXPECT_LT(angle_between(foot->normal, {0, 0, -1}), deg(1));
  EXPECT_NEAR(on_support->point.x(), -0.2, 2e-3);  // on the support's top edge
  EXPECT_NEAR(on_support->point.z(), 0.4, 2e-3);
}

TEST(Contacts, GapsWithinToleranceTouchAndWiderGapsDoNot) {
  Scene s;
  s.boxes.push_back(aligned_box(1, {0.3, 0.3, 0.3}, 0, 0, 0.0005));
  EXPECT_EQ(contact_count(find_contacts(s, 1e-3), 1), 1u);
  EXPECT_EQ(contact_count(find_contacts(s, 2e-4), 1), 0u);
  EXPECT_NEAR(contact_with(find_contacts(s, 1e-3), 1, 0)->depth, -0.0005, 1e-9);
}

TEST(Contacts, SeparatedBoxesHaveNoContact) {
  Scene s;
  s.boxes.push_back(aligned_box(1, {0.3, 0.3, 0.3}, 0, 0, 0));
  s.boxes.push_back(aligned_box(2, {0.3, 0.3, 0.3}, 0.31, 0, 0));
  EXPECT_EQ(contact_with(find_contacts(s), 1, 2), nullptr);
  EXPECT_EQ(max_penetration(s), 0.0);
}

}  // namespace
}  // namespace adom
