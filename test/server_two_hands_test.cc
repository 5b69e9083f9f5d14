// SPDX-License-Identifier: Apache-2.0
// The second hand on every path (docs/two-hands.md): RemoveObject's hold_object_id, `adom remove
// --hold` and `adom-client remove --hold` give the same removal and refuse the same bad holds
// with the same sentence, changing nothing; a rig's arm with one hand refuses a hold, the
// simulated rig's second arm makes it.

#include <gtest/gtest.h>

#include "adom/io/rig_files.h"
#include "adom/markers.h"
#include "adom/scene_io.h"
#include "test_utilities/cli_run.h"
#include "test_utilities/scenes.h"
#include "test_utilities/test_server.h"

namespace adom {
namespace {

using grpc::StatusCode;
using testing::rpc;
using testing::TestServer;
using Stub = v1::PileService::Stub;

server::ServerOptions mujoco_server() {
  server::ServerOptions o = testing::on_mujoco();
  o.plugin_dir = ADOM_PLUGIN_DIR;
  return o;
}

v1::RemoveObjectRequest hold_request(const std::string& session, int lift, int hold,
                                     bool release = false) {
  v1::RemoveObjectRequest req;
  req.set_session_id(session);
  req.set_object_id(lift);
  req.set_hold_object_id(hold);
  req.set_release_held(release);
  return req;
}

v1::GetSceneResponse scene_of(TestServer& t, const std::string& session) {
  v1::GetSceneRequest req;
  req.set_session_id(session);
  v1::GetSceneResponse res;
  EXPECT_TRUE(rpc(*t.stub, &Stub::GetScene, req, res).ok());
  return res;
}

TEST(ServerTwoHands, RemoveObjectHoldsTheSecondBoxAndWatchersHearIt) {
  TestServer t(mujoco_server());
  const std::string id = testing::create_session(*t.stub, testing::counterweighted_plank());
  grpc::ClientContext wctx;
  v1::WatchSessionRequest wreq;
  wreq.set_session_id(id);
  auto reader = t.stub->WatchSession(&wctx, wreq);
  v1::WatchSessionResponse event;
  ASSERT_TRUE(reader->Read(&event));

  v1::RemoveObjectResponse removed;
  const grpc::Status s = rpc(*t.stub, &Stub::RemoveObject, hold_request(id, 3, 2), removed);
  ASSERT_TRUE(s.ok()) << s.error_message();
  EXPECT_EQ(removed.result().removed(), 3);
  ASSERT_TRUE(removed.result().has_held());
  EXPECT_EQ(removed.result().held(), 2);
  EXPECT_FALSE(removed.result().released());
  EXPECT_TRUE(removed.result().rest());
  EXPECT_LT(removed.result().max_du(), 0.25);  // one hand: 54 J or more, whichever box it takes
  EXPECT_TRUE(removed.within_threshold());
  EXPECT_EQ(removed.scene().objects_size(), 1);
  const auto after = scene_of(t, id);
  EXPECT_EQ(std::vector<int>(after.removed().begin(), after.removed().end()),
            (std::vector<int>{3, 2}));

  ASSERT_TRUE(reader->Read(&event));
  EXPECT_EQ(event.kind(), v1::SESSION_EVENT_KIND_REMOVING);
  EXPECT_EQ(event.object_id(), 3);
  EXPECT_EQ(event.held_object_id(), 2);
  while (reader->Read(&event) && event.kind() != v1::SESSION_EVENT_KIND_SETTLED) {
  }
  EXPECT_EQ(event.kind(), v1::SESSION_EVENT_KIND_SETTLED);
  EXPECT_EQ(event.result().held(), 2);
  wctx.TryCancel();
}

TEST(ServerTwoHands, BadHoldsGetOneSentenceOnEveryPathAndChangeNothing) {
  TestServer t(mujoco_server());
  const Scene pile = testing::counterweighted_plank();
  const std::string id = testing::create_session(*t.stub, pile);
  const std::string file = (testing::scratch() / "plank.json").string();
  ASSERT_TRUE(write_text_file(file, scene_to_json(pile)));
  const std::string client =
      std::string(ADOM_CLIENT) + " --server 127.0.0.1:" + std::to_string(t.server->port());
  const struct {
    int lift, hold;
    std::string why;
  } bad[] = {{3, 3, "the second hand cannot hold box 3, the box being lifted"},
             {3, 9, "no box with id 9 in the scene to hold"},
             {3, -1, "the held box's id must be positive, not -1"},
             {3, 0, "the held box's id must be positive, not 0"}};
  for (const auto& b : bad) {
    v1::RemoveObjectResponse res;
    const grpc::Status s = rpc(*t.stub, &Stub::RemoveObject, hold_request(id, b.lift, b.hold), res);
    EXPECT_EQ(s.error_code(), StatusCode::INVALID_ARGUMENT) << b.why;
    EXPECT_NE(s.error_message().find(b.why), std::string::npos) << s.error_message();
    const std::string args =
        " --object " + std::to_string(b.lift) + " --hold " + std::to_string(b.hold);
    const auto cli = testing::adom("remove --scene " + file + args);
    EXPECT_EQ(cli.code, 2) << cli.err;
    EXPECT_NE(cli.err.find(b.why), std::string::npos) << cli.err;
    const auto remote = testing::run(client + " remove --session " + id + args);
    EXPECT_EQ(remote.code, 2) << remote.err;
    EXPECT_NE(remote.err.find(b.why), std::string::npos) << remote.err;
  }
  v1::RemoveObjectRequest release_alone = hold_request(id, 3, 2, true);
  release_alone.clear_hold_object_id();
  v1::RemoveObjectResponse res;
  const grpc::Status s = rpc(*t.stub, &Stub::RemoveObject, release_alone, res);
  EXPECT_EQ(s.error_code(), StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(s.error_message().find("release_held needs hold_object_id"), std::string::npos);
  const auto cli = testing::adom("remove --scene " + file + " --object 3 --release");
  EXPECT_EQ(cli.code, 2);
  EXPECT_NE(cli.err.find("--release needs --hold"), std::string::npos) << cli.err;

  const auto unchanged = scene_of(t, id);
  EXPECT_EQ(unchanged.scene().objects_size(), 3);
  EXPECT_EQ(unchanged.removed_size(), 0);

  // A box already removed cannot be held.
  v1::RemoveObjectRequest lift;
  lift.set_session_id(id);
  lift.set_object_id(3);
  ASSERT_TRUE(rpc(*t.stub, &Stub::RemoveObject, lift, res).ok());
  const grpc::Status again = rpc(*t.stub, &Stub::RemoveObject, hold_request(id, 1, 3), res);
  EXPECT_EQ(again.error_code(), StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(again.error_message().find("box 3 was already removed: it cannot be held"),
            std::string::npos)
      << again.error_message();
}

// The CLI's held removal is the library's: the plank held, the counterweight lifted, nothing
// falls; released instead, the plank tips off.
TEST(ServerTwoHands, TheCliHoldsAndReleases) {
  const std::string file = (testing::scratch() / "plank2.json").string();
  ASSERT_TRUE(write_text_file(file, scene_to_json(testing::counterweighted_plank())));
  const auto held =
      testing::adom("remove --engine mujoco --scene " + file + " --object 3 --hold 2");
  ASSERT_EQ(held.code, 0) << held.err;
  v1::RemoveResult r;
  ASSERT_TRUE(io::parse_json(held.out, r));
  EXPECT_EQ(r.held(), 2);
  EXPECT_LT(r.max_du(), 0.25);
  ASSERT_EQ(r.objects_size(), 1);
  const auto released =
      testing::adom("remove --engine mujoco --scene " + file + " --object 3 --hold 2 --release");
  ASSERT_EQ(released.code, 0) << released.err;
  ASSERT_TRUE(io::parse_json(released.out, r));
  EXPECT_TRUE(r.released());
  EXPECT_GT(r.max_du(), 50.0);
  const auto one_hand = testing::adom("remove --engine mujoco --scene " + file + " --object 3");
  ASSERT_EQ(one_hand.code, 0);
  EXPECT_EQ(one_hand.out.find("\"held\""), std::string::npos) << one_hand.out;
}

TEST(ServerTwoHands, AnArmWithOneHandRefusesAHold) {
  TestServer t(mujoco_server());
  v1::CreateSessionResponse created;
  ASSERT_TRUE(rpc(*t.stub, &Stub::CreateSession, testing::one_box_replay_request(), created).ok());
  v1::RemoveObjectResponse res;
  const grpc::Status s =
      rpc(*t.stub, &Stub::RemoveObject, hold_request(created.session_id(), 1, 2), res);
  EXPECT_EQ(s.error_code(), StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(s.error_message().find("this rig's arm has one hand: it cannot hold box 2"),
            std::string::npos)
      << s.error_message();
  EXPECT_EQ(scene_of(t, created.session_id()).removed_size(), 0);
}

TEST(ServerTwoHands, TheSimulatedRigsSecondArmHolds) {
  TestServer t(mujoco_server());
  v1::CreateSessionRequest req;
  req.set_backend(v1::BACKEND_HARDWARE);
  *req.mutable_scene() = io::to_proto(testing::counterweighted_plank());
  *req.mutable_rig()->mutable_simulated()->mutable_viewpoint() =
      io::to_proto(Eigen::Vector3d(1.5, -2.5, 1.8));
  v1::CreateSessionResponse created;
  grpc::Status s = rpc(*t.stub, &Stub::CreateSession, req, created);
  ASSERT_TRUE(s.ok()) << s.error_message();
  v1::RemoveObjectResponse res;
  s = rpc(*t.stub, &Stub::RemoveObject, hold_request(created.session_id(), 3, 2), res);
  ASSERT_TRUE(s.ok()) << s.error_message();
  EXPECT_EQ(res.result().held(), 2);
  EXPECT_LT(res.result().max_du(), 0.25);
  EXPECT_EQ(res.scene().objects_size(), 1);
}

// RunTask with two hands: the oracle holds the plank where no lift is safe and clears the pile
// without a collapse; the stream, the result and adom-client say which box was held. Three hands
// is refused with run_task's sentence, nothing removed.
TEST(ServerTwoHands, RunTaskWithTwoHandsHoldsWhereNoLiftIsSafe) {
  TestServer t(mujoco_server());
  const std::string id = testing::create_session(*t.stub, testing::counterweighted_plank());
  v1::RunTaskRequest req;
  req.set_session_id(id);
  req.set_planner("oracle");
  req.set_hands(3);
  grpc::ClientContext bad_ctx;
  auto bad = t.stub->RunTask(&bad_ctx, req);
  v1::RunTaskResponse m;
  while (bad->Read(&m)) {
  }
  const grpc::Status refused = bad->Finish();
  EXPECT_EQ(refused.error_code(), StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(refused.error_message().find("hands must be 1 or 2"), std::string::npos)
      << refused.error_message();
  EXPECT_EQ(scene_of(t, id).removed_size(), 0);

  req.set_hands(2);
  grpc::ClientContext ctx;
  auto reader = t.stub->RunTask(&ctx, req);
  std::vector<v1::TaskStep> steps;
  std::optional<v1::TaskResult> result;
  while (reader->Read(&m)) {
    if (m.has_step()) steps.push_back(m.step());
    if (m.has_result()) result = m.result();
  }
  ASSERT_TRUE(reader->Finish().ok());
  ASSERT_TRUE(result);
  EXPECT_TRUE(result->cleared());
  EXPECT_EQ(result->collapses(), 0);
  ASSERT_FALSE(steps.empty());
  EXPECT_EQ(steps[0].removed(), 3);
  EXPECT_EQ(steps[0].held(), 2);
  EXPECT_EQ(result->steps(0).held(), 2);

  const std::string client =
      std::string(ADOM_CLIENT) + " --server 127.0.0.1:" + std::to_string(t.server->port());
  const std::string file = (testing::scratch() / "plank3.json").string();
  ASSERT_TRUE(write_text_file(file, scene_to_json(testing::counterweighted_plank())));
  const auto cleared =
      testing::run(client + " clear --scene " + file + " --planner oracle --hands 2");
  EXPECT_EQ(cleared.code, 0) << cleared.err;
  EXPECT_NE(cleared.out.find("removed box 3 holding box 2"), std::string::npos) << cleared.out;
  EXPECT_NE(cleared.out.find("0 collapses"), std::string::npos) << cleared.out;
}

}  // namespace
}  // namespace adom
