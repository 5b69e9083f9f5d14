// SPDX-License-Identifier: Apache-2.0
// A session's and the server's life around long calls: expiry, closing, shutdown, and a
// generation or a removal past its deadline.

#include <gtest/gtest.h>

#include <thread>

#include "adom/io/proto.h"
#include "test_utilities/scenes.h"
#include "test_utilities/test_server.h"

namespace adom {
namespace {

using grpc::StatusCode;
using testing::create_session;
using testing::rpc;
using testing::select_request;
using testing::sliding_pair;
using testing::TestServer;
using Stub = v1::PileService::Stub;

// A DBA selection that would run for minutes (sliding_pair, 20 s rollouts, no shortcuts).
v1::SelectObjectRequest endless_dba(const std::string& session) {
  auto slow = select_request(session, "dba");
  (*slow.mutable_params())["horizon"] = 20;
  (*slow.mutable_params())["shortcuts"] = 0;
  (*slow.mutable_params())["peak"] = 0;
  return slow;
}

TEST(Server, ASessionInUseDoesNotExpire) {
  server::ServerOptions o;
  o.limits.idle_expiry = std::chrono::seconds(1);
  TestServer t(o);
  // Six boxes sliding for 20 s each: a DBA of several seconds, far longer than the 1 s expiry.
  const std::string id = create_session(*t.stub, sliding_pair(6));
  v1::SelectObjectResponse sel;
  const auto t0 = std::chrono::steady_clock::now();
  const grpc::Status s =
      rpc(*t.stub, &Stub::SelectObject, endless_dba(id), sel, std::chrono::seconds(120));
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_TRUE(s.ok()) << s.error_message();
  ASSERT_GT(took, 1.5);  // the expiry and a reaper round passed while the call ran
  v1::GetSceneRequest g;
  g.set_session_id(id);
  v1::GetSceneResponse scene;
  EXPECT_TRUE(rpc(*t.stub, &Stub::GetScene, g, scene).ok());
}

// A session's life is said and can be asked for (issue 34): CreateSession answers with it, the
// watch stream's first event carries it, and CLOSED says the session expired; more than the
// server's --max-idle-expiry is refused.
TEST(Server, ASessionSaysWhenItExpiresAndMayAskForLonger) {
  server::ServerOptions o;
  o.limits.idle_expiry = std::chrono::seconds(600);
  o.limits.max_idle_expiry = std::chrono::seconds(3600);
  TestServer t(o);
  v1::CreateSessionRequest req;
  *req.mutable_scene() = io::to_proto(testing::support_and_lone_box());
  req.mutable_physics()->set_engine("mujoco");
  v1::CreateSessionResponse made;
  ASSERT_TRUE(rpc(*t.stub, &Stub::CreateSession, req, made).ok());
  EXPECT_EQ(made.idle_expiry_seconds(), 600.0);  // the server's

  req.set_idle_expiry_seconds(7200);
  v1::CreateSessionResponse refused;
  const grpc::Status s = rpc(*t.stub, &Stub::CreateSession, req, refused);
  EXPECT_EQ(s.error_code(), StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(s.error_message().find("idle_expiry_seconds must be in [1, 3600]"), std::string::npos)
      << s.error_message();

  req.set_idle_expiry_seconds(1);
  v1::CreateSessionResponse brief;
  ASSERT_TRUE(rpc(*t.stub, &Stub::CreateSession, req, brief).ok());
  EXPECT_EQ(brief.idle_expiry_seconds(), 1.0);
  grpc::ClientContext ctx;
  ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(20));
  v1::WatchSessionRequest w;
  w.set_session_id(brief.session_id());
  auto reader = t.stub->WatchSession(&ctx, w);
  v1::WatchSessionResponse event;
  ASSERT_TRUE(reader->Read(&event));
  EXPECT_EQ(event.kind(), v1::SESSION_EVENT_KIND_WATCHING);
  EXPECT_EQ(event.idle_expiry_seconds(), 1.0);
  while (reader->Read(&event) && event.kind() != v1::SESSION_EVENT_KIND_CLOSED) {
  }
  EXPECT_EQ(event.kind(), v1::SESSION_EVENT_KIND_CLOSED);
  EXPECT_EQ(event.reason(), "expired: no call for 1 s");
  // The session of the server's life is still there.
  v1::GetSceneRequest g;
  g.set_session_id(made.session_id());
  v1::GetSceneResponse scene;
  EXPECT_TRUE(rpc(*t.stub, &Stub::GetScene, g, scene).ok());
}

TEST(Server, ClosingASessionStopsTheCallRunningOnIt) {
  TestServer t;
  const std::string id = create_session(*t.stub, sliding_pair());
  grpc::Status s;
  auto stub = t.new_stub();
  std::chrono::steady_clock::time_point answered;
  std::thread call([&] {
    v1::SelectObjectResponse sel;
    s = rpc(*stub, &Stub::SelectObject, endless_dba(id), sel, std::chrono::seconds(60));
    answered = std::chrono::steady_clock::now();
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  v1::CloseSessionRequest close;
  close.set_session_id(id);
  v1::CloseSessionResponse closed;
  ASSERT_TRUE(rpc(*t.stub, &Stub::CloseSession, close, closed).ok());
  const auto at_close = std::chrono::steady_clock::now();
  call.join();
  EXPECT_EQ(s.error_code(), StatusCode::NOT_FOUND) << s.error_message();
  EXPECT_NE(s.error_message().find("was closed"), std::string::npos) << s.error_message();
  EXPECT_LT(std::chrono::duration<double>(answered - at_close).count(), 1.0);
}

TEST(Server, ShutdownAnswersRunningAndNewCallsWithUnavailable) {
  TestServer t;
  const std::string id = create_session(*t.stub, sliding_pair());
  grpc::Status s;
  auto stub = t.new_stub();
  std::thread call([&] {
    v1::SelectObjectResponse sel;
    s = rpc(*stub, &Stub::SelectObject, endless_dba(id), sel, std::chrono::seconds(60));
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  const auto t0 = std::chrono::steady_clock::now();
  t.server->shutdown(std::chrono::milliseconds(300));
  call.join();
  EXPECT_EQ(s.error_code(), StatusCode::UNAVAILABLE) << s.error_message();
  // Within the grace plus gRPC's margin (0.5 s) and a little.
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 1.5);
}

TEST(Server, ACreateSessionPastItsDeadlineLeavesNoSession) {
  server::ServerOptions o;
  o.limits.max_sessions = 1;
  TestServer t(o);
  v1::CreateSessionRequest req;
  req.mutable_generator()->set_seed(3);
  req.mutable_generator()->set_objects(25);  // seconds of simbody settling
  v1::CreateSessionResponse res;
  const auto t0 = std::chrono::steady_clock::now();
  const grpc::Status s =
      rpc(*t.stub, &Stub::CreateSession, req, res, std::chrono::milliseconds(300));
  EXPECT_EQ(s.error_code(), StatusCode::DEADLINE_EXCEEDED) << s.error_message();
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 1.5);
  // The session reserved for the pile goes at the generation's next check (one simulated
  // interval, a fraction of a second of simbody here), and its slot is free again.
  v1::ListSessionsResponse list;
  for (int i = 0; i < 200; ++i) {
    ASSERT_TRUE(rpc(*t.stub, &Stub::ListSessions, v1::ListSessionsRequest{}, list).ok());
    if (list.sessions_size() == 0) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  EXPECT_EQ(list.sessions_size(), 0);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 2.5);
  create_session(*t.stub, testing::support_and_lone_box());
}

// A session whose removal of box 2 would settle for an hour: box 1 slides down a frictionless
// incline and on along the ground for the session's 3600 s max_time.
std::string endless_removal_session(Stub& stub) {
  testing::Incline slope = testing::incline(testing::deg(30));
  slope.scene.friction = 0.0;
  slope.scene.boxes.push_back(testing::aligned_box(2, {0.2, 0.2, 0.2}, -3.0, 0.0, 0.0));
  v1::CreateSessionRequest req;
  *req.mutable_scene() = io::to_proto(slope.scene);
  (*req.mutable_physics()->mutable_params())["max_time"] = 3600;
  v1::CreateSessionResponse res;
  EXPECT_TRUE(rpc(stub, &Stub::CreateSession, req, res).ok());
  return res.session_id();
}

v1::RemoveObjectRequest remove_request(const std::string& session, int id) {
  v1::RemoveObjectRequest rem;
  rem.set_session_id(session);
  rem.set_object_id(id);
  return rem;
}

// The call ends at its deadline, the pile is as it was, and the session and the server go on.
TEST(Server, ARemovalThatWouldSettleForAnHourEndsAtItsDeadline) {
  TestServer t;
  const std::string id = endless_removal_session(*t.stub);
  v1::RemoveObjectResponse removed;
  const auto t0 = std::chrono::steady_clock::now();
  const grpc::Status s =
      rpc(*t.stub, &Stub::RemoveObject, remove_request(id, 2), removed, std::chrono::seconds(1));
  EXPECT_EQ(s.error_code(), StatusCode::DEADLINE_EXCEEDED) << s.error_message();
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 2.0);
  v1::GetSceneRequest get;
  get.set_session_id(id);
  v1::GetSceneResponse scene;
  ASSERT_TRUE(rpc(*t.stub, &Stub::GetScene, get, scene).ok());
  EXPECT_EQ(scene.scene().objects_size(), 2);
  EXPECT_EQ(scene.removed_size(), 0);
}

// A shutdown does not wait for a long removal or a long generation: both answer UNAVAILABLE
// within the grace and a little.
TEST(Server, ShutdownStopsARunningRemovalAndARunningGeneration) {
  TestServer t;
  const std::string id = endless_removal_session(*t.stub);
  grpc::Status removal, generation;
  auto stub = t.new_stub(), other = t.new_stub();
  std::thread removing([&] {
    v1::RemoveObjectResponse res;
    removal = rpc(*stub, &Stub::RemoveObject, remove_request(id, 2), res, std::chrono::seconds(60));
  });
  std::thread generating([&] {
    v1::CreateSessionRequest req;
    req.mutable_generator()->set_seed(3);
    req.mutable_generator()->set_objects(25);  // a minute of simbody settling
    v1::CreateSessionResponse res;
    generation = rpc(*other, &Stub::CreateSession, req, res, std::chrono::seconds(60));
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  const auto t0 = std::chrono::steady_clock::now();
  t.server->shutdown(std::chrono::milliseconds(300));
  removing.join();
  generating.join();
  EXPECT_EQ(removal.error_code(), StatusCode::UNAVAILABLE) << removal.error_message();
  EXPECT_EQ(generation.error_code(), StatusCode::UNAVAILABLE) << generation.error_message();
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 1.5);
}

// The id of the first session ListSessions shows as generating, polled for up to 10 s.
std::string generating_session(Stub& stub) {
  for (int i = 0; i < 1000; ++i) {
    v1::ListSessionsResponse list;
    EXPECT_TRUE(rpc(stub, &Stub::ListSessions, v1::ListSessionsRequest{}, list).ok());
    for (const auto& info : list.sessions())
      if (info.generating()) return info.session_id();
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return "";
}

v1::CreateSessionRequest generator_request(int objects, const std::string& engine) {
  v1::CreateSessionRequest req;
  req.mutable_generator()->set_seed(3);
  req.mutable_generator()->set_objects(objects);
  req.mutable_physics()->set_engine(engine);
  return req;
}

// While CreateSession generates a pile, its session is listed as generating and can be watched:
// poses as the pile settles, then the pile CreateSession answers.
TEST(Server, AGeneratingSessionCanBeWatchedAsItsPileSettles) {
  TestServer t;
  grpc::Status created;
  v1::CreateSessionResponse res;
  auto stub = t.new_stub();
  std::thread creating(
      [&] { created = rpc(*stub, &Stub::CreateSession, generator_request(20, "mujoco"), res); });
  const std::string id = generating_session(*t.stub);
  ASSERT_FALSE(id.empty());
  grpc::ClientContext ctx;
  ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(60));
  v1::WatchSessionRequest wreq;
  wreq.set_session_id(id);
  auto reader = t.stub->WatchSession(&ctx, wreq);
  v1::WatchSessionResponse event, ready;
  int poses = 0;
  double last = -1.0;
  while (reader->Read(&event)) {
    if (event.kind() == v1::SESSION_EVENT_KIND_GENERATING) {
      ++poses;
      EXPECT_GT(event.sim_time(), last);
      EXPECT_EQ(event.scene().objects_size(), 20);
      last = event.sim_time();
    }
    if (event.kind() == v1::SESSION_EVENT_KIND_GENERATED) {
      ready = event;
      break;
    }
  }
  creating.join();
  ASSERT_TRUE(created.ok()) << created.error_message();
  EXPECT_EQ(res.session_id(), id);
  EXPECT_GT(poses, 0);
  EXPECT_EQ(ready.scene().SerializeAsString(), res.scene().SerializeAsString());
  ctx.TryCancel();
}

// Closing a session while its pile is generated stops the generation: CreateSession answers
// NOT_FOUND at once, and nothing is left.
TEST(Server, ClosingAGeneratingSessionStopsItsCreateSession) {
  TestServer t;
  grpc::Status created;
  auto stub = t.new_stub();
  std::thread creating([&] {
    v1::CreateSessionResponse res;
    created = rpc(*stub, &Stub::CreateSession, generator_request(25, "simbody"), res);
  });
  const std::string id = generating_session(*t.stub);
  ASSERT_FALSE(id.empty());
  v1::CloseSessionRequest close;
  close.set_session_id(id);
  v1::CloseSessionResponse closed;
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_TRUE(rpc(*t.stub, &Stub::CloseSession, close, closed).ok());
  creating.join();
  EXPECT_EQ(created.error_code(), StatusCode::NOT_FOUND) << created.error_message();
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 1.5);
  v1::ListSessionsResponse list;
  ASSERT_TRUE(rpc(*t.stub, &Stub::ListSessions, v1::ListSessionsRequest{}, list).ok());
  EXPECT_EQ(list.sessions_size(), 0);
}

TEST(Server, SaysWhatItIs) {
  TestServer t;
  v1::GetServerInfoResponse info;
  ASSERT_TRUE(rpc(*t.stub, &Stub::GetServerInfo, v1::GetServerInfoRequest{}, info).ok());
  EXPECT_EQ(info.version().rfind("adom 0.", 0), 0u) << info.version();
  EXPECT_EQ(info.default_engine(), "simbody");
  EXPECT_EQ(std::count(info.engines().begin(), info.engines().end(), "mujoco"), 1);
  EXPECT_EQ(std::count(info.selectors().begin(), info.selectors().end(), "kba"), 1);
  EXPECT_EQ(std::count(info.arm_drivers().begin(), info.arm_drivers().end(), "replay"), 1);
  EXPECT_FALSE(info.recordings());
}

}  // namespace
}  // namespace adom
