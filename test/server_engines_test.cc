// SPDX-License-Identifier: Apache-2.0
// adom-server's engines over loopback: a session runs on the engine it asks for, and bad physics
// or a bad choice of engines to generate with is refused with the CLI's sentence.

#include <gtest/gtest.h>

#include "adom/scene_io.h"
#include "test_utilities/scenes.h"
#include "test_utilities/test_server.h"

namespace adom {
namespace {

using grpc::StatusCode;
using testing::rpc;
using testing::TestServer;
using Stub = v1::PileService::Stub;

TEST(Server, ASessionRunsOnTheEngineItAsksForAndBadPhysicsIsRefused) {
  TestServer t;
  v1::CreateSessionRequest req;
  *req.mutable_scene() = io::to_proto(testing::support_and_lone_box());
  req.mutable_physics()->set_engine("mujoco");
  (*req.mutable_physics()->mutable_params())["timestep"] = 1e-3;
  v1::CreateSessionResponse res;
  ASSERT_TRUE(rpc(*t.stub, &Stub::CreateSession, req, res).ok());
  v1::ListSessionsResponse sessions;
  ASSERT_TRUE(rpc(*t.stub, &Stub::ListSessions, v1::ListSessionsRequest{}, sessions).ok());
  ASSERT_EQ(sessions.sessions_size(), 1);
  EXPECT_EQ(sessions.sessions(0).engine(), "mujoco");
  // Removing the support drops the box it carried 0.4 m, in this engine too.
  v1::RemoveObjectRequest remove;
  remove.set_session_id(res.session_id());
  remove.set_object_id(1);
  v1::RemoveObjectResponse removed;
  ASSERT_TRUE(rpc(*t.stub, &Stub::RemoveObject, remove, removed).ok());
  EXPECT_GT(removed.result().max_du(), 100.0);

  for (const auto& [engine, key] : {std::pair<std::string, std::string>{"bullet", "max_time"},
                                    {"mujoco", "stiffness"},
                                    {"ode", "stiffness"},
                                    {"simbody", "engine"}}) {
    v1::CreateSessionRequest bad = req;
    bad.mutable_physics()->set_engine(engine);
    bad.mutable_physics()->mutable_params()->clear();
    (*bad.mutable_physics()->mutable_params())[key] = 1.0;
    const grpc::Status s = rpc(*t.stub, &Stub::CreateSession, bad, res);
    EXPECT_EQ(s.error_code(), StatusCode::INVALID_ARGUMENT) << engine << " " << key;
    EXPECT_NE(s.error_message().find("physics"), std::string::npos) << s.error_message();
  }
  // A bad generator spec: the sentence `adom generate` gives for the same mistake.
  const std::vector<std::pair<std::vector<std::string>, std::string>> certify_cases{
      {{"bullet"}, "unknown engine 'bullet' to certify with"},
      {{"none", "ode"}, "generator: 'none' (no other engine certifies) cannot be named with"},
      {{"ode", "all"}, "generator: 'all' (every engine certifies) cannot be named with"}};
  for (const auto& [engines, sentence] : certify_cases) {
    v1::CreateSessionRequest bad;
    bad.mutable_generator()->set_objects(5);
    for (const std::string& e : engines) bad.mutable_generator()->add_certify_engines(e);
    const grpc::Status s = rpc(*t.stub, &Stub::CreateSession, bad, res);
    EXPECT_EQ(s.error_code(), StatusCode::INVALID_ARGUMENT) << sentence;
    EXPECT_NE(s.error_message().find(sentence), std::string::npos) << s.error_message();
  }
  v1::CreateSessionRequest bad;
  bad.mutable_generator()->set_objects(5);
  bad.mutable_generator()->set_drop_engine("bullet");
  const grpc::Status drop = rpc(*t.stub, &Stub::CreateSession, bad, res);
  EXPECT_EQ(drop.error_code(), StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(drop.error_message().find("generator: unknown drop engine 'bullet'"), std::string::npos)
      << drop.error_message();
  v1::CreateSessionRequest creep;  // the CLI's sentence for the same mistake
  creep.mutable_generator()->set_objects(5);
  creep.mutable_generator()->set_certify_creep(-1e-3);
  const grpc::Status negative = rpc(*t.stub, &Stub::CreateSession, creep, res);
  EXPECT_EQ(negative.error_code(), StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(negative.error_message().find("the creep bound must be in [0, 1] m/s (0: none)"),
            std::string::npos)
      << negative.error_message();
}

}  // namespace
}  // namespace adom
