// SPDX-License-Identifier: Apache-2.0
// The figures that compare pile sets (adom/pile_statistics.h) on a hand-built pile, each worked
// out by hand, and `adom pile-stats` on a folder of it.

#include "adom/pile_statistics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>

#include "adom/scene_io.h"
#include "test_utilities/cli_run.h"
#include "test_utilities/scenes.h"

namespace adom {
namespace {

using testing::aligned_box;

// Boxes 1 and 2 stand 0.1 m apart; slab 3 lies across both; box 4, away from them, is turned
// 20 deg about x and touches nothing.
Scene bridge_and_tilted() {
  Scene s;
  s.boxes.push_back(aligned_box(1, {0.4, 0.4, 0.4}, -0.25, 0, 0));
  s.boxes.push_back(aligned_box(2, {0.4, 0.4, 0.4}, 0.25, 0, 0));
  s.boxes.push_back(aligned_box(3, {0.8, 0.4, 0.2}, 0, 0, 0.4));
  Box tilted = aligned_box(4, {0.2, 0.2, 0.2}, 2, 0, 0.9);
  tilted.orientation = Eigen::AngleAxisd(20.0 * std::numbers::pi / 180.0, Eigen::Vector3d::UnitX());
  s.boxes.push_back(tilted);
  return s;
}

TEST(PileStatistics, OfAHandBuiltPile) {
  const PileStatistics s = pile_statistics(bridge_and_tilted());
  EXPECT_EQ(s.boxes, 4);
  // Box 4's centre is at 1.0 m; its highest corner 0.1 (cos 20 + sin 20) above it.
  const double a = 20.0 * std::numbers::pi / 180.0;
  EXPECT_NEAR(s.height, 1.0 + 0.1 * (std::cos(a) + std::sin(a)), 1e-12);
  EXPECT_DOUBLE_EQ(s.contacts_per_box, 6.0 / 4.0);  // 1, 2: ground and 3; 3: 1 and 2; 4: none
  EXPECT_DOUBLE_EQ(s.on_several_boxes, 1.0 / 4.0);  // the slab
  EXPECT_DOUBLE_EQ(s.leaning, 1.0 / 4.0);           // box 4 only
  EXPECT_EQ(s.unbalanced, 1.0);                     // box 4 floats: nothing holds it
}

TEST(PileStatistics, OfASetAreMeansWithTheirStandardErrors) {
  Scene one;
  one.boxes.push_back(aligned_box(1, {0.4, 0.4, 0.4}, 0, 0, 0));
  const PileSetStatistics s = pile_set_statistics("two", {bridge_and_tilted(), one});
  EXPECT_EQ(s.piles, 2);
  EXPECT_DOUBLE_EQ(s.mean.boxes, 2.5);
  EXPECT_DOUBLE_EQ(s.standard_error.boxes, 1.5);  // sqrt(((4 - 2.5)^2 + (1 - 2.5)^2) / 1 / 2)
  EXPECT_DOUBLE_EQ(s.mean.contacts_per_box, (1.5 + 1.0) / 2);
  EXPECT_DOUBLE_EQ(s.mean.leaning, 0.125);
  EXPECT_DOUBLE_EQ(s.mean.unbalanced, 0.5);  // the floating box's pile, not the box on the ground
}

TEST(PileStatistics, AFolderIsReadWholeOrRefusedByName) {
  const auto dir = testing::scratch() / "piles";
  std::filesystem::create_directories(dir);
  ASSERT_TRUE(write_text_file((dir / "pile-1.json").string(), scene_to_json(bridge_and_tilted())));
  const auto ok = testing::adom("pile-stats " + dir.string());
  EXPECT_EQ(ok.code, 0) << ok.err;
  EXPECT_NE(ok.out.find("| " + dir.string() +
                        " | 1 | 4.00 ± 0.00 | 1.128 ± 0.000 | 1.50 ± 0.00 | "
                        "0.250 ± 0.000 | 0.250 ± 0.000 | 1.000 ± 0.000 |"),
            std::string::npos)
      << ok.out;
  ASSERT_TRUE(write_text_file((dir / "pile-2.json").string(), "{\"objects\": ["));
  const auto bad = testing::adom("pile-stats " + dir.string());
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("pile-2.json"), std::string::npos) << bad.err;
  const auto none = testing::adom("pile-stats " + (dir / "nowhere").string());
  EXPECT_EQ(none.code, 2);
  EXPECT_NE(none.err.find("is not a folder of scene files"), std::string::npos) << none.err;
}

}  // namespace
}  // namespace adom
