// SPDX-License-Identifier: Apache-2.0
// RunTask: a whole task in a session, streamed step by step, with bad input refused before
// anything changes and a cancelled task leaving the session's pile as its steps made it.

#include <gtest/gtest.h>

#include "adom/scene_io.h"
#include "test_utilities/test_server.h"

namespace adom {
namespace {

using testing::rpc;
using testing::TestServer;
using Stub = v1::PileService::Stub;

using testing::on_mujoco;

v1::RunTaskRequest task(const std::string& session, const std::string& planner) {
  v1::RunTaskRequest req;
  req.set_session_id(session);
  req.set_planner(planner);
  return req;
}

struct Streamed {
  std::vector<v1::TaskStep> steps;
  std::optional<v1::TaskResult> result;
  grpc::Status status;
};

Streamed run(Stub& stub, const v1::RunTaskRequest& req, int cancel_after = -1) {
  grpc::ClientContext ctx;
  ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(120));
  auto reader = stub.RunTask(&ctx, req);
  Streamed out;
  v1::RunTaskResponse m;
  while (reader->Read(&m)) {
    if (m.has_step()) out.steps.push_back(m.step());
    if (m.has_result()) out.result = m.result();
    if (static_cast<int>(out.steps.size()) == cancel_after) ctx.TryCancel();
  }
  out.status = reader->Finish();
  return out;
}

v1::Scene scene_of(Stub& stub, const std::string& id) {
  v1::GetSceneRequest req;
  req.set_session_id(id);
  v1::GetSceneResponse res;
  EXPECT_TRUE(rpc(stub, &Stub::GetScene, req, res).ok());
  return res.scene();
}

TEST(ServerTasks, StreamsEveryStepThenTheResult) {
  TestServer t(on_mujoco());
  const std::string id = testing::create_session(*t.stub, testing::support_and_lone_box());
  const Streamed s = run(*t.stub, task(id, "greedy:kba"));
  ASSERT_TRUE(s.status.ok()) << s.status.error_message();
  ASSERT_EQ(s.steps.size(), 3u);
  EXPECT_EQ(s.steps[0].removed(), 2);  // the carried box before its support
  EXPECT_EQ(s.steps[2].boxes_left(), 0);
  ASSERT_TRUE(s.result);
  EXPECT_TRUE(s.result->cleared());
  EXPECT_EQ(s.result->steps_size(), 3);
  EXPECT_EQ(s.result->planner(), "greedy:kba");
  EXPECT_EQ(scene_of(*t.stub, id).objects_size(), 0);  // the session's pile is the task's
  // And retrieval of the support takes its load first, leaving the lone box.
  const std::string again = testing::create_session(*t.stub, testing::support_and_lone_box());
  v1::RunTaskRequest r = task(again, "retrieve");
  r.set_task(v1::TASK_KIND_RETRIEVE);
  r.set_target(1);
  const Streamed got = run(*t.stub, r);
  ASSERT_TRUE(got.status.ok()) << got.status.error_message();
  ASSERT_EQ(got.steps.size(), 2u);
  EXPECT_TRUE(got.result->target_removed());
  EXPECT_EQ(scene_of(*t.stub, again).objects_size(), 1);
}

TEST(ServerTasks, RefusesBadPlannersAndTargetsWithNothingChanged) {
  TestServer t(on_mujoco());
  const std::string id = testing::create_session(*t.stub, testing::support_and_lone_box());
  v1::RunTaskRequest absent = task(id, "retrieve");
  absent.set_task(v1::TASK_KIND_RETRIEVE);
  absent.set_target(42);
  v1::RunTaskRequest no_target = task(id, "retrieve");
  no_target.set_task(v1::TASK_KIND_RETRIEVE);
  v1::RunTaskRequest bad_param = task(id, "lookahead");
  (*bad_param.mutable_params())["depth"] = 0;
  for (const v1::RunTaskRequest& req : {task(id, "nope"), task(id, "greedy:nope"),
                                        task(id, "oracle:kba"), bad_param, absent, no_target}) {
    const Streamed s = run(*t.stub, req);
    EXPECT_EQ(s.status.error_code(), grpc::StatusCode::INVALID_ARGUMENT)
        << req.planner() << ": " << s.status.error_message();
    EXPECT_TRUE(s.steps.empty());
  }
  EXPECT_EQ(scene_of(*t.stub, id).objects_size(), 3);
  EXPECT_EQ(run(*t.stub, task("no-such-session", "greedy")).status.error_code(),
            grpc::StatusCode::NOT_FOUND);
}

TEST(ServerTasks, ACancelledTaskLeavesThePileAsItsStepsMadeIt) {
  TestServer t(on_mujoco());
  Scene stack;
  for (int k = 0; k < 5; ++k)
    stack.boxes.push_back(testing::aligned_box(k + 1, {0.4, 0.4, 0.1}, 0, 0, 0.1 * k));
  const std::string id = testing::create_session(*t.stub, stack);
  const Streamed s = run(*t.stub, task(id, "greedy:kba"), /*cancel_after=*/2);
  EXPECT_EQ(s.status.error_code(), grpc::StatusCode::CANCELLED) << s.status.error_message();
  ASSERT_GE(s.steps.size(), 2u);
  // What was removed is gone and nothing else: the pile is the last streamed step's, or one
  // more removal's if the cancel came while that one was already done.
  const v1::Scene now = scene_of(*t.stub, id);
  EXPECT_TRUE(now.objects_size() == 3 || now.objects_size() == 2) << now.objects_size();
  for (const auto& b : now.objects())
    for (const auto& step : s.steps) EXPECT_NE(b.id(), step.removed());
  // The session is free again: another task finishes the pile.
  const Streamed rest = run(*t.stub, task(id, "greedy:kba"));
  ASSERT_TRUE(rest.status.ok()) << rest.status.error_message();
  EXPECT_TRUE(rest.result->cleared());
}

}  // namespace
}  // namespace adom
