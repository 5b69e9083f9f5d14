// SPDX-License-Identifier: Apache-2.0
// The kinect camera driver against fakenect, Debian's libfreenect.so that replays a dump folder
// through the same API: ctest starts this program with fakenect first on LD_LIBRARY_PATH, and
// each test in its own process, because fakenect replays one dump a process (its state is
// global and never rewinds). The dumps are written by adom (write_fakenect_frame, adom record
// --format fakenect) from the simulated rig, so the truth is known pixel for pixel.

#include "adom/kinect.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "adom/io/proto.h"
#include "adom/io/rig_files.h"
#include "adom/perception.h"
#include "adom/rig_drivers.h"
#include "adom/scene_io.h"
#include "adom/v1/rig.pb.h"
#include "test_utilities/camera_conformance.h"
#include "test_utilities/cli_run.h"
#include "test_utilities/server_process.h"

namespace adom {
namespace {

namespace fs = std::filesystem;

// Nearer than the conformance suite's kEye (2.9 m, where a disparity step is 27 mm): 1.2-1.7 m
// from the boxes, a Kinect's working distance for a pile on a table.
const Eigen::Vector3d kNear(1.2, 0.8, 1.0);

CameraModel rig_camera(const Eigen::Vector3d& eye = kNear) { return *scene_camera(pile(), eye); }

Frame exact_frame(const Eigen::Vector3d& eye = kNear) {
  const DimensionTable table = *marker_table_for(pile(), eye);
  Frame f = render_frame(pile(), rig_camera(eye), &table);
  f.timestamp = 1.5;
  return f;
}

// The settings that place the driver's camera where the simulated rig's is.
DriverSettings rig_settings(const Eigen::Vector3d& eye = kNear) {
  return kinect_placement(rig_camera(eye));
}

// A new dump folder holding `frames` copies of the exact frame, named in FAKENECT_PATH.
fs::path replay(const std::string& name, int frames = 1, const Eigen::Vector3d& eye = kNear) {
  const fs::path dir = testing::scratch() / name;
  fs::remove_all(dir);
  Frame f = exact_frame(eye);
  for (int k = 0; k < frames; ++k, f.timestamp += 1 / 30.0)
    EXPECT_TRUE(write_fakenect_frame(dir.string(), f, k));
  setenv("FAKENECT_PATH", dir.c_str(), 1);
  return dir;
}

Result<std::unique_ptr<Camera>> open_kinect(DriverSettings settings = rig_settings()) {
  return builtin_rig_drivers().cameras.find("kinect")->open(settings);
}

TEST(KinectFormat, DisparityRoundTripsWithinHalfAStep) {
  // Hand-computed: disparity 800 is 1 / (3.3309495161 - 0.0030711016 * 800) = 1.1742 m.
  EXPECT_NEAR(kinect_depth(800), 1.0 / (3.3309495161 - 0.0030711016 * 800), 1e-6);
  EXPECT_EQ(kinect_depth(kKinectNoDisparity), 0.0f);
  EXPECT_EQ(kinect_disparity(0.0f), kKinectNoDisparity);
  EXPECT_EQ(kinect_disparity(0.3f), kKinectNoDisparity);  // nearer than the sensor sees
  EXPECT_EQ(kinect_disparity(12.0f), kKinectNoDisparity);
  for (double z = 0.45; z < 9.5; z *= 1.013) {
    const double back = kinect_depth(kinect_disparity(static_cast<float>(z)));
    EXPECT_LE(std::abs(back - z), kinect_depth_error(z) + 1e-6) << z;
  }
  // The step grows as z squared: about 3 mm at 1 m, 7 mm at 1.5 m apart... halved.
  EXPECT_NEAR(kinect_depth_error(1.0), 0.5 * 0.0030711016 * 1.0, 0.2e-3);
  EXPECT_NEAR(kinect_depth_error(3.0), 0.5 * 0.0030711016 * 9.0, 1e-3);
}

TEST(KinectReplay, FramesEqualTheSimulatedRigsWithinTheDisparityStep) {
  replay("equal");
  auto camera = open_kinect();
  ASSERT_TRUE(camera) << camera.error();
  auto frame = (*camera)->grab();
  ASSERT_TRUE(frame) << frame.error();
  const Frame truth = exact_frame();
  EXPECT_EQ(frame->rgb, truth.rgb);
  ASSERT_EQ(frame->depth.size(), truth.depth.size());
  int measured = 0;
  for (size_t i = 0; i < truth.depth.size(); ++i) {
    if (truth.depth[i] == 0) {
      EXPECT_EQ(frame->depth[i], 0.0f);
      continue;
    }
    ASSERT_LE(std::abs(frame->depth[i] - truth.depth[i]), kinect_depth_error(truth.depth[i]) + 1e-6)
        << i;
    ++measured;
  }
  EXPECT_GT(measured, 100000);
  EXPECT_NEAR(frame->timestamp, 1.5, 1 / kKinectClockHz);
}

TEST(KinectReplay, PerceivedPosesEqualTheSimulatedRigsWithinTheBound) {
  replay("poses");
  auto camera = open_kinect();
  ASSERT_TRUE(camera) << camera.error();
  const DimensionTable table = *marker_table_for(pile(), kNear);
  auto frame = (*camera)->grab();
  ASSERT_TRUE(frame) << frame.error();
  const auto replayed = perceive(*frame, (*camera)->model(), table);
  const auto direct = perceive(exact_frame(), rig_camera(), table);
  ASSERT_TRUE(replayed && direct);
  ASSERT_EQ(replayed->boxes.size(), 3u);
  ASSERT_EQ(direct->boxes.size(), 3u);
  // The bound: a box's depths move by at most half a disparity step e (kinect_depth_error at its
  // distance), so its centre by at most e, and a face plane fitted across its smallest side s
  // tilts by at most one step over it, 2 e / s. Measured: centres 0.008-0.07 mm, tilts 0.003-
  // 0.021 rad against bounds of 0.014-0.024 rad.
  for (size_t i = 0; i < 3; ++i) {
    const Box& a = replayed->boxes[i].box;
    const Box& b = direct->boxes[i].box;
    ASSERT_EQ(a.id, b.id);
    const double e = kinect_depth_error((b.position - kNear).norm());
    EXPECT_LT((a.position - b.position).norm(), e) << a.id;
    EXPECT_LT(box_orientation_error(b, a.orientation), 2 * e / b.size.minCoeff()) << a.id;
  }
}

TEST(KinectReplay, TheEndOfTheDumpIsUnavailableNotACrash) {
  replay("end", 2);
  auto camera = open_kinect();
  ASSERT_TRUE(camera) << camera.error();
  auto first = (*camera)->grab();
  auto second = (*camera)->grab();
  ASSERT_TRUE(first && second);
  EXPECT_NEAR(second->timestamp - first->timestamp, 1 / 30.0, 2 / kKinectClockHz);
  auto third = (*camera)->grab();
  ASSERT_FALSE(third);
  EXPECT_EQ(third.code(), ErrorCode::kUnavailable);
}

TEST(KinectReplay, OneReplayAProcessAndOneSessionADevice) {
  replay("once");
  auto camera = open_kinect();
  ASSERT_TRUE(camera) << camera.error();
  auto again = open_kinect();
  ASSERT_FALSE(again);
  EXPECT_EQ(again.code(), ErrorCode::kFailedPrecondition);
  EXPECT_NE(again.error().find("one dump a process"), std::string::npos) << again.error();
}

TEST(KinectReplay, ADeviceIndexThatDoesNotExistIsRefused) {
  replay("index");
  DriverSettings s = rig_settings();
  s["index"] = "3";
  auto camera = open_kinect(s);
  ASSERT_FALSE(camera);
  EXPECT_EQ(camera.code(), ErrorCode::kNotFound);
  EXPECT_NE(camera.error().find("no Kinect at index 3 (1 found)"), std::string::npos)
      << camera.error();
}

TEST(KinectReplay, AMissingDumpIsRefusedBeforeFakenectEndsTheProcess) {
  setenv("FAKENECT_PATH", (testing::scratch() / "no-such-dump").c_str(), 1);
  auto camera = open_kinect();
  ASSERT_FALSE(camera);
  EXPECT_EQ(camera.code(), ErrorCode::kNotFound);
  EXPECT_NE(camera.error().find("has no INDEX.txt"), std::string::npos) << camera.error();
}

TEST(KinectReplay, NoFakenectPathIsRefused) {
  unsetenv("FAKENECT_PATH");
  auto camera = open_kinect();
  ASSERT_FALSE(camera);
  EXPECT_NE(camera.error().find("FAKENECT_PATH"), std::string::npos) << camera.error();
}

TEST(KinectReplay, ATruncatedDumpIsRefused) {
  const fs::path dir = replay("truncated");
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename().string().rfind("d-", 0) == 0) fs::resize_file(e.path(), 1000);
  auto camera = open_kinect();
  ASSERT_FALSE(camera);
  EXPECT_NE(camera.error().find("bytes, not the header and the 614400 of a frame"),
            std::string::npos)
      << camera.error();
}

TEST(KinectReplay, ADumpOfAnotherResolutionIsRefused) {
  const fs::path dir = testing::scratch() / "small";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "INDEX.txt") << "d-1.0-60-0.pgm\nr-1.0-60-0.ppm\n";
  std::ofstream(dir / "d-1.0-60-0.pgm", std::ios::binary) << "P5 320 240 65535\n"
                                                          << std::string(320 * 240 * 2, '\0');
  std::ofstream(dir / "r-1.0-60-0.ppm", std::ios::binary) << "P6 320 240 255\n"
                                                          << std::string(320 * 240 * 3, '\0');
  setenv("FAKENECT_PATH", dir.c_str(), 1);
  auto camera = open_kinect();
  ASSERT_FALSE(camera);
  EXPECT_NE(camera.error().find("is 320x240; the Kinect's frames are 640x480"), std::string::npos)
      << camera.error();
}

TEST(KinectSettings, BadSettingsAreRefusedWithTheirName) {
  replay("settings");
  const std::vector<std::pair<DriverSettings, std::string>> cases{
      {{}, "say where the camera is"},
      {{{"pose", "1,2,3,1,0,0,0"}, {"colour", "red"}}, "no setting 'colour'"},
      {{{"pose", "1,2,3,1,0,0"}}, "takes 7 numbers, not 6"},
      {{{"pose", "1,2,nan,1,0,0,0"}}, "not a finite number"},
      {{{"pose", "1,2,3,2,0,0,0"}}, "unit length"},
      {{{"eye", "2,1,1"}}, "eye needs target"},
      {{{"eye", "1,1,1"}, {"target", "1,1,1"}}, "kinect:"},
      {{{"pose", "1,2,3,1,0,0,0"}, {"index", "-1"}}, "device number 0-15"},
      {{{"pose", "1,2,3,1,0,0,0"}, {"fx", "-5"}}, "kinect:"},
      {{{"pose", "1,2,3,1,0,0,0"}, {"depth", "registered"}}, "fakenect replays 11-bit"},
      {{{"pose", "1,2,3,1,0,0,0"}, {"depth", "inches"}}, "registered or disparity"},
      {{{"pose", "1,2,3,1,0,0,0"}, {"timeout", "0"}}, "timeout is 0-60 s"},
      {{{"pose", "1,2,3,1,0,0,0,"}}, "'' is not a finite number"},
      {{{"pose", std::string("1,2,3,1,0,0,0\0,9", 17)}}, "is not a finite number"},
      {{{"pose", "1,2,3,1,0,0,0"}, {"serial", std::string(1 << 20, 'A') + "\n[forged] x"}},
       "serial is 1-32 letters and digits"},
      {{{"pose", "1,2,3,1,0,0,0"}, {"serial", "A0036\x1b[2J"}}, "serial is 1-32 letters"},
  };
  for (const auto& [settings, expected] : cases) {
    auto camera = open_kinect(settings);
    ASSERT_FALSE(camera) << expected;
    EXPECT_EQ(camera.code(), ErrorCode::kInvalidArgument) << camera.error();
    EXPECT_NE(camera.error().find(expected), std::string::npos) << camera.error();
    EXPECT_LT(camera.error().size(), 300u) << "a setting's value is quoted short";
  }
  // None of them opened the replay: a good open still can.
  EXPECT_TRUE(open_kinect());
}

// The CLI end to end: the simulated rig recorded as a fakenect dump, then perceived through the
// kinect driver with the dump's camera.json and markers.json, against the truth.
TEST(KinectCli, RecordAFakenectDumpThenPerceiveItThroughTheDriver) {
  const fs::path dir = testing::scratch() / "cli";
  fs::remove_all(dir);
  const fs::path scene = testing::scratch() / "pile.json";
  ASSERT_TRUE(write_text_file(scene.string(), scene_to_json(pile())));
  const std::string eye = " --viewpoint 1.2,0.8,1";
  auto rec = testing::adom("record --format fakenect --scene " + scene.string() + eye +
                           " --frames 2 --out " + (dir / "dump").string());
  ASSERT_EQ(rec.code, 0) << rec.err;
  setenv("FAKENECT_PATH", (dir / "dump").c_str(), 1);
  auto seen = testing::adom("perceive --camera kinect --calibration " +
                            (dir / "dump/camera.json").string() + " --markers " +
                            (dir / "dump/markers.json").string() + " --scene " + scene.string() +
                            " --out " + (dir / "seen").string());
  ASSERT_EQ(seen.code, 0) << seen.err;
  v1::PerceptionReport report;
  ASSERT_TRUE(io::parse_json(seen.out, report)) << seen.out;
  ASSERT_EQ(report.perceived_size(), 3);
  for (const auto& o : report.perceived()) {
    // Against the truth: perception's own error on exact frames (up to 0.042 rad here) plus the
    // disparity's (the bound above, up to 0.024 rad).
    EXPECT_LT(o.position_error(), 0.01) << o.id();
    EXPECT_LT(o.orientation_error(), 0.042 + 0.024) << o.id();
  }
  // A driver's frames recorded as a TUM recording (fakenect's one replay a process: a new one).
  auto tum =
      testing::adom("record --camera kinect --calibration " + (dir / "dump/camera.json").string() +
                    " --frames 5 --out " + (dir / "tum").string());
  ASSERT_EQ(tum.code, 0) << tum.err;
  EXPECT_NE(tum.err.find("2 frames written, the source has no more"), std::string::npos) << tum.err;
  std::ifstream associations(dir / "tum/associations.txt");
  int lines = 0;
  for (std::string line; std::getline(associations, line);) lines += !line.empty();
  EXPECT_EQ(lines, 2);
  auto unknown =
      testing::adom("perceive --camera kinekt --markers m.json --out " + (dir / "x").string());
  EXPECT_EQ(unknown.code, 2);
  EXPECT_NE(unknown.err.find("no camera driver 'kinekt' (this program has: kinect)"),
            std::string::npos)
      << unknown.err;
}

// A hardware session on the kinect driver, asked for by adom-client: the server sees the
// replayed pile's three boxes; a clearing with the replay arm, which moves nothing, is refused
// before its first removal (it once re-picked a "removed" box until the dump ran out).
TEST(KinectServer, AClientsHardwareSessionSeesThePileThroughTheDriver) {
  const fs::path dir = replay("server");
  ASSERT_TRUE(write_text_file((dir / "markers.json").string(),
                              io::to_json(io::to_proto(*marker_table_for(pile(), kNear)))));
  const std::string log = (dir / "server.log").string();
  const testing::Child server = testing::spawn_server({"--log-level", "info"}, log);
  ASSERT_GT(server.port, 0);
  const std::string client =
      std::string(ADOM_CLIENT) + " --server 127.0.0.1:" + std::to_string(server.port) + " ";
  const auto info = testing::run(client + "info");
  EXPECT_NE(info.out.find("\"kinect\""), std::string::npos) << info.out;
  const auto made =
      testing::run(client + "create --backend hardware --driver kinect --driver-param pose=" +
                   rig_settings().at("pose") + " --table " + (dir / "markers.json").string());
  ASSERT_EQ(made.code, 0) << made.err;
  const std::string id = made.out.substr(0, made.out.find_last_not_of("\n") + 1);
  const auto seen = testing::run(client + "observe --session " + id);
  EXPECT_EQ(seen.code, 0) << seen.err;
  int boxes = 0;
  for (size_t at = 0; (at = seen.out.find("\"visibleVertices\"", at)) != std::string::npos; ++at)
    ++boxes;
  EXPECT_EQ(boxes, 3) << seen.out;
  const auto cleared = testing::run(client + "clear --session " + id);
  EXPECT_EQ(cleared.code, 2) << cleared.out << cleared.err;
  EXPECT_NE(cleared.err.find("arm moves nothing"), std::string::npos) << cleared.err;
  EXPECT_EQ(cleared.out.find("step 1:"), std::string::npos) << cleared.out;
  const auto bad =
      testing::run(client +
                   "create --backend hardware --driver kinect --driver-param colour=red "
                   "--table " +
                   (dir / "markers.json").string());
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("no setting 'colour'"), std::string::npos) << bad.err;
  // Settings shaped to forge log lines are refused before any device is looked for.
  const auto forged = testing::run(
      client + "create --backend hardware --driver kinect --driver-param pose=" +
      rig_settings().at("pose") + " --driver-param 'serial=" + std::string(100000, 'A') +
      "\n[forged] rpc=Fake' --table " + (dir / "markers.json").string());
  EXPECT_EQ(forged.code, 2) << forged.err;
  EXPECT_NE(forged.err.find("serial is 1-32 letters and digits"), std::string::npos) << forged.err;
  kill(server.pid, SIGTERM);
  double seconds = 0;
  EXPECT_EQ(testing::wait_exit(server.pid, 30, seconds), 0);
  // Every line of the server's output is the logger's, and none is long.
  std::ifstream lines(log);
  int n = 0;
  for (std::string line; std::getline(lines, line); ++n) {
    EXPECT_LE(line.size(), 2200u) << line.substr(0, 200);
    EXPECT_EQ(line.rfind("[20", 0), 0u) << "not written by the logger: " << line.substr(0, 200);
  }
  EXPECT_GT(n, 3);
}

std::vector<CameraCase> kinect_cameras() {
  return {{"kinect_fakenect",
           [] {
             replay("conformance", 1, kEye);
             return std::move(open_kinect(rig_settings(kEye))).value();
           },
           [](double z) { return 1e-3 + 1.3 * kinect_depth_error(z); }}};
}

INSTANTIATE_TEST_SUITE_P(Kinect, CameraConformance, ::testing::ValuesIn(kinect_cameras()),
                         [](const auto& info) { return info.param.name; });

}  // namespace
}  // namespace adom
