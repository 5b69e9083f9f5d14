// SPDX-License-Identifier: Apache-2.0
// What watchers and creators are told: WatchSession's events on one monotonic clock per session
// (a failed removal included), CreateSessionWatched's progress ending in the session, and
// whether a given scene stands.

#include <gtest/gtest.h>

#include <algorithm>
#include <thread>

#include "test_utilities/scenes.h"
#include "test_utilities/test_server.h"

namespace adom {
namespace {

using grpc::StatusCode;
using testing::create_session;
using testing::rpc;
using testing::TestServer;
using Stub = v1::PileService::Stub;

double simulated(const v1::RemoveResult& r) {
  double t = 0.0;
  for (const auto& p : r.phases()) t += p.simulated_time();
  return t;
}

// Reads events up to and including the first of `last` or FAILED.
std::vector<v1::WatchSessionResponse> read_until(
    grpc::ClientReader<v1::WatchSessionResponse>& reader, v1::SessionEventKind last) {
  std::vector<v1::WatchSessionResponse> events;
  v1::WatchSessionResponse e;
  while (reader.Read(&e)) {
    events.push_back(e);
    if (e.kind() == last || e.kind() == v1::SESSION_EVENT_KIND_FAILED) break;
  }
  return events;
}

TEST(WatchEvents, TellTheBoxCountAFailureAndOneClockThatNeverRunsBack) {
  TestServer t;
  const std::string id = create_session(*t.stub, testing::support_and_lone_box());
  grpc::ClientContext wctx;
  v1::WatchSessionRequest wreq;
  wreq.set_session_id(id);
  auto reader = t.stub->WatchSession(&wctx, wreq);
  ASSERT_EQ(read_until(*reader, v1::SESSION_EVENT_KIND_WATCHING).back().kind(),
            v1::SESSION_EVENT_KIND_WATCHING);

  // A box the pile does not have: the call is NOT_FOUND and watchers hear why.
  v1::RemoveObjectRequest rreq;
  rreq.set_session_id(id);
  rreq.set_object_id(99);
  v1::RemoveObjectResponse removed;
  EXPECT_EQ(rpc(*t.stub, &Stub::RemoveObject, rreq, removed).error_code(), StatusCode::NOT_FOUND);
  auto events = read_until(*reader, v1::SESSION_EVENT_KIND_SETTLED);
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[0].kind(), v1::SESSION_EVENT_KIND_REMOVING);
  EXPECT_EQ(events[0].scene().objects_size(), 3);  // the pile before the removal
  EXPECT_EQ(events[1].kind(), v1::SESSION_EVENT_KIND_FAILED);
  EXPECT_EQ(events[1].object_id(), 99);
  EXPECT_NE(events[1].error().find("no box 99"), std::string::npos) << events[1].error();

  // Two removals: the clock starts at 0 (a given scene is not simulated), rises through the
  // first removal's poses to its simulated time (settle and certificate), and the second
  // removal starts where the first ended.
  double previous = 0.0, ended = 0.0;
  for (const int box : {1, 3}) {
    rreq.set_object_id(box);
    ASSERT_TRUE(rpc(*t.stub, &Stub::RemoveObject, rreq, removed).ok());
    events = read_until(*reader, v1::SESSION_EVENT_KIND_SETTLED);
    ASSERT_GE(events.size(), 3u);
    EXPECT_EQ(events.front().kind(), v1::SESSION_EVENT_KIND_REMOVING);
    EXPECT_EQ(events.front().scene().objects_size(), box == 1 ? 3 : 2);
    EXPECT_DOUBLE_EQ(events.front().sim_time(), ended);
    for (const auto& e : events) {
      EXPECT_GE(e.sim_time(), previous) << v1::SessionEventKind_Name(e.kind());
      previous = e.sim_time();
    }
    ASSERT_EQ(events.back().kind(), v1::SESSION_EVENT_KIND_SETTLED);
    EXPECT_NEAR(events.back().sim_time(), ended + simulated(removed.result()), 1e-9);
    EXPECT_GT(simulated(removed.result()), 0.0);
    ended = events.back().sim_time();
  }
  // CLOSED, like WATCHING, tells the clock where the session left it.
  v1::CloseSessionRequest creq;
  creq.set_session_id(id);
  v1::CloseSessionResponse closed;
  ASSERT_TRUE(rpc(*t.stub, &Stub::CloseSession, creq, closed).ok());
  events = read_until(*reader, v1::SESSION_EVENT_KIND_CLOSED);
  ASSERT_FALSE(events.empty());
  EXPECT_EQ(events.back().kind(), v1::SESSION_EVENT_KIND_CLOSED);
  EXPECT_DOUBLE_EQ(events.back().sim_time(), ended);
  EXPECT_TRUE(reader->Finish().ok());
}

// A simbody session's pile is dropped in mujoco (the default hand-off): the progress says which
// engine runs each phase, in the generator's order, and what is left.
TEST(CreateSessionWatched, SaysWhichEngineRunsEachPhase) {
  TestServer t;
  v1::CreateSessionRequest req;
  req.mutable_generator()->set_seed(3);
  req.mutable_generator()->set_objects(5);
  req.mutable_physics()->set_engine("simbody");
  grpc::ClientContext ctx;
  ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(120));
  auto reader = t.stub->CreateSessionWatched(&ctx, req);
  v1::CreateSessionProgress p;
  std::vector<std::string> seen;  // "engine phase", each once, in order
  bool told_left = false;
  while (reader->Read(&p)) {
    if (!p.has_generating()) continue;
    const std::string now = p.generating().engine() + " " + p.generating().phase();
    if (seen.empty() || seen.back() != now) seen.push_back(now);
    if (p.generating().phase() == "drop")
      told_left = told_left || p.generating().left().find("simbody handoff") != std::string::npos;
  }
  ASSERT_TRUE(reader->Finish().ok());
  const std::vector<std::string> order{"mujoco drop",     "mujoco settle",
                                       "simbody handoff", "simbody certify",
                                       "ode certify:ode", "mujoco certify:mujoco"};
  // Reports come every 50 ms simulated: a phase shorter than that may go unreported.
  auto at = order.begin();
  for (const std::string& s : seen) {
    at = std::find(at, order.end(), s);
    ASSERT_NE(at, order.end()) << s << " out of order";
  }
  EXPECT_EQ(seen.front(), "mujoco drop");
  EXPECT_TRUE(told_left);
}

TEST(CreateSessionWatched, ReportsTheGenerationThenTheSessionItMade) {
  TestServer t;
  v1::CreateSessionRequest req;
  req.mutable_generator()->set_seed(3);
  req.mutable_generator()->set_objects(5);
  req.mutable_physics()->set_engine("mujoco");
  grpc::ClientContext ctx;
  ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(120));
  auto reader = t.stub->CreateSessionWatched(&ctx, req);
  v1::CreateSessionProgress p;
  std::vector<v1::CreateSessionProgress> updates;
  while (reader->Read(&p)) updates.push_back(p);
  ASSERT_TRUE(reader->Finish().ok());
  ASSERT_GE(updates.size(), 2u);
  ASSERT_TRUE(updates.back().has_created());
  const std::string id = updates.back().created().session_id();
  double last = -1.0;
  for (size_t k = 0; k + 1 < updates.size(); ++k) {
    ASSERT_TRUE(updates[k].has_generating());
    EXPECT_EQ(updates[k].generating().session_id(), id);
    EXPECT_GT(updates[k].generating().sim_time(), last);
    last = updates[k].generating().sim_time();
  }
  // The same pile as the unary call makes of the same request.
  v1::CreateSessionResponse unary;
  ASSERT_TRUE(rpc(*t.stub, &Stub::CreateSession, req, unary).ok());
  EXPECT_EQ(unary.scene().SerializeAsString(),
            updates.back().created().scene().SerializeAsString());

  // Bad input is refused as CreateSession refuses it, before anything is reported.
  req.mutable_generator()->set_objects(-3);
  grpc::ClientContext bad;
  auto refused = t.stub->CreateSessionWatched(&bad, req);
  EXPECT_FALSE(refused->Read(&p));
  const grpc::Status s = refused->Finish();
  EXPECT_EQ(s.error_code(), StatusCode::INVALID_ARGUMENT) << s.error_message();
}

TEST(CreateSession, FlagsAGivenSceneThatDoesNotStandAndRefusesItWhenStrict) {
  TestServer t;
  Scene floating = testing::support_and_lone_box();
  floating.boxes.push_back(testing::aligned_box(4, {0.2, 0.2, 0.2}, -1.0, 0, 1.5));
  v1::CreateSessionRequest req;
  *req.mutable_scene() = io::to_proto(floating);
  req.mutable_physics()->set_engine("mujoco");
  v1::CreateSessionResponse res;
  ASSERT_TRUE(rpc(*t.stub, &Stub::CreateSession, req, res).ok());
  ASSERT_TRUE(res.has_input_at_rest());
  EXPECT_FALSE(res.input_at_rest());
  EXPECT_NE(res.input_problem().find("box 4"), std::string::npos) << res.input_problem();

  // Its first removal, far from box 4, says its dU is not its own; the pile then stands, so the
  // second removal's is.
  v1::RemoveObjectRequest rreq;
  rreq.set_session_id(res.session_id());
  v1::RemoveObjectResponse removed;
  for (const int box : {3, 2}) {
    rreq.set_object_id(box);
    ASSERT_TRUE(rpc(*t.stub, &Stub::RemoveObject, rreq, removed).ok());
    ASSERT_TRUE(removed.result().has_input_at_rest());
    EXPECT_EQ(removed.result().input_at_rest(), box == 2) << "removing box " << box;
  }

  req.set_strict(true);
  const grpc::Status refused = rpc(*t.stub, &Stub::CreateSession, req, res);
  EXPECT_EQ(refused.error_code(), StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(refused.error_message().find("not at rest"), std::string::npos);
  v1::ListSessionsResponse sessions;
  ASSERT_TRUE(rpc(*t.stub, &Stub::ListSessions, v1::ListSessionsRequest{}, sessions).ok());
  EXPECT_EQ(sessions.sessions_size(), 1);  // the first session only: a refusal leaves nothing

  // A standing scene passes under strict and says so.
  *req.mutable_scene() = io::to_proto(testing::support_and_lone_box());
  ASSERT_TRUE(rpc(*t.stub, &Stub::CreateSession, req, res).ok());
  EXPECT_TRUE(res.input_at_rest());
  EXPECT_EQ(res.input_problem(), "");
}

}  // namespace
}  // namespace adom
