// SPDX-License-Identifier: Apache-2.0
#include "adom/scene_io.h"

#include <gtest/gtest.h>

#include <cmath>

#include "test_utilities/scenes.h"

namespace adom {
namespace {

std::string one_box(const std::string& size, const std::string& pose,
                    const std::string& extra = "") {
  return R"({"objects": [{"id": 1, "size": )" + size + R"(, "pose": )" + pose +
         R"(, "density": 2300)" + extra + "}]}";
}
const std::string kSize = R"({"x": 0.4, "y": 0.3, "z": 0.2})";
const std::string kPose =
    R"({"position": {"x": 0, "y": 0, "z": 0.1}, "orientation": {"w": 1, "x": 0, "y": 0, "z": 0}})";

TEST(SceneIo, ParsesTheDocumentedFormat) {
  auto scene = scene_from_json(one_box(kSize, kPose));
  ASSERT_TRUE(scene) << scene.error();
  ASSERT_EQ(scene->boxes.size(), 1u);
  const Box& b = scene->boxes[0];
  EXPECT_EQ(b.id, 1);
  EXPECT_EQ(b.size, Eigen::Vector3d(0.4, 0.3, 0.2));
  EXPECT_DOUBLE_EQ(b.position.z(), 0.1);
  EXPECT_DOUBLE_EQ(b.mass(), 2300 * 0.4 * 0.3 * 0.2);
  EXPECT_DOUBLE_EQ(scene->friction, kDefaultFriction);
}

TEST(SceneIo, RoundTripIsBitExact) {
  Scene s;
  Box b = testing::aligned_box(3, {0.123456789012345, 0.3, 0.2}, 0.1 / 3.0, -2.0 / 7.0, 0.0);
  b.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()));
  b.position.z() += 0.5;  // lifted so the tilt stays above the ground
  s.boxes.push_back(b);
  s.walls.push_back(Plane{{1, 0, 0}, -2.5, {}});
  s.walls.push_back(Plane{{0, -1, 0}, -1.5, 0.2});  // solid beyond y = 1.5
  s.seed = 18446744073709551615ULL;
  s.friction = 0.45;
  auto back = scene_from_json(scene_to_json(s));
  ASSERT_TRUE(back) << back.error();
  const Box& r = back->boxes[0];
  EXPECT_EQ(r.size, b.size);
  EXPECT_EQ(r.position, b.position);
  EXPECT_EQ(r.orientation.coeffs(), b.orientation.coeffs());
  EXPECT_EQ(back->seed, s.seed);
  EXPECT_EQ(back->friction, 0.45);
  ASSERT_EQ(back->walls.size(), 2u);
  EXPECT_FALSE(back->walls[0].friction);
  EXPECT_EQ(back->walls[1].friction, 0.2);
  EXPECT_EQ(scene_to_json(*back), scene_to_json(s));
}

// A seed is a uint64: printed as a JSON string, as protobuf's mapping prescribes, and read as a
// string or a number (docs/api.md).
TEST(SceneIo, ASeedReadsAsAStringOrANumber) {
  Scene s;
  s.boxes.push_back(testing::aligned_box(1, {0.3, 0.3, 0.2}, 0, 0, 0));
  s.seed = 7;
  const std::string printed = scene_to_json(s);
  ASSERT_NE(printed.find("\"seed\": \"7\""), std::string::npos) << printed;
  std::string as_number = printed;
  as_number.replace(as_number.find("\"7\""), 3, "7");
  for (const std::string& text : {printed, as_number}) {
    const auto back = scene_from_json(text);
    ASSERT_TRUE(back) << back.error();
    EXPECT_EQ(back->seed, 7u);
  }
}

TEST(SceneIo, NearlyUnitQuaternionsAreNormalised) {
  const std::string pose =
      R"({"position": {"x": 0, "y": 0, "z": 0.5}, "orientation": {"w": 0.7071, "x": 0.7071, "y": 0, "z": 0}})";
  auto scene = scene_from_json(one_box(kSize, pose));
  ASSERT_TRUE(scene) << scene.error();
  EXPECT_NEAR(scene->boxes[0].orientation.norm(), 1.0, 1e-15);
}

struct BadCase {
  const char* name;
  std::string json;
  const char* expected;  // a fragment of the error sentence
};

class SceneIoRejects : public ::testing::TestWithParam<BadCase> {};

TEST_P(SceneIoRejects, WithAClearSentence) {
  auto scene = scene_from_json(GetParam().json);
  ASSERT_FALSE(scene) << GetParam().name << " was accepted";
  EXPECT_NE(scene.error().find(GetParam().expected), std::string::npos)
      << GetParam().name << ": " << scene.error();
}

const std::string kPoseAt =
    R"({"position": {"x": 0, "y": 0, "z": Z}, "orientation": {"w": 1, "x": 0, "y": 0, "z": 0}})";
std::string pose_at(const std::string& z) {
  std::string p = kPoseAt;
  return p.replace(p.find('Z'), 1, z);
}
std::string two_boxes(const std::string& second_x, int second_id = 2) {
  return R"({"objects": [{"id": 1, "size": {"x": 0.4, "y": 0.4, "z": 0.4}, "pose": )" +
         pose_at("0.2") + R"(, "density": 2300}, {"id": )" + std::to_string(second_id) +
         R"(, "size": {"x": 0.4, "y": 0.4, "z": 0.4}, "pose": {"position": {"x": )" + second_x +
         R"(, "y": 0, "z": 0.2}, "orientation": {"w": 1, "x": 0, "y": 0, "z": 0}}, "density": 2300}]})";
}

INSTANTIATE_TEST_SUITE_P(
    BadInput, SceneIoRejects,
    ::testing::Values(
        BadCase{"malformed", R"({"objects": [ {"id": 1,)", "JSON"},
        BadCase{"not an object", "[1, 2]", "JSON"},
        // Valid JSON whose number no double holds (the JSON reader's overflow once aborted).
        BadCase{"overflowing number", one_box(R"({"x": 4e5327112, "y": 0.3, "z": 0.2})", kPose),
                "JSON"},
        BadCase{"unknown field", one_box(kSize, kPose, R"(, "colour": "red")"), "colour"},
        BadCase{"missing size",
                R"({"objects": [{"id": 1, "pose": )" + kPose + R"(, "density": 1}]})",
                "size is missing"},
        BadCase{"missing size.z", one_box(R"({"x": 0.4, "y": 0.3})", kPose), "size.z is missing"},
        BadCase{"missing density",
                R"({"objects": [{"id": 1, "size": )" + kSize + R"(, "pose": )" + kPose + "}]}",
                "density is missing"},
        BadCase{
            "missing id",
            R"({"objects": [{"size": )" + kSize + R"(, "pose": )" + kPose + R"(, "density": 1}]})",
            "id is missing"},
        BadCase{"missing orientation",
                one_box(kSize, R"({"position": {"x": 0, "y": 0, "z": 0.1}})"),
                "orientation is missing"},
        BadCase{"NaN size", one_box(R"({"x": "NaN", "y": 0.3, "z": 0.2})", kPose),
                "NaN or infinite"},
        BadCase{"infinite position", one_box(kSize, pose_at(R"("Infinity")")), "NaN or infinite"},
        BadCase{"zero size", one_box(R"({"x": 0, "y": 0.3, "z": 0.2})", kPose),
                "size must be within"},
        BadCase{"negative size", one_box(R"({"x": -0.4, "y": 0.3, "z": 0.2})", kPose),
                "size must be within"},
        BadCase{"absurd size", one_box(R"({"x": 1e6, "y": 0.3, "z": 0.2})", kPose),
                "size must be within"},
        BadCase{
            "zero quaternion",
            one_box(
                kSize,
                R"({"position": {"x": 0, "y": 0, "z": 0.1}, "orientation": {"w": 0, "x": 0, "y": 0, "z": 0}})"),
            "unit quaternion"},
        BadCase{
            "non-unit quaternion",
            one_box(
                kSize,
                R"({"position": {"x": 0, "y": 0, "z": 0.1}, "orientation": {"w": 2, "x": 0, "y": 0, "z": 0}})"),
            "unit quaternion"},
        BadCase{"zero density",
                R"({"objects": [{"id": 1, "size": )" + kSize + R"(, "pose": )" + kPose +
                    R"(, "density": 0}]})",
                "density must be"},
        BadCase{"negative density",
                R"({"objects": [{"id": 1, "size": )" + kSize + R"(, "pose": )" + kPose +
                    R"(, "density": -5}]})",
                "density must be"},
        BadCase{"below the ground", one_box(kSize, pose_at("0.05")), "below the ground"},
        BadCase{"overlapping boxes", two_boxes("0.3"), "overlap"},
        BadCase{"duplicate ids", two_boxes("0.4", 1), "duplicate id"},
        BadCase{"ground id",
                R"({"objects": [{"id": 0, "size": )" + kSize + R"(, "pose": )" + kPose +
                    R"(, "density": 1}]})",
                "id must be > 0"},
        BadCase{"negative id",
                R"({"objects": [{"id": -3, "size": )" + kSize + R"(, "pose": )" + kPose +
                    R"(, "density": 1}]})",
                "id must be > 0"},
        BadCase{"string for a number", one_box(R"({"x": "big", "y": 0.3, "z": 0.2})", kPose),
                "JSON"},
        BadCase{"bad friction", R"({"friction": -1, "objects": []})", "friction"},
        BadCase{"bad wall friction",
                R"({"walls": [{"normal": {"x": 1, "y": 0, "z": 0}, "offset": 0, "friction": -2}]})",
                "friction"},
        BadCase{
            "box inside a wall",
            R"({"walls": [{"normal": {"x": 1, "y": 0, "z": 0}, "offset": 100}], "objects": [{"id": 1, "size": )" +
                kSize + R"(, "pose": )" + kPose + R"(, "density": 1}]})",
            "into walls[0]"},
        BadCase{"too many walls",
                [] {
                  std::string walls;
                  for (int k = 0; k < 65; ++k)
                    walls += std::string(k ? "," : "") +
                             R"({"normal": {"x": 1, "y": 0, "z": 0}, "offset": -5})";
                  return R"({"walls": [)" + walls + "]}";
                }(),
                "too many walls: 65 > 64"},
        BadCase{"far wall", R"({"walls": [{"normal": {"x": 1, "y": 0, "z": 0}, "offset": 1e9}]})",
                "within"},
        BadCase{"non-unit wall normal",
                R"({"walls": [{"normal": {"x": 2, "y": 0, "z": 0}, "offset": 0}]})",
                "unit vector"}),
    [](const ::testing::TestParamInfo<BadCase>& info) {
      std::string n = info.param.name;
      for (char& c : n)
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
      return n;
    });

TEST(SceneIo, TouchingBoxesWithinToleranceAreAccepted) {
  auto scene = scene_from_json(two_boxes("0.3995"));  // 0.5 mm overlap
  EXPECT_TRUE(scene) << scene.error();
}

TEST(SceneIo, UnreadableFilesAreReported) {
  auto missing = load_scene("/nonexistent/pile.json");
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error().find("/nonexistent/pile.json"), std::string::npos);
  auto dir = load_scene("/tmp");
  ASSERT_FALSE(dir);
  EXPECT_NE(dir.error().find("directory"), std::string::npos);
}

}  // namespace
}  // namespace adom
