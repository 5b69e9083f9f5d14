// SPDX-License-Identifier: Apache-2.0
// Hardware sessions over gRPC: a simulated camera-and-arm rig end to end, the arm refusing a
// blocked approach, and recorded frames replayed from the server's recordings folder.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "adom/io/png.h"
#include "adom/io/rig_files.h"
#include "adom/recorded_camera.h"
#include "adom/render.h"
#include "adom/rig.h"
#include "test_utilities/scenes.h"
#include "test_utilities/test_server.h"

namespace adom {
namespace {

using grpc::StatusCode;
using testing::rpc;
using testing::TestServer;
using Stub = v1::PileService::Stub;

server::ServerOptions mujoco_server(const std::string& recordings = "") {
  server::ServerOptions o;
  o.physics.engine = "mujoco";  // removals settle in a fraction of a second
  o.limits.rig.recordings_dir = recordings;
  return o;
}

std::filesystem::path scratch() {
  auto dir = std::filesystem::temp_directory_path() / ("adom_hw_test_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  return dir;
}

const Eigen::Vector3d kEye(2.5, 1.0, 1.5);  // sees all three boxes of support_and_lone_box

v1::CreateSessionRequest simulated_rig_request() {
  v1::CreateSessionRequest req;
  req.set_backend(v1::BACKEND_HARDWARE);
  *req.mutable_scene() = io::to_proto(testing::support_and_lone_box());
  *req.mutable_rig()->mutable_simulated()->mutable_viewpoint() = io::to_proto(kEye);
  return req;
}

std::vector<int> ids_of(const v1::ObserveResponse& r) {
  std::vector<int> ids;
  for (const auto& o : r.objects()) ids.push_back(o.box().id());
  return ids;
}

TEST(ServerHardware, SimulatedRigEndToEnd) {
  TestServer t(mujoco_server());
  v1::CreateSessionResponse created;
  ASSERT_TRUE(rpc(*t.stub, &Stub::CreateSession, simulated_rig_request(), created).ok());

  v1::ObserveRequest look;
  look.set_session_id(created.session_id());
  look.set_frames(true);
  v1::ObserveResponse seen;
  ASSERT_TRUE(rpc(*t.stub, &Stub::Observe, look, seen).ok());
  EXPECT_EQ(seen.mode(), v1::KNOWLEDGE_MODE_PERCEIVED);
  EXPECT_EQ(ids_of(seen), (std::vector<int>{1, 2, 3}));
  for (const auto& o : seen.objects()) {
    const Box* truth = testing::support_and_lone_box().find(o.box().id());
    const auto& p = o.box().pose().position();
    EXPECT_LT((Eigen::Vector3d(p.x(), p.y(), p.z()) - truth->position).norm(), 0.01)
        << o.box().id();
  }
  // The frames are PNG files a client can save as they come.
  const auto png = scratch() / "observed-colour.png";
  std::ofstream(png, std::ios::binary) << seen.colour_png();
  const auto colour = io::read_rgb_png(png.string());
  ASSERT_TRUE(colour) << colour.error();
  EXPECT_EQ(colour->width, 640);
  EXPECT_FALSE(seen.depth_png().empty());

  v1::SelectObjectResponse chosen;
  ASSERT_TRUE(rpc(*t.stub, &Stub::SelectObject,
                  testing::select_request(created.session_id(), "kba"), chosen)
                  .ok());
  ASSERT_TRUE(chosen.result().has_selected());
  const int id = chosen.result().selected();
  EXPECT_NE(id, 1);  // the support carries box 2

  v1::RemoveObjectRequest remove;
  remove.set_session_id(created.session_id());
  remove.set_object_id(id);
  *remove.mutable_approach() = chosen.result().direction();
  v1::RemoveObjectResponse removed;
  const grpc::Status s = rpc(*t.stub, &Stub::RemoveObject, remove, removed);
  ASSERT_TRUE(s.ok()) << s.error_message();
  ASSERT_TRUE(removed.has_result());    // the simulated rig's truth
  ASSERT_TRUE(removed.has_observed());  // measured between the two perceived observations
  EXPECT_EQ(removed.observed().objects_size(), 2);
  // Nothing else moves when a free box is lifted: the camera agrees with the physics.
  EXPECT_LT(removed.result().max_ds(), 0.01);
  EXPECT_LT(removed.observed().max_ds(), 0.01);

  ASSERT_TRUE(rpc(*t.stub, &Stub::Observe, look, seen).ok());
  std::vector<int> left = ids_of(seen);
  EXPECT_EQ(left.size(), 2u);
  EXPECT_EQ(std::count(left.begin(), left.end(), id), 0);
}

// hidden_behind: from (5, 0, 1) the camera sees box 1 only; a second camera on the rig at
// (-5, 0, 1) sees box 2 too, and every look fuses both (also after a removal).
TEST(ServerHardware, ASecondCameraOnTheSimulatedRigSeesWhatTheFirstCannot) {
  TestServer t(mujoco_server());
  auto request = [](int more) {
    v1::CreateSessionRequest req;
    req.set_backend(v1::BACKEND_HARDWARE);
    *req.mutable_scene() = io::to_proto(testing::hidden_behind());
    v1::SimulatedRig* rig = req.mutable_rig()->mutable_simulated();
    *rig->mutable_viewpoint() = io::to_proto(testing::kHiddenBehindCamera);
    for (int k = 0; k < more; ++k)
      *rig->add_more_viewpoints() = io::to_proto(Eigen::Vector3d(-5, 0.1 * k, 1));
    return req;
  };
  auto observe = [&](const std::string& id) {
    v1::ObserveRequest look;
    look.set_session_id(id);
    v1::ObserveResponse seen;
    EXPECT_TRUE(rpc(*t.stub, &Stub::Observe, look, seen).ok());
    return seen;
  };
  v1::CreateSessionResponse one, two;
  ASSERT_TRUE(rpc(*t.stub, &Stub::CreateSession, request(0), one).ok());
  ASSERT_TRUE(rpc(*t.stub, &Stub::CreateSession, request(1), two).ok());
  EXPECT_EQ(ids_of(observe(one.session_id())), (std::vector<int>{1}));
  const v1::ObserveResponse both = observe(two.session_id());
  EXPECT_EQ(ids_of(both), (std::vector<int>{1, 2}));
  ASSERT_EQ(both.more_viewpoints_size(), 1);
  EXPECT_EQ(both.more_viewpoints(0).x(), -5);
  EXPECT_EQ(both.hidden_size(), 0);

  v1::RemoveObjectRequest remove;
  remove.set_session_id(two.session_id());
  remove.set_object_id(2);
  *remove.mutable_approach() = io::to_proto(Eigen::Vector3d::UnitZ());
  v1::RemoveObjectResponse removed;
  const grpc::Status s = rpc(*t.stub, &Stub::RemoveObject, remove, removed);
  ASSERT_TRUE(s.ok()) << s.error_message();
  EXPECT_EQ(ids_of(observe(two.session_id())), (std::vector<int>{1}));

  // Eight further cameras, or one without a z: refused, no session made.
  v1::CreateSessionResponse refused;
  grpc::Status bad = rpc(*t.stub, &Stub::CreateSession, request(8), refused);
  EXPECT_EQ(bad.error_code(), StatusCode::INVALID_ARGUMENT) << bad.error_message();
  EXPECT_NE(bad.error_message().find("at most 7"), std::string::npos) << bad.error_message();
  v1::CreateSessionRequest no_z = request(1);
  no_z.mutable_rig()->mutable_simulated()->mutable_more_viewpoints(0)->clear_z();
  bad = rpc(*t.stub, &Stub::CreateSession, no_z, refused);
  EXPECT_EQ(bad.error_code(), StatusCode::INVALID_ARGUMENT) << bad.error_message();
  EXPECT_NE(bad.error_message().find("more_viewpoints[0]"), std::string::npos)
      << bad.error_message();
  // A negative pose uncertainty: the sentence `adom select --uncertainty-pixels -1` gives.
  v1::CreateSessionRequest negative = request(1);
  negative.mutable_rig()->set_uncertainty_pixels(-1);
  bad = rpc(*t.stub, &Stub::CreateSession, negative, refused);
  EXPECT_EQ(bad.error_code(), StatusCode::INVALID_ARGUMENT) << bad.error_message();
  EXPECT_NE(bad.error_message().find("rig: uncertainty_pixels must be in [0, 1e6]"),
            std::string::npos)
      << bad.error_message();
}

TEST(ServerHardware, TheArmRefusesABlockedApproachAndNothingChanges) {
  TestServer t(mujoco_server());
  v1::CreateSessionResponse created;
  ASSERT_TRUE(rpc(*t.stub, &Stub::CreateSession, simulated_rig_request(), created).ok());
  v1::RemoveObjectRequest remove;
  remove.set_session_id(created.session_id());
  remove.set_object_id(1);  // the support, straight up through the box it carries
  v1::RemoveObjectResponse removed;
  grpc::Status s = rpc(*t.stub, &Stub::RemoveObject, remove, removed);
  EXPECT_EQ(s.error_code(), StatusCode::FAILED_PRECONDITION);
  EXPECT_NE(s.error_message().find("box 2"), std::string::npos) << s.error_message();
  *remove.mutable_approach() = io::to_proto(Eigen::Vector3d(0, 0, -1));
  s = rpc(*t.stub, &Stub::RemoveObject, remove, removed);
  EXPECT_NE(s.error_message().find("the ground"), std::string::npos) << s.error_message();
  v1::GetSceneRequest get;
  get.set_session_id(created.session_id());
  v1::GetSceneResponse scene;
  ASSERT_TRUE(rpc(*t.stub, &Stub::GetScene, get, scene).ok());
  EXPECT_EQ(scene.scene().objects_size(), 3);
  EXPECT_EQ(scene.removed_size(), 0);

  v1::ObserveRequest full;
  full.set_session_id(created.session_id());
  full.mutable_knowledge()->set_mode(v1::KNOWLEDGE_MODE_FULL);
  v1::ObserveResponse seen;
  s = rpc(*t.stub, &Stub::Observe, full, seen);
  EXPECT_EQ(s.error_code(), StatusCode::FAILED_PRECONDITION);
  EXPECT_NE(s.error_message().find("perceives"), std::string::npos) << s.error_message();
}

TEST(ServerHardware, RecordedFramesAreReplayedFromTheRecordingsFolderOnly) {
  const auto root = scratch() / "recordings";
  std::filesystem::remove_all(root);
  const Scene s = testing::support_and_lone_box();
  const CameraModel cam = *scene_camera(s, kEye);
  const DimensionTable table = *marker_table_for(s, kEye);
  ASSERT_TRUE(record_frame((root / "take1").string(), cam, render_frame(s, cam, &table)));

  TestServer t(mujoco_server(root.string()));
  v1::CreateSessionRequest req;
  req.set_backend(v1::BACKEND_HARDWARE);
  req.mutable_rig()->mutable_recorded()->set_recording("take1");
  *req.mutable_rig()->mutable_recorded()->mutable_table() = io::to_proto(table);
  v1::CreateSessionResponse created;
  grpc::Status st = rpc(*t.stub, &Stub::CreateSession, req, created);
  ASSERT_TRUE(st.ok()) << st.error_message();
  EXPECT_EQ(created.scene().objects_size(), 3);  // the perceived boxes: there is no truth
  v1::ObserveRequest look;
  look.set_session_id(created.session_id());
  v1::ObserveResponse seen;
  ASSERT_TRUE(rpc(*t.stub, &Stub::Observe, look, seen).ok());
  EXPECT_EQ(ids_of(seen), (std::vector<int>{1, 2, 3}));
  EXPECT_EQ(seen.hidden_size(), 0);

  const std::pair<std::string, StatusCode> bad[] = {
      {"missing", StatusCode::NOT_FOUND},
      {"../recordings/take1", StatusCode::INVALID_ARGUMENT},
      {"/etc", StatusCode::INVALID_ARGUMENT},
  };
  for (const auto& [name, code] : bad) {
    req.mutable_rig()->mutable_recorded()->set_recording(name);
    EXPECT_EQ(rpc(*t.stub, &Stub::CreateSession, req, created).error_code(), code) << name;
  }
  req.mutable_rig()->mutable_recorded()->set_recording("take1");
  req.mutable_rig()->mutable_recorded()->mutable_table()->mutable_markers(0)->set_colour("#123456");
  st = rpc(*t.stub, &Stub::CreateSession, req, created);
  EXPECT_EQ(st.error_code(), StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(st.error_message().find("palette"), std::string::npos) << st.error_message();

  TestServer no_recordings(mujoco_server());
  req.mutable_rig()->mutable_recorded()->mutable_table()->mutable_markers(0)->set_colour(
      io::colour_text(table.codes[0].colour));
  EXPECT_EQ(rpc(*no_recordings.stub, &Stub::CreateSession, req, created).error_code(),
            StatusCode::FAILED_PRECONDITION);
}

TEST(ServerHardware, ADriverPluginsCameraServesASession) {
  server::ServerOptions o = mujoco_server();
  o.plugin_dir = ADOM_PLUGIN_DIR;
  TestServer t(o);
  v1::CreateSessionRequest req = testing::one_box_replay_request();
  v1::DriverRig* rig = req.mutable_rig()->mutable_driver();
  v1::CreateSessionResponse created;
  grpc::Status st = rpc(*t.stub, &Stub::CreateSession, req, created);
  ASSERT_TRUE(st.ok()) << st.error_message();
  v1::ObserveRequest look;
  look.set_session_id(created.session_id());
  v1::ObserveResponse seen;
  ASSERT_TRUE(rpc(*t.stub, &Stub::Observe, look, seen).ok());
  ASSERT_EQ(seen.objects_size(), 1);
  const auto& p = seen.objects(0).box().pose().position();  // the plug-in's box is at (0, 0, 0.1)
  EXPECT_LT(Eigen::Vector3d(p.x(), p.y(), p.z() - 0.1).norm(), 1e-3);

  rig->set_camera("webcam");
  st = rpc(*t.stub, &Stub::CreateSession, req, created);
  EXPECT_EQ(st.error_code(), StatusCode::NOT_FOUND);
  EXPECT_NE(st.error_message().find("one_box"), std::string::npos) << st.error_message();
  rig->set_camera("one_box");
  (*rig->mutable_settings())["device"] = "/dev/video0";
  st = rpc(*t.stub, &Stub::CreateSession, req, created);
  EXPECT_EQ(st.error_code(), StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(st.error_message().find("no settings"), std::string::npos) << st.error_message();
}

TEST(Rig, SweepFindsTheFirstBodyInTheWay) {
  const Scene s = testing::support_and_lone_box();
  EXPECT_EQ(sweep_blocker(s, 1, Eigen::Vector3d::UnitZ()), 2);
  EXPECT_EQ(sweep_blocker(s, 2, Eigen::Vector3d::UnitZ()), std::nullopt);
  EXPECT_EQ(sweep_blocker(s, 2, -Eigen::Vector3d::UnitZ()), 1);
  EXPECT_EQ(sweep_blocker(s, 3, -Eigen::Vector3d::UnitX()), 1);
  EXPECT_EQ(sweep_blocker(s, 3, Eigen::Vector3d::UnitX()), std::nullopt);  // slides away
  EXPECT_EQ(sweep_blocker(s, 3, -Eigen::Vector3d::UnitZ()), kGroundId);
}

// A whole task on a hardware session: it plans on what the camera perceives and each removal is
// the rig's arm's, as RemoveObject's.
TEST(ServerHardware, RunsATaskOnWhatTheCameraSees) {
  TestServer t(mujoco_server());
  v1::CreateSessionResponse created;
  ASSERT_TRUE(rpc(*t.stub, &Stub::CreateSession, simulated_rig_request(), created).ok());
  v1::RunTaskRequest req;
  req.set_session_id(created.session_id());
  req.set_planner("greedy:okba");
  grpc::ClientContext ctx;
  ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(120));
  auto reader = t.stub->RunTask(&ctx, req);
  v1::RunTaskResponse m;
  std::vector<int> removed;
  std::optional<v1::TaskResult> result;
  while (reader->Read(&m)) {
    if (m.has_step()) removed.push_back(m.step().removed());
    if (m.has_result()) result = m.result();
  }
  const grpc::Status status = reader->Finish();
  ASSERT_TRUE(status.ok()) << status.error_message();
  ASSERT_TRUE(result);
  EXPECT_EQ(result->knowledge(), v1::KNOWLEDGE_MODE_PERCEIVED);
  EXPECT_TRUE(result->cleared()) << result->stop_reason();
  ASSERT_EQ(removed.size(), 3u);
  EXPECT_NE(removed[0], 1);  // not the support while it carries box 2
}

}  // namespace
}  // namespace adom
