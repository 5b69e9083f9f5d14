// SPDX-License-Identifier: Apache-2.0
// `adom render`, `adom perceive` and `adom select --knowledge perceived` as scripts use them.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "adom/io/png.h"
#include "adom/io/rig_files.h"
#include "adom/kinect.h"
#include "adom/perception.h"
#include "adom/recorded_camera.h"
#include "adom/render.h"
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
  // The frame, then below it the strip that lists the unseen boxes (it covers none of the frame):
  // the frame's rows are the dimmed frame's, not the strip's pale grey.
  const auto segmented = io::read_rgb_png((dir / "segmentation.png").string());
  ASSERT_TRUE(segmented) << segmented.error();
  EXPECT_EQ(segmented->width, 640);
  EXPECT_GT(segmented->height, 480);
  EXPECT_LT(segmented->height, 480 + 60);
  const size_t last_frame_row = 479 * 640 * 3, strip_row = (segmented->height - 1) * 640 * 3;
  EXPECT_LT(segmented->data[last_frame_row], 200);  // dimmed to a third: at most 85
  EXPECT_GT(segmented->data[strip_row], 200);       // the pale strip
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

// adom record: the simulated rig's frames as a recording a hardware session replays. Three
// noisy frames 1/30 s apart, then nothing; each the rendering with its own noise seed (depth to
// the format's 0.2 mm); perceived with the recording's own markers.json, the boxes are where
// perception puts them on the frame rendered directly. A folder that holds a recording is
// refused.
TEST(RigCli, RecordWritesFramesARecordedRigReplays) {
  const auto dir = scratch() / "recording";
  std::filesystem::remove_all(dir);
  const std::string args = "record --scene " + fig10b_file() + kCamera +
                           " --noise 1 --noise-seed 5 --frames 3 --out " + dir.string();
  const auto run = adom(args);
  ASSERT_EQ(run.code, 0) << run.err;
  auto replay = open_recorded_camera(dir.string());
  ASSERT_TRUE(replay) << replay.error();
  const auto table = io::load_dimension_table((dir / "markers.json").string());
  ASSERT_TRUE(table) << table.error();
  const Scene truth = testing::fig10b_scene();
  const CameraModel camera = *scene_camera(truth, Eigen::Vector3d(3, 1.5, 1.5));
  for (int k = 0; k < 3; ++k) {
    auto frame = (*replay)->grab();
    ASSERT_TRUE(frame) << frame.error();
    EXPECT_NEAR(frame->timestamp, k / 30.0, 1e-6);  // associations.txt keeps microseconds
    RenderOptions r;
    r.depth_noise = kKinectDepthNoise;
    r.noise_seed = 5 + k;
    Frame direct = render_frame(truth, camera, &*table, r);
    direct.depth = io::depth_from_tum(io::depth_to_tum(direct.depth));
    EXPECT_EQ(frame->rgb, direct.rgb);
    EXPECT_EQ(frame->depth, direct.depth) << "frame " << k;
    if (k > 0) continue;
    const Perception a = *perceive(direct, camera, *table);
    const Perception b = *perceive(*frame, (*replay)->model(), *table);
    ASSERT_EQ(a.boxes.size(), 3u);
    ASSERT_EQ(b.boxes.size(), 3u);
    for (size_t i = 0; i < a.boxes.size(); ++i)
      EXPECT_TRUE(a.boxes[i].box.position.isApprox(b.boxes[i].box.position, 1e-9));
  }
  EXPECT_FALSE((*replay)->grab());
  const auto again = adom(args);
  EXPECT_EQ(again.code, 2);
  EXPECT_NE(again.err.find("exists already; give a new folder"), std::string::npos) << again.err;
}

// record never writes where --out does not name a new folder: an existing (empty) folder, an
// empty path, a link that loops, a name too long for the file system. Each is exit 2 with our
// sentence, and nothing is written.
TEST(RigCli, RecordRefusesAnOutThatIsNotANewFolder) {
  namespace fs = std::filesystem;
  const auto dir = scratch() / "record-out";
  fs::remove_all(dir);
  fs::create_directories(dir / "existing");
  fs::create_symlink(dir / "loop", dir / "loop");
  const std::string args = "record --scene " + fig10b_file() + kCamera + " --frames 1 --out ";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {(dir / "existing").string(), "exists already; give a new folder"},
      {"''", "--out needs the name of a new folder"},
      {(dir / "loop").string(), "exists already"},
      {(dir / std::string(300, 'n')).string(), "cannot make the folder"},
  };
  for (const auto& [out, sentence] : cases) {
    const auto run = adom(args + out);
    EXPECT_EQ(run.code, 2) << out << ": " << run.err;
    EXPECT_NE(run.err.find(sentence), std::string::npos) << run.err;
    EXPECT_EQ(run.err.find("filesystem error"), std::string::npos) << run.err;
  }
  EXPECT_TRUE(fs::is_empty(dir / "existing"));
  EXPECT_FALSE(fs::exists(fs::current_path() / "camera.json"));
  fs::remove_all(dir);
}

// adom record from a recording: a copy frame for frame (TUM to TUM), and a fakenect dump whose
// disparity gives back each depth within half a step (kinect.h) and whose colour is exact.
TEST(RigCli, RecordCopiesARecordingAsTumAndAsAFakenectDump) {
  const auto dir = scratch() / "rerecord";
  std::filesystem::remove_all(dir);
  ASSERT_EQ(adom("record --scene " + fig10b_file() + kCamera + " --noise 1 --frames 2 --out " +
                 (dir / "first").string())
                .code,
            0);
  const auto copy = adom("record --recording " + (dir / "first").string() + " --frames 2 --out " +
                         (dir / "copy").string());
  ASSERT_EQ(copy.code, 0) << copy.err;
  EXPECT_TRUE(std::filesystem::exists(dir / "copy/markers.json"));  // the recording's own
  // Relative folders, as a user types them.
  for (const std::string from : {"first", "./first"}) {
    const auto relative =
        testing::run("cd " + dir.string() + " && " + ADOM_CLI + " record --recording " + from +
                     " --frames 2 --out rel-" + std::to_string(from.size()));
    EXPECT_EQ(relative.code, 0) << from << ": " << relative.err;
  }
  const auto dump = adom("record --recording " + (dir / "first").string() +
                         " --format fakenect --frames 2 --out " + (dir / "dump").string());
  ASSERT_EQ(dump.code, 0) << dump.err;
  EXPECT_EQ(*check_fakenect_dump((dir / "dump").string()), 2);
  auto first = open_recorded_camera((dir / "first").string());
  auto second = open_recorded_camera((dir / "copy").string());
  ASSERT_TRUE(first && second);
  std::ifstream index(dir / "dump/INDEX.txt");
  for (int k = 0; k < 2; ++k) {
    auto a = (*first)->grab();
    auto b = (*second)->grab();
    ASSERT_TRUE(a && b);
    EXPECT_EQ(a->rgb, b->rgb);
    EXPECT_EQ(a->depth, b->depth);
    EXPECT_EQ(a->timestamp, b->timestamp);
    // The dump's pair k, read back by hand: header line, then the raw bytes.
    std::string depth_name, colour_name;
    std::getline(index, depth_name);
    std::getline(index, colour_name);
    std::ifstream d(dir / "dump" / depth_name, std::ios::binary), c(dir / "dump" / colour_name);
    std::string header;
    std::getline(d, header);
    EXPECT_EQ(header, "P5 640 480 65535");
    std::vector<uint16_t> disparity(a->depth.size());
    d.read(reinterpret_cast<char*>(disparity.data()), disparity.size() * 2);
    std::getline(c, header);
    std::vector<uint8_t> rgb(a->rgb.size());
    c.read(reinterpret_cast<char*>(rgb.data()), rgb.size());
    EXPECT_EQ(rgb, a->rgb);
    for (size_t i = 0; i < disparity.size(); ++i)
      if (a->depth[i] >= 0.4f && a->depth[i] <= 10.0f)
        ASSERT_LE(std::abs(kinect_depth(disparity[i]) - a->depth[i]),
                  kinect_depth_error(a->depth[i]) + 1e-6);
      else
        ASSERT_EQ(disparity[i], kKinectNoDisparity);
  }
  const auto both = adom("record --scene " + fig10b_file() + " --recording " +
                         (dir / "first").string() + " --out " + (dir / "x").string());
  EXPECT_EQ(both.code, 2);
  EXPECT_NE(both.err.find("one of them"), std::string::npos) << both.err;
  const auto format =
      adom("record --scene " + fig10b_file() + " --format png --out " + (dir / "y").string());
  EXPECT_EQ(format.code, 2);
  EXPECT_NE(format.err.find("--format is tum"), std::string::npos) << format.err;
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
      {"select --scene " + scene + " --selector kba --knowledge perceived --uncertainty-pixels -1",
       "uncertainty_pixels must be in [0, 1e6]"},
      {"experiment --piles 1 --knowledge perceived --uncertainty-pixels -1 --out " + out + ".d",
       "uncertainty_pixels must be in [0, 1e6]"},
  };
  for (const auto& [args, words] : cases) {
    const auto run = adom(args);
    EXPECT_EQ(run.code, 2) << args << "\n" << run.err;
    EXPECT_NE(run.err.find(words), std::string::npos) << args << "\n" << run.err;
  }
}

}  // namespace
}  // namespace adom
