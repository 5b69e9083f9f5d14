// SPDX-License-Identifier: Apache-2.0
#include "adom/removal.h"

#include <gtest/gtest.h>

#include "adom/generator.h"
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

// MuJoCo starts with small contact buffers and, on overflow, grows them and redoes the interval:
// a shortcut for memory that must not change an outcome. Boxes of a generated pile removed with
// buffers that must grow several times (0 per box: 32 contacts) and with ample ones (40 per box:
// 512, more than the pile ever has; MuJoCo 2.2 allocates njmax squared, so not more) give the
// same disturbance per box within 1 mJ or 1%.
TEST(Removal, MujocoBufferGrowthChangesNoOutcome) {
  PhysicsParams ample, tight;
  ample.engine = tight.engine = "mujoco";
  ASSERT_TRUE(set_physics_param(ample, "contacts_per_box", 40));
  ASSERT_TRUE(set_physics_param(tight, "contacts_per_box", 0));
  PileSpec spec;
  spec.seed = 4003;
  spec.objects = 12;
  const auto pile = generate_pile(spec, ample);
  ASSERT_TRUE(pile) << pile.error();
  int compared = 0;
  for (size_t k = 0; k < pile->pile.boxes.size(); k += 3) {
    const Box& b = pile->pile.boxes[k];
    const auto a = remove_box(pile->pile, b.id, ample), t = remove_box(pile->pile, b.id, tight);
    ASSERT_TRUE(a && t);
    ASSERT_EQ(a->disturbance.boxes.size(), t->disturbance.boxes.size());
    for (size_t i = 0; i < a->disturbance.boxes.size(); ++i) {
      const double x = a->disturbance.boxes[i].dU, y = t->disturbance.boxes[i].dU;
      EXPECT_LE(std::abs(x - y), std::max(1e-3, 0.01 * std::max(x, y)))
          << "removing " << b.id << ", box " << a->disturbance.boxes[i].id;
      ++compared;
    }
  }
  EXPECT_EQ(compared, 4 * 11);
}

TEST(Removal, UnknownIdIsAnError) {
  const auto r = remove_box(support_and_lone_box(), 99, PhysicsParams{});
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().find("99"), std::string::npos);
}

}  // namespace
}  // namespace adom
