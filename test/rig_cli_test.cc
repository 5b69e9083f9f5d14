// SPDX-License-Identifier: Apache-2.0
// `adom render`, `adom perceive` and `adom select --knowledge perceived` as scripts use them.

#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "adom/io/png.h"
#include "adom/scene_io.h"
#include "test_utilities/cli_run.h"
#include "test_utilities/scenes.h"

namespace adom {
namespace {

using testing::adom;
using testing::scratch;

std::string fig10b_file() {
  const auto path = scratch() / "fig10b.json";
  EXPECT_TRUE(write_text_file(path.string(), scene_to_json(testing::fig10b_scene())));
  return path.string();
}

const std::string kCamera = " --viewpoint 3,1.5,1.5";

TEST(RigCli, PerceiveWritesTheFramesAndReportsErrorsAgainstTheTruth) {
  const auto dir = scratch() / "perceived";
  std::filesystem::remove_all(dir);
  const auto run = adom("perceive --scene " + fig10b_file() + kCamera + " --out " + dir.string());
  ASSERT_EQ(run.code, 0) << run.err;
  const auto j = nlohmann::json::parse(run.out);
  ASSERT_EQ(j["perceived"].size(), 3u);
  for (const auto& p : j["perceived"]) {
    EXPECT_LT(p["positionError"].get<double>(), 0.05) << p;
    EXPECT_LT(p["orientationError"].get<double>(), 2.0) << p;
  }
  EXPECT_EQ(j["unseen"], nlohmann::json::array({4}));
  const auto colour = io::read_rgb_png((dir / "colour.png").string());
  ASSERT_TRUE(colour) << colour.error();
  EXPECT_EQ(colour->width, 640);
  EXPECT_EQ(colour->height, 480);
  const auto depth = io::read_depth_png((dir / "depth.png").string());
  ASSERT_TRUE(depth) << depth.error();
  // The optical axis aims at the centre of the pile's bounds, which is empty space here, and
  // meets the ground beyond it: from the eye at height 1.5, 1.5 / (1.5 - z_centre) times as far.
  // Pixel (320, 240) is half a pixel off the axis; TUM depth is 5000 units per metre.
  const Eigen::Vector3d eye(3, 1.5, 1.5), c = testing::fig10b_scene().bounds().center();
  const double expected = (c - eye).norm() * 1.5 / (1.5 - c.z()) * 5000;
  EXPECT_NEAR(depth->data[240 * 640 + 320], expected, 0.01 * expected);
  EXPECT_TRUE(io::read_rgb_png((dir / "segmentation.png").string()));
  EXPECT_TRUE(io::read_rgb_png((dir / "depth_colour.png").string()));
  EXPECT_TRUE(std::filesystem::exists(dir / "camera.json"));
  EXPECT_TRUE(std::filesystem::exists(dir / "markers.json"));
}

TEST(RigCli, RenderDrawsTheHighlightedBoxInRed) {
  const auto out = scratch() / "render.png";
  const auto run = adom("render --scene " + fig10b_file() + kCamera +
                        " --highlight 3 --direction 0,0,1 --width 640 --out " + out.string());
  ASSERT_EQ(run.code, 0) << run.err;
  const auto image = io::read_rgb_png(out.string());
  ASSERT_TRUE(image) << image.error();
  EXPECT_EQ(image->height, 480);
  int red = 0;
  for (size_t i = 0; i < image->data.size(); i += 3)
    red += image->data[i] > 120 && image->data[i + 1] < 30 && image->data[i + 2] < 30;
  EXPECT_GT(red, 2000);  // box 3 fills a good part of the picture
}

TEST(RigCli, SelectOnPerceivedKnowledge) {
  const auto run =
      adom("select --scene " + fig10b_file() + kCamera + " --selector kba --knowledge perceived");
  ASSERT_EQ(run.code, 0) << run.err;
  EXPECT_EQ(nlohmann::json::parse(run.out)["selected"], 3);
  const auto noisy = adom("select --scene " + fig10b_file() + kCamera +
                          " --selector kba --knowledge perceived --depth-noise 1.425e-3");
  ASSERT_EQ(noisy.code, 0) << noisy.err;
  EXPECT_EQ(nlohmann::json::parse(noisy.out)["observed"].size(), 3u);
}

TEST(RigCli, BadFlagsExit2WithASentence) {
  const std::string scene = fig10b_file();
  const auto out = (scratch() / "bad.png").string();
  const std::pair<std::string, std::string> cases[] = {
      {"render --scene " + scene + " --highlight 99 --out " + out, "no box 99"},
      {"render --scene " + scene + " --direction 0,0,1 --out " + out, "needs --highlight"},
      {"render --scene " + scene + " --highlight 1 --direction 0,0,0 --out " + out, "non-zero"},
      {"render --scene " + scene + " --viewpoint 1,2 --out " + out, "x,y,z"},
      {"perceive --scene " + scene + " --noise 3 --out " + out, "--noise"},
      {"perceive --scene " + scene + " --inflate 0.5 --out " + out, "inflation"},
      {"perceive --scene " + scene + " --viewpoint 0,0,0.3 --out " + out, "inside box"},
      {"select --scene " + scene + " --selector kba --knowledge seen", "perceived"},
      {"select --scene " + scene + " --selector kba --knowledge perceived --depth-noise -1",
       "depth noise"},
  };
  for (const auto& [args, words] : cases) {
    const auto run = adom(args);
    EXPECT_EQ(run.code, 2) << args << "\n" << run.err;
    EXPECT_NE(run.err.find(words), std::string::npos) << args << "\n" << run.err;
  }
}

}  // namespace
}  // namespace adom
