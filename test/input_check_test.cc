// SPDX-License-Identifier: Apache-2.0
// Input that is not physical is flagged: the core check on hand-built scenes, and the command
// line's warning, inputAtRest and --strict refusal on a floating box.

#include "adom/input_check.h"

#include <gtest/gtest.h>

#include "adom/io/proto.h"
#include "adom/scene_io.h"
#include "adom/statics.h"
#include "test_utilities/cli_run.h"
#include "test_utilities/scenes.h"

namespace adom {
namespace {

using testing::adom;
using testing::aligned_box;
using testing::CliRun;

// The README's floating box: 1.5 m above the ground beside a pile that stands.
Scene with_floating_box() {
  Scene s = testing::support_and_lone_box();
  s.boxes.push_back(aligned_box(4, {0.2, 0.2, 0.2}, -1.0, 0, 1.5));
  return s;
}

std::string scene_file(const std::string& name, const Scene& scene) {
  const auto path = testing::scratch() / name;
  EXPECT_TRUE(write_text_file(path.string(), scene_to_json(scene)));
  return path.string();
}

TEST(InputCheck, AStandingPileIsAtRestInBothChecks) {
  PhysicsParams mujoco;
  mujoco.engine = "mujoco";
  const InputCheck c = check_input(testing::support_and_lone_box(), mujoco);
  EXPECT_TRUE(c.balanced);
  ASSERT_TRUE(c.certificate);
  EXPECT_TRUE(c.certificate->at_rest);
  EXPECT_TRUE(c.at_rest());
  EXPECT_EQ(c.problem(), "");
}

TEST(InputCheck, AFloatingBoxIsNamedWithItsWholeWeightUnbalanced) {
  const InputCheck c = check_input(with_floating_box());
  EXPECT_FALSE(c.at_rest());
  EXPECT_EQ(c.worst, 4);
  EXPECT_NEAR(c.residual, 1.0, 1e-6);  // nothing touches it: all of its weight
  EXPECT_NE(c.problem().find("box 4 cannot be held"), std::string::npos) << c.problem();
}

// "Cannot be held" is a claim about Coulomb's cone, not about the pyramid inside it. On a slope
// whose tangent is 0.97 mu, friction holds the box; the inscribed 8-sided pyramid, which reaches
// at most cos(pi/8) = 0.92 mu in any direction, would not, and the input check must not say the
// box falls. At 1.1 mu nothing holds it, not even the pyramid about the cone (at most
// 1/cos(pi/8) = 1.08 mu).
TEST(InputCheck, ABoxFrictionCanHoldIsNotFlaggedNorOneItCannot) {
  const double mu = Scene{}.friction;
  for (const auto& [ratio, holds] : {std::pair{0.97, true}, std::pair{1.1, false}}) {
    const Scene slope = testing::incline(std::atan(ratio * mu)).scene;
    EXPECT_EQ(check_input(slope).balanced, holds) << ratio;
    EXPECT_FALSE(static_equilibrium(slope).balanced())
        << ratio << ": the inner pyramid is stricter";
  }
}

// Both checks, independent of each other, agree that a box on a frictionless 30 degree slope
// slides: statics finds no friction to hold it, the engine lets it go (g sin 30: 1 mm in 20 ms).
TEST(InputCheck, ASlidingBoxFailsTheStaticsAndTheCertificate) {
  const double a = testing::deg(30);
  const Eigen::Vector3d up(-std::sin(a), 0, std::cos(a)), along(std::cos(a), 0, std::sin(a));
  Scene slope;
  slope.walls.push_back(Plane{up, 0.0, 0.0});  // frictionless
  Box b;
  b.id = 1;
  b.size = {0.3, 0.3, 0.2};
  b.orientation = testing::about_y(-a);
  b.position = 10.0 * along + 0.1 * up;
  slope.boxes.push_back(b);
  PhysicsParams mujoco;
  mujoco.engine = "mujoco";
  const InputCheck c = check_input(slope, mujoco);
  EXPECT_FALSE(c.balanced);
  ASSERT_TRUE(c.certificate);
  EXPECT_FALSE(c.certificate->at_rest);
  // It stops as soon as a box has moved past certify_drift: well before its second is up.
  EXPECT_GT(c.certificate->drift.distance, RestCriteria{}.certify_drift);
  EXPECT_LT(c.certificate->time, RestCriteria{}.certify_time);
}

TEST(InputCheckCli, WarnsAndFlagsAFloatingBoxAndRefusesItUnderStrict) {
  const std::string floating = scene_file("floating.json", with_floating_box());
  for (const std::string cmd : {"select --selector kba", "contacts"}) {
    const CliRun r = adom(cmd + " --scene " + floating);
    ASSERT_EQ(r.code, 0) << cmd << ": " << r.err;
    EXPECT_NE(r.err.find("box 4 cannot be held"), std::string::npos) << cmd << ": " << r.err;
    EXPECT_NE(r.out.find("\"inputAtRest\": false"), std::string::npos) << cmd << ": " << r.out;
    const CliRun strict = adom(cmd + " --scene " + floating + " --strict");
    EXPECT_EQ(strict.code, 2) << cmd;
    EXPECT_NE(strict.err.find("not at rest"), std::string::npos) << strict.err;
    EXPECT_TRUE(strict.out.empty()) << strict.out;
  }
  // A removal far from the floating box: its fall is not the removal's, and the result says so.
  const CliRun r = adom("remove --engine mujoco --object 3 --scene " + floating);
  ASSERT_EQ(r.code, 0) << r.err;
  v1::RemoveResult result;
  ASSERT_TRUE(io::parse_json(r.out, result));
  ASSERT_TRUE(result.has_input_at_rest());
  EXPECT_FALSE(result.input_at_rest());
  EXPECT_GT(result.max_du(), 100.0);  // box 4 (18.4 kg) falling 1.5 m, 271 J, charged to it
  EXPECT_EQ(adom("--strict remove --engine mujoco --object 3 --scene " + floating).code, 2);
  // Pictures too: a warning, or a refusal under --strict.
  const std::string png = (testing::scratch() / "floating.png").string();
  const CliRun picture = adom("render --scene " + floating + " --out " + png);
  EXPECT_EQ(picture.code, 0) << picture.err;
  EXPECT_NE(picture.err.find("not at rest"), std::string::npos);
  EXPECT_EQ(adom("render --strict --scene " + floating + " --out " + png).code, 2);
}

TEST(InputCheckCli, AStandingSceneIsReportedAtRestWithoutAWarning) {
  const std::string standing = scene_file("standing.json", testing::support_and_lone_box());
  const CliRun r = adom("select --selector kba --strict --scene " + standing);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("\"inputAtRest\": true"), std::string::npos) << r.out;
  EXPECT_EQ(r.err.find("not at rest"), std::string::npos) << r.err;
  const CliRun removed = adom("remove --engine mujoco --strict --object 3 --scene " + standing);
  ASSERT_EQ(removed.code, 0) << removed.err;
  EXPECT_NE(removed.out.find("\"inputAtRest\": true"), std::string::npos);
}

}  // namespace
}  // namespace adom
