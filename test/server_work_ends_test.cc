// SPDX-License-Identifier: Apache-2.0
// Work that always ends, against the adom-server binary: physics no engine can build is refused
// when the session is made; stiff, precise physics stops at the call's deadline, its session's
// close and SIGTERM, and leaves the core idle; an idle connection does not hold a shutdown.
// Bounds are generous (deadline + 0.5 s, idle within 1 s, exit within 2 s): the machines are
// shared.

#include <gtest/gtest.h>

#include <thread>

#include "test_utilities/scenes.h"
#include "test_utilities/server_binary.h"
#include "test_utilities/test_server.h"

namespace adom {
namespace {

using grpc::StatusCode;
using testing::rpc;
using Stub = v1::PileService::Stub;
using Seconds = std::chrono::duration<double>;

using Binary = testing::ServerBinary;

v1::CreateSessionRequest with_physics(const Scene& scene,
                                      const std::map<std::string, double>& params,
                                      const std::string& engine = "simbody") {
  v1::CreateSessionRequest req;
  *req.mutable_scene() = io::to_proto(scene);
  req.mutable_physics()->set_engine(engine);
  for (const auto& [k, v] : params) (*req.mutable_physics()->mutable_params())[k] = v;
  return req;
}

// The stiff, precise physics: a removal under it never comes to rest (rest speeds of
// 1e-12) and each simulated millisecond costs thousands of tiny steps.
const std::map<std::string, double> kStiff = {{"accuracy", 1e-6},   {"stiffness", 1e10},
                                              {"max_time", 3600},   {"rest_speed", 1e-12},
                                              {"rest_spin", 1e-12}, {"tangential_stiffness", 1e10}};

std::string stiff_session(Stub& stub) {
  v1::CreateSessionResponse res;
  const grpc::Status s =
      rpc(stub, &Stub::CreateSession, with_physics(testing::support_and_lone_box(), kStiff), res);
  EXPECT_TRUE(s.ok()) << s.error_message();
  return res.session_id();
}

v1::RemoveObjectRequest removal(const std::string& session, int id) {
  v1::RemoveObjectRequest req;
  req.set_session_id(session);
  req.set_object_id(id);
  return req;
}

TEST(WorkEnds, PhysicsNoEngineCanRunIsRefusedWhenTheSessionIsMade) {
  Binary server;
  const Scene pile = testing::support_and_lone_box();
  const std::pair<std::map<std::string, double>, std::string> refused[] = {
      {{{"fixed_step", 1e-300}}, "fixed_step"},  // inside [0, 0.01], but the clock never moves
      {{{"fixed_step", 4.9e-324}}, "fixed_step"},
      {{{"accuracy", 1e-8}}, "accuracy"},
      {{{"certify_time", 3600}}, "certify_time"},
  };
  v1::CreateSessionResponse res;
  for (const auto& [params, word] : refused) {
    const grpc::Status s = rpc(*server.stub, &Stub::CreateSession, with_physics(pile, params), res);
    EXPECT_EQ(s.error_code(), StatusCode::INVALID_ARGUMENT) << word;
    EXPECT_NE(s.error_message().find(word), std::string::npos) << s.error_message();
  }
  // The same through a generator: refused before anything is simulated, and no session is left
  // (one reserved for the pile is closed again).
  v1::CreateSessionRequest generated = with_physics(pile, {{"fixed_step", 1e-300}});
  generated.mutable_generator()->set_seed(3);
  generated.mutable_generator()->set_objects(5);
  const grpc::Status g = rpc(*server.stub, &Stub::CreateSession, generated, res);
  EXPECT_EQ(g.error_code(), StatusCode::INVALID_ARGUMENT) << g.error_message();
  EXPECT_NE(g.error_message().find("fixed_step"), std::string::npos) << g.error_message();
  v1::ListSessionsResponse list;
  ASSERT_TRUE(rpc(*server.stub, &Stub::ListSessions, v1::ListSessionsRequest{}, list).ok());
  EXPECT_EQ(list.sessions_size(), 0);
  // A first contact buffer MuJoCo could not allocate (about 60 GiB of contact rows, once refused
  // here) is only a guess that trades memory for speed: the engine starts from the most that fits
  // its bound instead, and the session is made within it.
  const grpc::Status s = rpc(*server.stub, &Stub::CreateSession,
                             with_physics(pile, {{"contacts_per_box", 1000}}, "mujoco"), res);
  EXPECT_TRUE(s.ok()) << s.error_message();
  EXPECT_LT(testing::proc_status(server.child.pid, "VmHWM"), 1400L * 1024);
}

TEST(WorkEnds, StiffPhysicsStopsAtTheDeadlineAndTheCoreGoesIdle) {
  Binary server;
  const std::string id = stiff_session(*server.stub);
  v1::RemoveObjectResponse res;
  const auto t0 = std::chrono::steady_clock::now();
  const grpc::Status s =
      rpc(*server.stub, &Stub::RemoveObject, removal(id, 3), res, std::chrono::seconds(3));
  EXPECT_EQ(s.error_code(), StatusCode::DEADLINE_EXCEEDED) << s.error_message();
  EXPECT_LT(Seconds(std::chrono::steady_clock::now() - t0).count(), 3.5);
  std::this_thread::sleep_for(std::chrono::seconds(1));
  EXPECT_LT(server.cpu_over(1.0), 0.3) << "the removal went on after its deadline";
  // The session is free again: a cheap call on it does not wait.
  v1::GetSceneRequest get;
  get.set_session_id(id);
  v1::GetSceneResponse scene;
  EXPECT_TRUE(rpc(*server.stub, &Stub::GetScene, get, scene, std::chrono::seconds(2)).ok());
  v1::ObserveRequest look;
  look.set_session_id(id);
  v1::ObserveResponse seen;
  EXPECT_TRUE(rpc(*server.stub, &Stub::Observe, look, seen, std::chrono::seconds(2)).ok());
}

// The server fuzzer's case: a check interval under half a fixed step once took no step at all,
// so the scene's certificate never ended, never polled its deadline, and held a core for good.
// Now the session is made (each check takes one 10 ms step) and the server goes idle after.
TEST(WorkEnds, ACheckIntervalUnderHalfAStepEndsOnEveryFixedStepEngine) {
  Binary server;
  for (const std::string engine : {"mujoco", "ode"}) {
    v1::CreateSessionResponse res;
    const grpc::Status s = rpc(*server.stub, &Stub::CreateSession,
                               with_physics(testing::support_and_lone_box(),
                                            {{"timestep", 0.01}, {"check_interval", 1e-3}}, engine),
                               res, std::chrono::seconds(10));
    EXPECT_TRUE(s.ok()) << engine << ": " << s.error_message();
    EXPECT_TRUE(res.input_at_rest()) << engine;
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  EXPECT_LT(server.cpu_over(1.0), 0.3) << "a call went on after it answered";
}

// The server fuzzer's case (2026-12-19): physics on which Simbody's integrator gives up (a NaN
// inertia) was answered INTERNAL, as if the server had failed. It is the request's physics:
// INVALID_ARGUMENT with the reason, and the session's pile is unchanged.
TEST(WorkEnds, PhysicsThatDivergesIsRefusedAndChangesNothing) {
  Binary server;
  v1::CreateSessionResponse made;
  ASSERT_TRUE(rpc(*server.stub, &Stub::CreateSession,
                  with_physics(testing::support_and_lone_box(), testing::kDivergingSimbodyPhysics),
                  made, std::chrono::seconds(20))
                  .ok());
  v1::RemoveObjectResponse res;
  const grpc::Status s = rpc(*server.stub, &Stub::RemoveObject, removal(made.session_id(), 2), res,
                             std::chrono::seconds(20));
  EXPECT_EQ(s.error_code(), StatusCode::INVALID_ARGUMENT) << s.error_message();
  EXPECT_NE(s.error_message().find("diverged"), std::string::npos) << s.error_message();
  v1::GetSceneRequest get;
  get.set_session_id(made.session_id());
  v1::GetSceneResponse scene;
  ASSERT_TRUE(rpc(*server.stub, &Stub::GetScene, get, scene).ok());
  EXPECT_EQ(scene.scene().objects_size(), 3);
}

TEST(WorkEnds, StiffDbaAndAStiffGenerationStopAtTheirDeadlines) {
  Binary server;
  const std::string id = stiff_session(*server.stub);
  v1::SelectObjectRequest dba = testing::select_request(id, "dba");
  (*dba.mutable_params())["horizon"] = 20;
  v1::SelectObjectResponse sel;
  auto t0 = std::chrono::steady_clock::now();
  grpc::Status s = rpc(*server.stub, &Stub::SelectObject, dba, sel, std::chrono::seconds(2));
  EXPECT_EQ(s.error_code(), StatusCode::DEADLINE_EXCEEDED) << s.error_message();
  EXPECT_LT(Seconds(std::chrono::steady_clock::now() - t0).count(), 2.5);

  v1::CreateSessionRequest gen;
  gen.mutable_generator()->set_seed(3);
  gen.mutable_generator()->set_objects(10);
  for (const auto& [k, v] : kStiff) (*gen.mutable_physics()->mutable_params())[k] = v;
  v1::CreateSessionResponse created;
  t0 = std::chrono::steady_clock::now();
  s = rpc(*server.stub, &Stub::CreateSession, gen, created, std::chrono::seconds(2));
  EXPECT_EQ(s.error_code(), StatusCode::DEADLINE_EXCEEDED) << s.error_message();
  EXPECT_LT(Seconds(std::chrono::steady_clock::now() - t0).count(), 2.5);
  std::this_thread::sleep_for(std::chrono::seconds(1));
  EXPECT_LT(server.cpu_over(1.0), 0.3) << "a rollout or the generation went on";
  v1::ListSessionsResponse list;
  ASSERT_TRUE(rpc(*server.stub, &Stub::ListSessions, v1::ListSessionsRequest{}, list).ok());
  EXPECT_EQ(list.sessions_size(), 1);  // the stiff session; no orphan of the generation
}

// A stiff removal of box 3 on a session of its own, running on its own connection for half a
// second before the constructor returns.
class StiffRemoval {
 public:
  explicit StiffRemoval(const Binary& server)
      : stub_(v1::PileService::NewStub(server.channel)), id_(stiff_session(*server.stub)) {
    thread_ = std::thread([this] {
      v1::RemoveObjectResponse res;
      status_ = rpc(*stub_, &Stub::RemoveObject, removal(id_, 3), res, std::chrono::seconds(60));
    });
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
  }
  ~StiffRemoval() {
    if (thread_.joinable()) thread_.join();
  }
  const std::string& session() const { return id_; }
  grpc::Status join() {
    thread_.join();
    return status_;
  }

 private:
  std::unique_ptr<Stub> stub_;
  std::string id_;
  grpc::Status status_;
  std::thread thread_;
};

TEST(WorkEnds, ClosingTheSessionStopsItsStiffRemoval) {
  Binary server;
  StiffRemoval running(server);
  v1::CloseSessionRequest close;
  close.set_session_id(running.session());
  v1::CloseSessionResponse closed;
  ASSERT_TRUE(rpc(*server.stub, &Stub::CloseSession, close, closed).ok());
  const auto t0 = std::chrono::steady_clock::now();
  const grpc::Status s = running.join();
  EXPECT_EQ(s.error_code(), StatusCode::NOT_FOUND) << s.error_message();
  EXPECT_LT(Seconds(std::chrono::steady_clock::now() - t0).count(), 1.0);
  EXPECT_LT(server.cpu_over(1.0), 0.3);
}

TEST(WorkEnds, SigtermWithStiffWorkRunningExitsWithinTwoSeconds) {
  Binary server({"--grace", "1"});
  StiffRemoval running(server);
  double seconds = 0;
  EXPECT_EQ(server.terminate(seconds), 0);
  EXPECT_LT(seconds, 2.0);
  const grpc::Status s = running.join();
  EXPECT_EQ(s.error_code(), StatusCode::UNAVAILABLE) << s.error_message();
}

TEST(WorkEnds, AnIdleConnectionDoesNotHoldSigtermForTheGrace) {
  Binary server({"--grace", "10"});
  v1::GetServerInfoResponse info;
  ASSERT_TRUE(rpc(*server.stub, &Stub::GetServerInfo, v1::GetServerInfoRequest{}, info).ok());
  // The channel stays connected and idle.
  double seconds = 0;
  EXPECT_EQ(server.terminate(seconds), 0);
  EXPECT_LT(seconds, 2.0) << "the idle client held the shutdown";
}

}  // namespace
}  // namespace adom
