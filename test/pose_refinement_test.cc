// SPDX-License-Identifier: Apache-2.0
// Pose refinement on hand-built perceived scenes whose consistent poses are known: overlaps
// pushed apart (shared by uncertainty), floating boxes lowered, far ones left, consistent
// scenes unchanged; and the perceived observer with it on.

#include "adom/pose_refinement.h"

#include <gtest/gtest.h>

#include "adom/observe.h"
#include "test_utilities/scenes.h"

namespace adom {
namespace {

using testing::aligned_box;

double bottom(const Box& b) { return b.position.z() - b.half_size().z(); }

TEST(PoseRefinement, LeavesAConsistentStackWhereItIs) {
  std::vector<Box> boxes = testing::support_and_lone_box().boxes;
  const std::vector<Box> before = boxes;
  const RefineReport r = refine_poses(boxes, {0.01, 0.01, 0.01}, {});
  EXPECT_EQ(r.largest_move, 0.0);
  for (size_t i = 0; i < boxes.size(); ++i) EXPECT_EQ(boxes[i].position, before[i].position);
}

TEST(PoseRefinement, PushesTwoInterpenetratingBoxesApartInProportionToTheirUncertainty) {
  // Two 0.4 m cubes on the ground, centres 0.36 m apart in x: 4 cm of overlap along x.
  std::vector<Box> boxes{aligned_box(1, {0.4, 0.4, 0.4}, 0, 0, 0),
                         aligned_box(2, {0.4, 0.4, 0.4}, 0.36, 0, 0)};
  const RefineReport r = refine_poses(boxes, {0.01, 0.03}, {});
  EXPECT_NEAR(r.worst_overlap_before, 0.04, 1e-9);
  EXPECT_LE(r.worst_overlap_after, RefineOptions{}.tolerance);
  // Box 2 is three times less certain: it takes 3 cm of the 4, box 1 the other 1 cm.
  EXPECT_NEAR(boxes[0].position.x(), -0.01, 1e-6);
  EXPECT_NEAR(boxes[1].position.x(), 0.39, 1e-6);
  EXPECT_NEAR(boxes[0].position.z(), 0.2, 1e-9);  // nothing vertical changed
  EXPECT_NEAR(r.largest_move, 0.03, 1e-6);
}

TEST(PoseRefinement, LiftsABoxOutOfTheGroundAndLowersOneFloatingJustAboveAnother) {
  // Box 1 perceived 1.5 cm into the ground, box 2 1.2 cm above box 1's (true) top.
  std::vector<Box> boxes{aligned_box(1, {0.4, 0.4, 0.4}, 0, 0, -0.015),
                         aligned_box(2, {0.3, 0.3, 0.2}, 0, 0, 0.412)};
  refine_poses(boxes, {0.0, 0.0}, {});
  EXPECT_NEAR(bottom(boxes[0]), 0.0, 1e-6);
  EXPECT_NEAR(bottom(boxes[1]), 0.4, RefineOptions{}.tolerance);
  EXPECT_NEAR(boxes[1].position.x(), 0.0, 1e-9);
}

TEST(PoseRefinement, LeavesABoxFloatingFartherThanTheMaxGap) {
  // 5 cm above the ground with nothing else around: a hidden support, not a pose error.
  std::vector<Box> boxes{aligned_box(1, {0.3, 0.3, 0.3}, 0, 0, 0.05)};
  RefineOptions o;
  EXPECT_EQ(refine_poses(boxes, {0.01}, {}, o).largest_move, 0.0);
  o.max_gap = 0.06;
  refine_poses(boxes, {0.01}, {}, o);
  EXPECT_NEAR(bottom(boxes[0]), 0.0, o.tolerance);
}

TEST(PoseRefinement, PushesABoxOutOfAWall) {
  // A wall x <= -0.5 (normal +x out of the solid); the cube's left face perceived at x = -0.52.
  Plane wall;
  wall.normal = Eigen::Vector3d::UnitX();
  wall.offset = -0.5;
  std::vector<Box> boxes{aligned_box(1, {0.4, 0.4, 0.4}, -0.32, 0, 0)};
  refine_poses(boxes, {0.01}, {wall});
  EXPECT_NEAR(boxes[0].position.x(), -0.3, 1e-6);
}

TEST(PoseRefinement, RejectsBadOptions) {
  RefineOptions o;
  EXPECT_EQ(o.invalid_reason(), "");
  o.max_gap = -1;
  EXPECT_NE(o.invalid_reason(), "");
  o = {};
  o.tolerance = 0;
  EXPECT_NE(o.invalid_reason(), "");
  o = {};
  o.max_iterations = 0;
  EXPECT_NE(o.invalid_reason(), "");
}

// Fig. 2 perceived through Kinect-like noise: refined, no pair of boxes overlaps, no box is
// below the ground, and no box has moved away from its true pose.
TEST(PoseRefinement, PerceivedObservationsComeOutWithoutOverlaps) {
  const Scene truth = testing::fig2_scene();
  ObserveOptions o;
  o.knowledge = Knowledge::kPerceived;
  o.depth_noise = 1.425e-3;
  auto raw = observe(truth, o);
  ASSERT_TRUE(raw) << raw.error();
  o.perception.refine_poses = true;
  auto refined = observe(truth, o);
  ASSERT_TRUE(refined) << refined.error();
  ASSERT_EQ(raw->boxes.size(), refined->boxes.size());
  std::vector<Box> boxes;
  for (const ObservedBox& b : raw->boxes) boxes.push_back(b.box);
  std::vector<double> u(boxes.size(), 0.0);
  RefineOptions check;
  check.max_iterations = 1;  // one look, no repair: measures what the observation holds
  std::vector<Box> refined_boxes;
  for (const ObservedBox& b : refined->boxes) refined_boxes.push_back(b.box);
  std::vector<Box> copy = refined_boxes;
  const RefineReport after = refine_poses(copy, u, truth.walls, check);
  EXPECT_LE(after.worst_overlap_before, 2 * RefineOptions{}.tolerance);
  for (size_t i = 0; i < boxes.size(); ++i) {
    EXPECT_GE(bottom(refined_boxes[i]), -RefineOptions{}.tolerance);
    // The corrections bring no box farther from the truth than perception left it (a
    // centimetre's slack: only positions move, so a box perceived tilted a little wrong must
    // rise to clear both its supports).
    const Eigen::Vector3d truth_at = truth.boxes[boxes[i].id - 1].position;
    EXPECT_LE((refined_boxes[i].position - truth_at).norm(),
              (boxes[i].position - truth_at).norm() + 0.01)
        << "box " << boxes[i].id;
  }
}

}  // namespace
}  // namespace adom
