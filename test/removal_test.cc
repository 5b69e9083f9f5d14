// SPDX-License-Identifier: Apache-2.0
#include "adom/removal.h"

#include <gtest/gtest.h>

#include "test_utilities/scenes.h"

namespace adom {
namespace {

using testing::support_and_lone_box;

TEST(Removal, RemovingABoxThatSupportsNothingBarelyDisturbs) {
  const auto r = remove_box(support_and_lone_box(), 3, PhysicsParams{});
  ASSERT_TRUE(r) << r.error();
  EXPECT_TRUE(r->rest) << "drift " << r->certificate.drift.distance << " of box "
                       << r->certificate.drift.id << " in " << r->certificate.time
                       << " s, settled in " << r->settle_time;
  EXPECT_EQ(r->removed, 3);
  ASSERT_EQ(r->disturbance.boxes.size(), 2u);
  EXPECT_LT(r->disturbance.max_dU, 0.5);
  EXPECT_LT(r->disturbance.max_dS, 1e-3);
  EXPECT_EQ(r->after.find(3), nullptr);
}

TEST(Removal, RemovingASupportDropsWhatItCarried) {
  const Scene s = support_and_lone_box();
  const auto r = remove_box(s, 1, PhysicsParams{});
  ASSERT_TRUE(r) << r.error();
  const double carried = s.find(2)->mass();
  // Box 2 falls 0.4 m to the ground: dU = m g 0.4 (about 162 J).
  EXPECT_NEAR(r->disturbance.max_dU, carried * kGravity * 0.4, 0.05 * carried * kGravity * 0.4);
  EXPECT_NEAR(r->disturbance.sum_dU, r->disturbance.max_dU, 0.5);
  EXPECT_GT(r->disturbance.max_dS, 0.39);
}

TEST(Removal, UnknownIdIsAnError) {
  const auto r = remove_box(support_and_lone_box(), 99, PhysicsParams{});
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().find("99"), std::string::npos);
}

}  // namespace
}  // namespace adom
