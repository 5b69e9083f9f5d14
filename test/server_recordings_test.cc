// SPDX-License-Identifier: Apache-2.0
// Recorded frames from hostile folders, against the adom-server binary: PNG headers that promise
// more than the camera's intrinsics are refused before any pixel buffer is allocated (the
// server's peak memory stays under 300 MB), frames over the session budget are refused, and
// nothing a recording names may lead outside --recordings-dir, by a symbolic link or an
// absolute entry.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "adom/io/png.h"
#include "adom/io/rig_files.h"
#include "adom/recorded_camera.h"
#include "adom/render.h"
#include "adom/rig.h"
#include "adom/scene_io.h"
#include "test_utilities/cli_run.h"
#include "test_utilities/scenes.h"
#include "test_utilities/server_process.h"
#include "test_utilities/test_server.h"

namespace adom {
namespace {

namespace fs = std::filesystem;
using grpc::StatusCode;
using testing::rpc;
using Stub = v1::PileService::Stub;

const Eigen::Vector3d kEye(2.5, 1.0, 1.5);

// CRC-32 of PNG chunks (ISO 3309), written out here so the test shares nothing with libpng.
uint32_t crc32(const std::string& bytes) {
  uint32_t c = 0xffffffffu;
  for (unsigned char b : bytes) {
    c ^= b;
    for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xedb88320u & (0u - (c & 1u)));
  }
  return c ^ 0xffffffffu;
}

std::string be32(uint32_t v) {
  return {static_cast<char>(v >> 24), static_cast<char>(v >> 16), static_cast<char>(v >> 8),
          static_cast<char>(v)};
}

// A PNG whose header says width x height (8-bit RGB or 16-bit grey) followed by a little
// deflate data and no end: what a lying or truncated file looks like to a decoder.
void write_lying_png(const fs::path& path, uint32_t width, uint32_t height, bool depth) {
  std::string ihdr = "IHDR" + be32(width) + be32(height);
  ihdr += depth ? std::string{16, 0, 0, 0, 0} : std::string{8, 2, 0, 0, 0};
  std::string idat = "IDAT" + std::string("\x78\x9c\x62\x00\x00", 5);
  std::ofstream out(path, std::ios::binary);
  out << "\x89PNG\r\n\x1a\n"
      << be32(13) << ihdr << be32(crc32(ihdr)) << be32(5) << idat << be32(crc32(idat));
}

struct Recordings {
  fs::path root, outside;
  Scene scene = testing::support_and_lone_box();
  CameraModel camera = *scene_camera(scene, kEye);
  DimensionTable table = *marker_table_for(scene, kEye);

  Recordings() {
    const fs::path base = fs::temp_directory_path() / ("adom_rec_test_" + std::to_string(getpid()));
    fs::remove_all(base);
    root = base / "recordings";
    outside = base / "outside";
    fs::create_directories(root);
    fs::create_directories(outside);
    record(root / "good");
    record(outside / "elsewhere");
  }
  ~Recordings() { fs::remove_all(root.parent_path()); }
  void record(const fs::path& folder) const {
    ASSERT_TRUE(record_frame(folder.string(), camera, render_frame(scene, camera, &table)));
  }
  // A copy of the good recording, to be spoiled by the caller.
  fs::path variant(const std::string& name) const {
    const fs::path dir = root / name;
    fs::copy(root / "good", dir, fs::copy_options::recursive);
    return dir;
  }
  v1::CreateSessionRequest request(const std::string& recording) const {
    v1::CreateSessionRequest req;
    req.set_backend(v1::BACKEND_HARDWARE);
    req.mutable_rig()->mutable_recorded()->set_recording(recording);
    *req.mutable_rig()->mutable_recorded()->mutable_table() = io::to_proto(table);
    return req;
  }
};

std::string only_line(const fs::path& associations) {
  std::ifstream in(associations);
  std::string line;
  std::getline(in, line);
  return line;
}

struct Binary {
  testing::Child child;
  std::unique_ptr<Stub> stub;
  explicit Binary(const std::vector<std::string>& extra) {
    child = testing::spawn_server(extra);
    stub = v1::PileService::NewStub(grpc::CreateChannel("127.0.0.1:" + std::to_string(child.port),
                                                        grpc::InsecureChannelCredentials()));
  }
  ~Binary() {
    kill(child.pid, SIGKILL);
    waitpid(child.pid, nullptr, 0);
  }
};

TEST(Recordings, HeadersThatPromiseMoreThanTheIntrinsicsAreRefusedBeforeDecoding) {
  Recordings r;
  const std::string line = only_line(r.root / "good" / "associations.txt");
  std::istringstream fields(line);
  std::string t, rgb, td, depth;
  fields >> t >> rgb >> td >> depth;
  struct Case {
    std::string name;
    uint32_t width, height;
    bool depth_file;
  };
  const Case cases[] = {{"huge_truncated", 30000, 30000, false},
                        {"huge_depth", 16000, 16000, true},
                        {"absurd", 1000000, 1000000, false}};
  for (const Case& c : cases) {
    const fs::path dir = r.variant(c.name);
    write_lying_png(dir / (c.depth_file ? depth : rgb), c.width, c.height, c.depth_file);
  }
  Binary server({"--recordings-dir", r.root.string()});
  for (const Case& c : cases) {
    v1::CreateSessionResponse res;
    const auto t0 = std::chrono::steady_clock::now();
    const grpc::Status s =
        rpc(*server.stub, &Stub::CreateSession, r.request(c.name), res, std::chrono::seconds(30));
    EXPECT_EQ(s.error_code(), StatusCode::INVALID_ARGUMENT) << c.name << ": " << s.error_message();
    EXPECT_NE(s.error_message().find("the camera's intrinsics say 640 x 480"), std::string::npos)
        << s.error_message();
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 2.0);
  }
  v1::CreateSessionResponse res;
  EXPECT_TRUE(rpc(*server.stub, &Stub::CreateSession, r.request("good"), res).ok());
  EXPECT_LT(testing::proc_status(server.child.pid, "VmHWM"), 300 * 1024) << "kB at the peak";
}

// A recording has no truth, and its replay arm moves nothing: a planner that reads the truth is
// refused, and so is any task, since the frame after a removal is the recording's next whatever
// was chosen (a clearing once re-picked a box it had "removed" until the frames ran out). Both
// are FAILED_PRECONDITION before anything is removed.
TEST(Recordings, ATaskIsRefusedOnARecordingBeforeItsFirstRemoval) {
  Recordings r;
  Binary server({"--recordings-dir", r.root.string()});
  v1::CreateSessionResponse made;
  ASSERT_TRUE(rpc(*server.stub, &Stub::CreateSession, r.request("good"), made).ok());
  for (const auto& [planner, why] : {std::pair{"oracle", "planner 'oracle' reads the truth"},
                                     std::pair{"greedy:okba", "arm moves nothing"}}) {
    v1::RunTaskRequest req;
    req.set_session_id(made.session_id());
    req.set_planner(planner);
    grpc::ClientContext ctx;
    ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(30));
    auto reader = server.stub->RunTask(&ctx, req);
    v1::RunTaskResponse m;
    int steps = 0;
    while (reader->Read(&m)) steps += m.has_step();
    const grpc::Status s = reader->Finish();
    EXPECT_EQ(s.error_code(), StatusCode::FAILED_PRECONDITION)
        << planner << ": " << s.error_message();
    EXPECT_NE(s.error_message().find(why), std::string::npos) << s.error_message();
    EXPECT_EQ(steps, 0) << planner;
  }
  // adom-client clear (SelectObject and RemoveObject, no RunTask) gives the same answer, exit 2.
  const auto cleared = testing::run(std::string(ADOM_CLIENT) +
                                    " --server 127.0.0.1:" + std::to_string(server.child.port) +
                                    " clear --session " + made.session_id());
  EXPECT_EQ(cleared.code, 2) << cleared.out << cleared.err;
  EXPECT_NE(cleared.err.find("FAILED_PRECONDITION"), std::string::npos) << cleared.err;
  EXPECT_NE(cleared.err.find("arm moves nothing"), std::string::npos) << cleared.err;
  EXPECT_EQ(cleared.out.find("step 1:"), std::string::npos) << cleared.out;
  v1::GetSceneRequest scene_req;
  scene_req.set_session_id(made.session_id());
  v1::GetSceneResponse scene;
  ASSERT_TRUE(rpc(*server.stub, &Stub::GetScene, scene_req, scene).ok());
  EXPECT_EQ(scene.scene().objects_size(), made.scene().objects_size());  // nothing removed
  EXPECT_EQ(scene.removed_size(), 0);
  EXPECT_NE(scene.unchangeable().find("arm moves nothing"), std::string::npos);
}

TEST(Recordings, AFrameOverTheSessionBudgetIsRefusedBeforeItIsRead) {
  Recordings r;
  // camera.json promises 8192 x 8192 (470 MB a frame held); the PNGs are never opened.
  const fs::path dir = r.variant("big");
  CameraModel big = r.camera;
  big.intrinsics = {8192, 8192, 8000, 8000, 4096, 4096};
  ASSERT_TRUE(write_text_file((dir / "camera.json").string(),
                              io::to_json(io::to_proto(big, io::kTumDepthScale))));
  Binary server({"--recordings-dir", r.root.string()});
  v1::CreateSessionResponse res;
  const grpc::Status s = rpc(*server.stub, &Stub::CreateSession, r.request("big"), res);
  EXPECT_EQ(s.error_code(), StatusCode::RESOURCE_EXHAUSTED) << s.error_message();
  EXPECT_NE(s.error_message().find("448 MiB"), std::string::npos) << s.error_message();
  v1::GetServerInfoResponse info;
  ASSERT_TRUE(rpc(*server.stub, &Stub::GetServerInfo, v1::GetServerInfoRequest{}, info).ok());
  EXPECT_EQ(info.frame_bytes_per_session(), 64 << 20);
  EXPECT_LT(testing::proc_status(server.child.pid, "VmHWM"), 300 * 1024) << "kB at the peak";
}

TEST(Recordings, NothingARecordingNamesMayLeadOutsideTheRecordingsDirectory) {
  Recordings r;
  fs::create_directory_symlink(r.outside / "elsewhere", r.root / "linked_recording");
  fs::create_directory_symlink(r.outside, r.root / "linked_folder");
  // associations.txt entries: an absolute name, and a link to a frame outside.
  const fs::path absolute = r.variant("absolute_entry");
  const std::string line = only_line(absolute / "associations.txt");
  std::istringstream fields(line);
  std::string t, rgb, td, depth;
  fields >> t >> rgb >> td >> depth;
  {
    std::ofstream out(absolute / "associations.txt");
    out << t << ' ' << (r.outside / "elsewhere" / rgb).string() << ' ' << td << ' ' << depth
        << '\n';
  }
  const fs::path linked = r.variant("linked_entry");
  fs::remove(linked / rgb);
  fs::create_symlink(r.outside / "elsewhere" / rgb, linked / rgb);
  const fs::path linked_camera = r.variant("linked_camera");
  fs::remove(linked_camera / "camera.json");
  fs::create_symlink(r.outside / "elsewhere" / "camera.json", linked_camera / "camera.json");

  Binary server({"--recordings-dir", r.root.string()});
  for (const std::string name : {"linked_recording", "linked_folder/elsewhere", "absolute_entry",
                                 "linked_entry", "linked_camera"}) {
    v1::CreateSessionResponse res;
    const grpc::Status s = rpc(*server.stub, &Stub::CreateSession, r.request(name), res);
    EXPECT_EQ(s.error_code(), StatusCode::NOT_FOUND) << name << ": " << s.error_message();
    EXPECT_EQ(s.error_message().find(r.outside.string()), std::string::npos)
        << "the outside path is not told: " << s.error_message();
  }
  v1::CreateSessionResponse res;
  const grpc::Status good = rpc(*server.stub, &Stub::CreateSession, r.request("good"), res);
  ASSERT_TRUE(good.ok()) << good.error_message();
  v1::ObserveRequest look;
  look.set_session_id(res.session_id());
  look.set_frames(true);
  v1::ObserveResponse seen;
  ASSERT_TRUE(rpc(*server.stub, &Stub::Observe, look, seen).ok());
  EXPECT_EQ(seen.camera().intrinsics().width(), 640);  // the proto promises the camera
  EXPECT_NEAR(seen.camera().pose().position().x(), kEye.x(), 1e-9);
  EXPECT_EQ(seen.camera().depth_scale(), io::kTumDepthScale);
}

}  // namespace
}  // namespace adom
