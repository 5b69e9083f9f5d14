// SPDX-License-Identifier: Apache-2.0
// The simulated camera against hand-computed rays, and perception against the truth it sees.

#include "adom/perception.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "adom/generator.h"
#include "adom/io/png.h"
#include "adom/io/proto.h"
#include "adom/io/rig_files.h"
#include "adom/observation.h"
#include "adom/recorded_camera.h"
#include "adom/render.h"
#include "adom/scene_io.h"
#include "adom/selector_registry.h"
#include "test_utilities/cli_run.h"
#include "test_utilities/scenes.h"

namespace adom {
namespace {

using testing::aligned_box;

// Pixel (320, 240) lies on the optical axis of this camera.
CameraModel camera_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target) {
  Intrinsics k;
  k.cx = 320, k.cy = 240;
  return {k, *look_at(eye, target)};
}

float depth_at(const Frame& f, int u, int v) {
  return f.depth[static_cast<size_t>(v) * f.width + u];
}

TEST(Render, DepthIsTheAnalyticRayDistance) {
  Scene s;
  s.boxes.push_back(aligned_box(1, {0.4, 0.4, 0.2}, 0, 0, 0));
  const CameraModel cam = camera_at({2, 0, 1}, {0, 0, 0.1});
  const Frame f = render_frame(s, cam, nullptr);
  // The optical axis runs (-2, 0, -0.9) from the eye and meets the +x face (x = 0.2) at 0.9 of
  // the way to the target, z = 0.19: depth 0.9 |(-2, 0, -0.9)|.
  EXPECT_NEAR(depth_at(f, 320, 240), 0.9 * std::sqrt(4.81), 1e-6);
  // The bottom row, column 320: image y is (0.9, 0, -2) / sqrt(4.81) in the world, so the ray
  // (0, 239/525, 1) falls (2 * 239/525 + 0.9) / sqrt(4.81) per unit depth and meets the
  // ground from height 1.
  EXPECT_NEAR(depth_at(f, 320, 479), std::sqrt(4.81) / (2.0 * 239.0 / 525.0 + 0.9), 1e-6);
  // The top row looks above the horizon (the ray rises): no return.
  EXPECT_EQ(depth_at(f, 320, 0), 0.0f);
}

TEST(Render, NoiseGrowsWithRangeAndIsSeeded) {
  Scene s;
  s.boxes.push_back(aligned_box(1, {0.4, 0.4, 0.2}, 0, 0, 0));
  const CameraModel cam = camera_at({2, 0, 1}, {0, 0, 0.1});
  RenderOptions noisy;
  noisy.depth_noise = kKinectDepthNoise;
  const Frame exact = render_frame(s, cam, nullptr), a = render_frame(s, cam, nullptr, noisy),
              b = render_frame(s, cam, nullptr, noisy);
  EXPECT_EQ(a.depth, b.depth);
  double sq = 0;
  int n = 0;
  for (size_t i = 0; i < exact.depth.size(); ++i)
    if (exact.depth[i] > 1.9 && exact.depth[i] < 2.1)
      sq += std::pow((a.depth[i] - exact.depth[i]) / (exact.depth[i] * exact.depth[i]), 2), ++n;
  ASSERT_GT(n, 1000);
  EXPECT_NEAR(std::sqrt(sq / n), kKinectDepthNoise, 0.1 * kKinectDepthNoise);
}

// A 0.5 x 0.3 x 0.2 m box turned 20 deg about z and 10 deg about x, 1.5 m from the camera.
Scene tilted_box() {
  Scene s;
  Box b = aligned_box(7, {0.5, 0.3, 0.2}, 0, 0, 0.3);
  b.orientation = Eigen::AngleAxisd(testing::deg(20), Eigen::Vector3d::UnitZ()) *
                  Eigen::AngleAxisd(testing::deg(10), Eigen::Vector3d::UnitX());
  s.boxes.push_back(b);
  return s;
}

Perception perceive_scene(const Scene& s, const Eigen::Vector3d& eye, double noise = 0,
                          Frame* frame_out = nullptr) {
  const CameraModel cam = *scene_camera(s, eye);
  const DimensionTable table = *marker_table_for(s, eye);
  RenderOptions r;
  r.depth_noise = noise;
  const Frame f = render_frame(s, cam, &table, r);
  if (frame_out) *frame_out = f;
  auto p = perceive(f, cam, table);
  EXPECT_TRUE(p) << p.error();
  return *p;
}

TEST(Perception, ASingleBoxFaceOnIsNearlyExactWithoutNoise) {
  const Scene s = tilted_box();
  const Perception p = perceive_scene(s, {1.5, 0.3, 0.8});
  ASSERT_EQ(p.boxes.size(), 1u);
  EXPECT_LT((p.boxes[0].box.position - s.boxes[0].position).norm(), 1e-3);
  EXPECT_LT(box_orientation_error(s.boxes[0], p.boxes[0].box.orientation), 0.2);
  EXPECT_EQ(p.boxes[0].box.size, s.boxes[0].size);
  EXPECT_TRUE(p.unseen.empty());
}

TEST(Perception, ASingleBoxWithKinectNoiseIsWithin5mmAnd2deg) {
  const Scene s = tilted_box();
  const Perception p = perceive_scene(s, {1.5, 0.3, 0.8}, kKinectDepthNoise);
  ASSERT_EQ(p.boxes.size(), 1u);
  EXPECT_LT((p.boxes[0].box.position - s.boxes[0].position).norm(), 5e-3);
  EXPECT_LT(box_orientation_error(s.boxes[0], p.boxes[0].box.orientation), 2.0);
}

TEST(Perception, ABoxHiddenBehindAnotherIsNotPerceived) {
  const Perception p = perceive_scene(testing::hidden_behind(), testing::kHiddenBehindCamera);
  ASSERT_EQ(p.boxes.size(), 1u);
  EXPECT_EQ(p.boxes[0].box.id, 1);
  EXPECT_EQ(p.unseen, std::vector<int>{2});
}

// The paper's Fig. 11: the camera sees three boxes; CHA takes the highest, which carries the
// plank; KBA, on what perception recovers, takes the free box in front.
TEST(Perception, Fig11CHATakesTheCarrierAndKBATheFreeBox) {
  const Scene s = testing::fig10b_scene();
  ASSERT_TRUE(invalid_scene_reason(s).empty()) << invalid_scene_reason(s);
  const auto truth = find_contacts(s);
  const auto carried = std::find_if(truth[1].contacts.begin(), truth[1].contacts.end(),
                                    [](const Contact& c) { return c.other == 1; });
  ASSERT_NE(carried, truth[1].contacts.end());  // the plank rests on box 1
  ObserveOptions o;
  o.knowledge = Knowledge::kPerceived;
  o.viewpoint = testing::kFig10bCamera;
  const Observation obs = *observe(s, o);
  std::vector<int> seen;
  for (const ObservedBox& b : obs.boxes) seen.push_back(b.box.id);
  EXPECT_EQ(seen, (std::vector<int>{1, 2, 3}));
  const Selection cha = (*default_registry().create("cha"))->rank(obs, StopCondition{});
  const Selection kba = (*default_registry().create("kba"))->rank(obs, StopCondition{});
  EXPECT_EQ(cha.selected, 1);
  EXPECT_EQ(kba.selected, 3);
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

// Measured on these 20 piles (seeds 4001-4020, 5-12 boxes, MuJoCo): 160 of 184 boxes seen; median
// position error 0.88 mm without noise, 16.5 mm with Kinect noise; orientation 0.10 and 5.3 deg.
// The bounds are about twice those. bench/perception_bench.cc has the full distributions.
TEST(Perception, MedianPoseErrorsOnGeneratedPilesStayWithinBounds) {
  PhysicsParams physics;
  physics.engine = "mujoco";
  std::vector<double> pos[2], ori[2];
  int seen = 0, boxes = 0;
  for (uint64_t seed = 4001; seed <= 4020; ++seed) {
    PileSpec spec;
    spec.seed = seed;
    spec.max_objects = 12;
    const auto pile = generate_pile(spec, physics);
    ASSERT_TRUE(pile) << pile.error();
    const Scene& s = pile->pile;
    const CameraModel cam = *scene_camera(s, std::nullopt);
    const DimensionTable table = *marker_table_for(s, cam.position());
    for (int noisy = 0; noisy < 2; ++noisy) {
      RenderOptions r;
      r.depth_noise = noisy ? kKinectDepthNoise : 0.0;
      r.noise_seed = seed;
      const Perception p = *perceive(render_frame(s, cam, &table, r), cam, table);
      if (!noisy)
        seen += static_cast<int>(p.boxes.size()), boxes += static_cast<int>(s.boxes.size());
      for (const PerceivedBox& b : p.boxes) {
        pos[noisy].push_back((b.box.position - s.find(b.box.id)->position).norm());
        ori[noisy].push_back(box_orientation_error(*s.find(b.box.id), b.box.orientation));
      }
    }
  }
  std::printf(
      "seen %d of %d; median position error %.2f / %.2f mm, orientation %.2f / %.2f deg "
      "(noise off / on)\n",
      seen, boxes, 1e3 * median(pos[0]), 1e3 * median(pos[1]), median(ori[0]), median(ori[1]));
  EXPECT_GT(seen, boxes / 2);
  EXPECT_LT(median(pos[0]), 2e-3);
  EXPECT_LT(median(ori[0]), 0.25);
  EXPECT_LT(median(pos[1]), 30e-3);
  EXPECT_LT(median(ori[1]), 10.0);
}

// A generated pile once had a box thrown 118 m away (seed 2013, pile 425): the default camera
// then stands ~180 m off and a range-limited frame would be empty. Perceived knowledge still
// answers (with whatever markers are big enough to see), it does not fail.
TEST(Perception, AWidelySpreadPileIsObservedNotRefused) {
  Scene s = testing::support_and_lone_box();
  s.boxes.push_back(aligned_box(9, {0.3, 0.3, 0.3}, 60, 100, 0));
  ObserveOptions o;
  o.knowledge = Knowledge::kPerceived;
  const auto obs = observe(s, o);
  ASSERT_TRUE(obs) << obs.error();
  o.viewpoint = Eigen::Vector3d(2.5, 1.0, 1.5);  // near the three
  const auto near = observe(s, o);
  ASSERT_TRUE(near) << near.error();
}

TEST(Perception, OrientationErrorRespectsTheBoxSymmetries) {
  const Box b = aligned_box(1, {0.4, 0.3, 0.2}, 0, 0, 0);
  const Eigen::Quaterniond half_turn(Eigen::AngleAxisd(testing::kPi, Eigen::Vector3d::UnitX()));
  EXPECT_NEAR(box_orientation_error(b, half_turn), 0.0, 1e-9);
  const Eigen::Quaterniond quarter(Eigen::AngleAxisd(testing::kPi / 2, Eigen::Vector3d::UnitZ()));
  EXPECT_NEAR(box_orientation_error(b, quarter), 90.0, 1e-9);  // x and y differ
  const Box square = aligned_box(1, {0.3, 0.3, 0.2}, 0, 0, 0);
  EXPECT_NEAR(box_orientation_error(square, quarter), 0.0, 1e-9);
  const Eigen::Quaterniond small(Eigen::AngleAxisd(testing::deg(3), Eigen::Vector3d::UnitY()));
  EXPECT_NEAR(box_orientation_error(b, small), 3.0, 1e-9);
}

TEST(RecordedFrames, RoundTripGivesTheSamePerception) {
  const Scene s = testing::support_and_lone_box();
  const Eigen::Vector3d eye(2.5, 1.0, 1.5);
  const CameraModel cam = *scene_camera(s, eye);
  const DimensionTable table = *marker_table_for(s, eye);
  RenderOptions r;
  r.depth_noise = kKinectDepthNoise;
  Frame f = render_frame(s, cam, &table, r);
  f.timestamp = 12.5;
  const auto dir = testing::scratch() / "recorded";
  std::filesystem::remove_all(dir);
  ASSERT_TRUE(record_frame(dir.string(), cam, f));
  auto replay = open_recorded_camera(dir.string());
  ASSERT_TRUE(replay) << replay.error();
  auto g = (*replay)->grab();
  ASSERT_TRUE(g) << g.error();
  EXPECT_EQ(g->rgb, f.rgb);
  EXPECT_EQ(g->timestamp, 12.5);
  // The file holds depth to 0.2 mm (TUM's 5000 per metre): what is replayed is that.
  Frame quantised = f;
  quantised.depth = io::depth_from_tum(io::depth_to_tum(f.depth));
  EXPECT_EQ(g->depth, quantised.depth);
  const CameraModel replayed = (*replay)->model();
  EXPECT_TRUE(replayed.X_WC.isApprox(cam.X_WC, 1e-12));
  const Perception a = *perceive(quantised, cam, table), b = *perceive(*g, replayed, table);
  ASSERT_EQ(a.boxes.size(), 3u);
  ASSERT_EQ(a.boxes.size(), b.boxes.size());
  for (size_t i = 0; i < a.boxes.size(); ++i) {
    EXPECT_EQ(a.boxes[i].box.id, b.boxes[i].box.id);
    EXPECT_TRUE(a.boxes[i].box.position.isApprox(b.boxes[i].box.position, 1e-9));
  }
  EXPECT_EQ((*replay)->grab().code(), ErrorCode::kUnavailable);  // one frame recorded
}

TEST(RecordedFrames, FilesOfTheWrongTypeAreRefused) {
  const auto dir = testing::scratch();
  const std::string grey = (dir / "grey16.png").string(), rgb = (dir / "rgb8.png").string();
  ASSERT_TRUE(io::write_png(grey, io::Image<uint16_t>{4, 3, 1, std::vector<uint16_t>(12, 5000)}));
  ASSERT_TRUE(io::write_png(rgb, io::Image<uint8_t>{4, 3, 3, std::vector<uint8_t>(36, 7)}));
  EXPECT_NE(io::read_rgb_png(grey).error().find("not an 8-bit RGB image"), std::string::npos);
  EXPECT_NE(io::read_depth_png(rgb).error().find("not a 16-bit grey image"), std::string::npos);
  const std::string text = (dir / "not.png").string();
  ASSERT_TRUE(write_text_file(text, "hello"));
  EXPECT_NE(io::read_rgb_png(text).error().find("not a PNG"), std::string::npos);
  const auto back = io::read_depth_png(grey);
  ASSERT_TRUE(back);
  EXPECT_EQ(back->data, std::vector<uint16_t>(12, 5000));  // 16-bit values survive byte order
}

TEST(RecordedFrames, AFolderWithMissingFilesIsRefusedWhole) {
  const Scene s = testing::support_and_lone_box();
  const CameraModel cam = *scene_camera(s, std::nullopt);
  const auto dir = testing::scratch() / "recorded-missing";
  std::filesystem::remove_all(dir);
  EXPECT_EQ(open_recorded_camera(dir.string()).code(), ErrorCode::kNotFound);
  Frame f = render_frame(s, cam, nullptr);
  ASSERT_TRUE(record_frame(dir.string(), cam, f));
  f.timestamp = 1;
  ASSERT_TRUE(record_frame(dir.string(), cam, f));
  ASSERT_TRUE(open_recorded_camera(dir.string()));
  std::filesystem::remove(dir / "depth" / "1.000000.png");
  auto missing = open_recorded_camera(dir.string());
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error().find("depth/1.000000.png"), std::string::npos) << missing.error();
  std::filesystem::remove(dir / "camera.json");
  EXPECT_FALSE(open_recorded_camera(dir.string()));
}

TEST(Perception, BadFramesTablesAndIntrinsicsAreRefusedWithAReason) {
  const Scene s = testing::support_and_lone_box();
  const CameraModel cam = *scene_camera(s, std::nullopt);
  const DimensionTable table = *marker_table_for(s, cam.position());
  const Frame good = render_frame(s, cam, &table);
  ASSERT_TRUE(perceive(good, cam, table));
  auto refuses = [&](const Frame& f, const CameraModel& c, const DimensionTable& t,
                     const std::string& words) {
    auto p = perceive(f, c, t);
    ASSERT_FALSE(p);
    EXPECT_NE(p.error().find(words), std::string::npos) << p.error();
  };
  Frame small = good;
  small.width = 320;
  refuses(small, cam, table, "320x480");
  Frame short_rgb = good;
  short_rgb.rgb.pop_back();
  refuses(short_rgb, cam, table, "3 bytes per pixel");
  Frame empty = good;
  std::fill(empty.depth.begin(), empty.depth.end(), 0.0f);
  refuses(empty, cam, table, "empty");
  Frame nan = good;
  nan.depth[5] = std::nanf("");
  refuses(nan, cam, table, "non-finite");
  DimensionTable off_palette = table;
  off_palette.codes[0].colour = {10, 20, 30};
  refuses(good, cam, off_palette, "not a palette colour");
  DimensionTable twice = table;
  twice.codes[1].colour = twice.codes[0].colour;
  refuses(good, cam, twice, "another marker's");
  CameraModel bad = cam;
  bad.intrinsics.fx = 0;
  refuses(good, bad, table, "focal");
}

TEST(RigFiles, TablesAndCamerasRoundTripAndBadOnesAreNamed) {
  const Scene s = testing::support_and_lone_box();
  const DimensionTable table = *marker_table_for(s, {2, 0, 1});
  auto back = io::from_proto(io::to_proto(table));
  ASSERT_TRUE(back) << back.error();
  ASSERT_EQ(back->codes.size(), 3u);
  EXPECT_EQ(back->codes[2].colour, table.codes[2].colour);
  EXPECT_EQ(back->codes[2].face, table.codes[2].face);
  EXPECT_EQ(back->codes[2].size, table.codes[2].size);

  v1::DimensionTable m = io::to_proto(table);
  m.mutable_markers(1)->set_face("up");
  EXPECT_NE(io::from_proto(m).error().find("markers[1]: face"), std::string::npos);
  m = io::to_proto(table);
  m.mutable_markers(0)->set_colour("red");
  EXPECT_NE(io::from_proto(m).error().find("#rrggbb"), std::string::npos);
  m = io::to_proto(table);
  m.mutable_markers(0)->clear_density();
  EXPECT_NE(io::from_proto(m).error().find("density is missing"), std::string::npos);

  const CameraModel cam = *scene_camera(s, std::nullopt);
  auto cam_back = io::from_proto(io::to_proto(cam));
  ASSERT_TRUE(cam_back) << cam_back.error();
  EXPECT_TRUE(cam_back->camera.X_WC.isApprox(cam.X_WC, 1e-12));
  v1::CameraInfo ci = io::to_proto(cam);
  ci.mutable_intrinsics()->set_width(0);
  EXPECT_FALSE(io::from_proto(ci));
  ci = io::to_proto(cam);
  ci.mutable_pose()->mutable_orientation()->set_w(2);
  EXPECT_NE(io::from_proto(ci).error().find("unit quaternion"), std::string::npos);
}

}  // namespace
}  // namespace adom
