// SPDX-License-Identifier: Apache-2.0
// Pictures for people (adom render): the highlight no palette box can be mistaken for, the
// ground's shadows that show a floating box, a framing without an empty band, and the caption.

#include "adom/picture.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "adom/io/png.h"
#include "adom/markers.h"
#include "adom/perception.h"
#include "adom/render.h"
#include "adom/scene_io.h"
#include "test_utilities/cli_run.h"
#include "test_utilities/scenes.h"

namespace adom {
namespace {

using testing::aligned_box;

// Every pale palette colour has all channels >= 140; the highlight's stripes (red 235,25,25 and
// dark 40,20,20) have channels far below it, so no box of the palette is drawn like them.
TEST(Picture, NoPaletteColourIsNearTheHighlightsStripes) {
  for (int k = 0; k < kPaletteSize; ++k) {
    const Rgb c = illustration_colour(k);
    EXPECT_GE(*std::min_element(c.begin(), c.end()), 140) << k;
  }
}

Frame illustration(const Scene& s, const CameraModel& camera, std::optional<int> highlight = {}) {
  RenderOptions o;
  o.illustration = true;
  o.highlight = highlight;
  return render_frame(s, camera, nullptr, o);
}

double brightness(const Frame& f, const CameraModel& camera, const Eigen::Vector3d& world) {
  const Eigen::Vector3d q = camera.X_WC.inverse() * world;
  const int u =
      static_cast<int>(std::lround(camera.intrinsics.fx * q.x() / q.z() + camera.intrinsics.cx));
  const int v =
      static_cast<int>(std::lround(camera.intrinsics.fy * q.y() / q.z() + camera.intrinsics.cy));
  const size_t i = 3 * (static_cast<size_t>(v) * f.width + u);
  return f.rgb[i] + f.rgb[i + 1] + f.rgb[i + 2];
}

// A 0.2 m cube floating 1 m above the ground at (0.25, 0.25): straight below it, inside the
// same 0.5 m checker square as a point beside it, the ground is darker by the shadow's 0.55;
// the point beside it is not in shadow. Both ground points are seen (render_ids: 0).
TEST(Picture, AFloatingBoxCastsItsShadowStraightDownApartFromIt) {
  Scene s;
  s.boxes.push_back(aligned_box(1, {0.2, 0.2, 0.2}, 0.25, 0.25, 1.0));
  s.boxes.push_back(aligned_box(2, {0.3, 0.3, 0.3}, -1.0, 0.0, 0.0));  // gives the scene extent
  const CameraModel camera = framing(*scene_camera(s, Eigen::Vector3d(3, 2, 2.5)), s);
  const Frame f = illustration(s, camera);
  const auto ids = render_ids(s, camera);
  const Eigen::Vector3d below(0.25, 0.25, 0), beside(0.45, 0.05, 0);
  for (const Eigen::Vector3d& p : {below, beside}) {
    const Eigen::Vector3d q = camera.X_WC.inverse() * p;
    const int u =
        static_cast<int>(std::lround(camera.intrinsics.fx * q.x() / q.z() + camera.intrinsics.cx));
    const int v =
        static_cast<int>(std::lround(camera.intrinsics.fy * q.y() / q.z() + camera.intrinsics.cy));
    ASSERT_TRUE(u >= 0 && u < f.width && v >= 0 && v < f.height) << u << " " << v;
    ASSERT_EQ(ids[static_cast<size_t>(v) * f.width + u], 0) << p.transpose();
  }
  EXPECT_NEAR(brightness(f, camera, below) / brightness(f, camera, beside), 0.55, 0.05);
}

// Framed on the pile, nothing of the picture is left black (the sky is pale) and the pile sits
// in the middle: no empty band along one edge.
TEST(Picture, TheFramedPileIsCentredWithNoDeadBand) {
  const Scene s = testing::fig10b_scene();
  Intrinsics k;
  k.width = 640, k.height = 480, k.cx = 319.5, k.cy = 239.5;
  const CameraModel camera = framing(*scene_camera(s, Eigen::Vector3d(3, 1.5, 1.5), k), s);
  const Frame f = illustration(s, camera);
  for (size_t i = 0; i < f.rgb.size(); i += 3)
    ASSERT_GT(f.rgb[i] + f.rgb[i + 1] + f.rgb[i + 2], 0) << "a black pixel at " << i / 3;
  const auto ids = render_ids(s, camera);
  int top = f.height, bottom = -1, left = f.width, right = -1;
  for (int v = 0; v < f.height; ++v)
    for (int u = 0; u < f.width; ++u)
      if (ids[static_cast<size_t>(v) * f.width + u] > 0)
        top = std::min(top, v), bottom = std::max(bottom, v), left = std::min(left, u),
        right = std::max(right, u);
  // Centred (equal margins within a tenth of the picture) and filling about 80% (the boxes and
  // their shadows: the boxes alone a little less) of the tighter dimension.
  const double margin_v = top - (f.height - 1 - bottom), margin_u = left - (f.width - 1 - right);
  EXPECT_LT(std::abs(margin_v), 0.1 * f.height) << "top " << top << ", bottom " << bottom;
  EXPECT_LT(std::abs(margin_u), 0.1 * f.width) << "left " << left << ", right " << right;
  const double filled =
      std::max((right - left) / double(f.width), (bottom - top) / double(f.height));
  EXPECT_GT(filled, 0.65);
  EXPECT_LT(filled, 0.85);
}

// The depth picture for people: the nearest return bluest, the farthest reddest, no return
// black (the sky above the horizon, beyond the 10 m range).
TEST(Picture, TheDepthPictureRunsBlueNearToRedFarAndBlackWhereNothingReturns) {
  const Scene s = testing::fig10b_scene();
  const CameraModel camera = *scene_camera(s, Eigen::Vector3d(3, 1.5, 1.5));
  const Frame f = render_frame(s, camera, nullptr);
  const std::vector<uint8_t> rgb = depth_picture(f);
  ASSERT_EQ(rgb.size(), f.depth.size() * 3);
  size_t near = 0, far = 0, none = 0;
  bool any_none = false;
  for (size_t i = 0; i < f.depth.size(); ++i) {
    if (!(f.depth[i] > 0)) {
      none = i, any_none = true;
      continue;
    }
    if (f.depth[i] < f.depth[near] || !(f.depth[near] > 0)) near = i;
    if (f.depth[i] > f.depth[far]) far = i;
  }
  ASSERT_TRUE(any_none);
  EXPECT_EQ(rgb[3 * none] + rgb[3 * none + 1] + rgb[3 * none + 2], 0);
  EXPECT_GT(rgb[3 * near + 2], rgb[3 * near]);  // blue over red
  EXPECT_GT(rgb[3 * far], rgb[3 * far + 2]);    // red over blue
}

// Scaled to the pile, not to the floor and the horizon: the pile's nearer pixels are blue and its
// farther ones red, where a scale from the nearest to the farthest return of the whole frame
// would paint the whole pile within a few shades.
TEST(Picture, TheDepthPictureSpreadsItsScaleOverThePile) {
  const Scene s = testing::fig10b_scene();
  const Eigen::Vector3d eye(3, 1.5, 1.5);
  const CameraModel camera = *scene_camera(s, eye);
  const DimensionTable table = *marker_table_for(s, eye);
  const Frame f = render_frame(s, camera, &table);
  const auto seen = perceive(f, camera, table);
  ASSERT_TRUE(seen) << seen.error();
  std::vector<std::pair<float, size_t>> pile;
  for (size_t i = 0; i < f.depth.size(); ++i)
    if (seen->label[i] >= 0 && f.depth[i] > 0) pile.emplace_back(f.depth[i], i);
  ASSERT_GT(pile.size(), 1000u);
  std::sort(pile.begin(), pile.end());
  const size_t nearer = pile[pile.size() / 20].second, farther = pile[pile.size() * 19 / 20].second;
  const std::vector<uint8_t> rgb = depth_picture(f, &seen->label);
  EXPECT_GT(rgb[3 * nearer + 2], rgb[3 * nearer] + 60) << "the pile's near side is blue";
  EXPECT_GT(rgb[3 * farther], rgb[3 * farther + 2] + 60) << "the pile's far side is red";
}

// adom render --selector: the selector's pick is drawn striped (both stripe colours on it) and a
// caption strip, pale with dark text, runs along the bottom.
TEST(Picture, RenderWithASelectorStripesItsPickAndCaptionsIt) {
  const auto scene = testing::scratch() / "fig10b_picture.json";
  ASSERT_TRUE(write_text_file(scene.string(), scene_to_json(testing::fig10b_scene())));
  const auto out = testing::scratch() / "picked.png";
  const auto run =
      testing::adom("render --scene " + scene.string() +
                    " --viewpoint 3,1.5,1.5 --selector kba --width 640 --out " + out.string());
  ASSERT_EQ(run.code, 0) << run.err;
  const auto image = io::read_rgb_png(out.string());
  ASSERT_TRUE(image) << image.error();
  int red = 0, dark = 0;
  for (size_t i = 0; i < image->data.size(); i += 3) {
    const uint8_t r = image->data[i], g = image->data[i + 1], b = image->data[i + 2];
    red += r > 120 && g < 30 && b < 30;
    dark += r < 45 && g < 25 && b < 25 && r > g;
  }
  EXPECT_GT(red, 500);
  EXPECT_GT(dark, 500);
  int pale = 0, ink = 0;
  for (int v = image->height - 12; v < image->height; ++v)
    for (int u = 0; u < 300; ++u) {
      const size_t i = 3 * (static_cast<size_t>(v) * image->width + u);
      const int sum = image->data[i] + image->data[i + 1] + image->data[i + 2];
      pale += sum > 600, ink += sum < 200;
    }
  EXPECT_GT(pale, 1000);  // the strip
  EXPECT_GT(ink, 50);     // its text
  const auto both = testing::adom("render --scene " + scene.string() +
                                  " --selector kba --highlight 1 --out " + out.string());
  EXPECT_EQ(both.code, 2);
  EXPECT_NE(both.err.find("drop --highlight"), std::string::npos) << both.err;
}

}  // namespace
}  // namespace adom
