// SPDX-License-Identifier: Apache-2.0
// adom-server end to end over loopback: every RPC, every bad-input class and its status code,
// limits, deadlines, the token and the plug-in.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <thread>

#include "adom/generator.h"
#include "adom/io/gltf.h"
#include "adom/observation.h"
#include "adom/scene_io.h"
#include "grpc/health/v1/health.grpc.pb.h"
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

TEST(Server, EveryRpcOnAHandBuiltPile) {
  TestServer t;
  const std::string id = create_session(*t.stub, testing::support_and_lone_box());
  ASSERT_FALSE(id.empty());

  v1::ObserveRequest oreq;
  oreq.set_session_id(id);
  v1::ObserveResponse obs;
  ASSERT_TRUE(rpc(*t.stub, &Stub::Observe, oreq, obs).ok());
  ASSERT_EQ(obs.objects_size(), 3);
  EXPECT_EQ(obs.mode(), v1::KNOWLEDGE_MODE_FULL);
  // Box 2 rests on box 1: its contact with 1 points down.
  const auto& carried = obs.objects(1);
  ASSERT_EQ(carried.box().id(), 2);
  ASSERT_EQ(carried.contacts_size(), 1);
  EXPECT_EQ(carried.contacts(0).other(), 1);
  EXPECT_NEAR(carried.contacts(0).normal().z(), -1.0, 1e-9);

  v1::ListSelectorsResponse list;
  ASSERT_TRUE(rpc(*t.stub, &Stub::ListSelectors, v1::ListSelectorsRequest{}, list).ok());
  std::set<std::string> names;
  for (const auto& s : list.selectors()) names.insert(s.name());
  EXPECT_TRUE(names.count("cha") && names.count("dba") && names.count("kba"));

  // KBA: box 2 (nothing on it, supported from below only) or box 3 are safe; the support is not.
  v1::SelectObjectResponse sel;
  ASSERT_TRUE(rpc(*t.stub, &Stub::SelectObject, select_request(id, "kba"), sel).ok());
  ASSERT_TRUE(sel.result().has_selected());
  EXPECT_NE(sel.result().selected(), 1);
  EXPECT_EQ(sel.result().ranks_size(), 3);

  // Watch while removing the support: REMOVING, some POSES, SETTLED with the carried box fallen.
  grpc::ClientContext wctx;
  v1::WatchSessionRequest wreq;
  wreq.set_session_id(id);
  auto reader = t.stub->WatchSession(&wctx, wreq);
  v1::WatchSessionResponse first;
  ASSERT_TRUE(reader->Read(&first));
  EXPECT_EQ(first.kind(), v1::SESSION_EVENT_KIND_WATCHING);
  EXPECT_EQ(first.scene().objects_size(), 3);

  v1::RemoveObjectRequest rreq;
  rreq.set_session_id(id);
  rreq.set_object_id(1);
  v1::RemoveObjectResponse removed;
  ASSERT_TRUE(rpc(*t.stub, &Stub::RemoveObject, rreq, removed).ok());
  EXPECT_EQ(removed.scene().objects_size(), 2);
  EXPECT_GT(removed.result().max_du(), 100.0);  // box 2 (41.4 kg) falls 0.4 m: 162 J
  EXPECT_FALSE(removed.within_threshold());

  std::vector<v1::SessionEventKind> kinds;
  v1::WatchSessionResponse event;
  while (reader->Read(&event)) {
    kinds.push_back(event.kind());
    if (event.kind() == v1::SESSION_EVENT_KIND_SETTLED) {
      EXPECT_NEAR(event.result().max_du(), removed.result().max_du(), 1e-12);
      break;
    }
  }
  ASSERT_GE(kinds.size(), 3u);
  EXPECT_EQ(kinds.front(), v1::SESSION_EVENT_KIND_REMOVING);
  EXPECT_EQ(kinds[1], v1::SESSION_EVENT_KIND_POSES);
  EXPECT_EQ(kinds.back(), v1::SESSION_EVENT_KIND_SETTLED);

  v1::GetSceneRequest greq;
  greq.set_session_id(id);
  v1::GetSceneResponse scene;
  ASSERT_TRUE(rpc(*t.stub, &Stub::GetScene, greq, scene).ok());
  EXPECT_EQ(scene.scene().objects_size(), 2);
  ASSERT_EQ(scene.removed_size(), 1);
  EXPECT_EQ(scene.removed(0), 1);
  EXPECT_TRUE(scene.glb().empty());  // only when asked for
  greq.set_gltf(true);
  ASSERT_TRUE(rpc(*t.stub, &Stub::GetScene, greq, scene).ok());
  EXPECT_EQ(scene.glb(), *io::scene_to_gltf(*io::from_proto(scene.scene())));  // adom export's
  greq.set_gltf(false);

  v1::ListSessionsResponse sessions;
  ASSERT_TRUE(rpc(*t.stub, &Stub::ListSessions, v1::ListSessionsRequest{}, sessions).ok());
  ASSERT_EQ(sessions.sessions_size(), 1);
  EXPECT_EQ(sessions.sessions(0).objects(), 2);

  v1::CloseSessionRequest creq;
  creq.set_session_id(id);
  v1::CloseSessionResponse closed;
  ASSERT_TRUE(rpc(*t.stub, &Stub::CloseSession, creq, closed).ok());
  ASSERT_TRUE(reader->Read(&event));
  EXPECT_EQ(event.kind(), v1::SESSION_EVENT_KIND_CLOSED);
  EXPECT_TRUE(reader->Finish().ok());
  EXPECT_EQ(rpc(*t.stub, &Stub::GetScene, greq, scene).error_code(), StatusCode::NOT_FOUND);
}

TEST(Server, CreatesAGeneratedPileAndObservesItPartially) {
  TestServer t;
  v1::CreateSessionRequest req;
  req.mutable_generator()->set_seed(5);
  req.mutable_generator()->set_objects(5);
  req.mutable_generator()->set_drop_engine("simbody");  // the pile below was chosen before hand-off
  v1::CreateSessionResponse res;
  ASSERT_TRUE(rpc(*t.stub, &Stub::CreateSession, req, res).ok());
  // The same pile the library generates from that seed and drop engine.
  PileSpec spec;
  spec.seed = 5;
  spec.objects = 5;
  CertifyPolicy dropped_in_simbody;
  dropped_in_simbody.drop_engine = "simbody";
  const auto pile = generate_pile(spec, PhysicsParams{}, dropped_in_simbody);
  ASSERT_TRUE(pile);
  EXPECT_EQ(scene_to_json(*io::from_proto(res.scene())), scene_to_json(pile->pile));

  v1::ObserveRequest oreq;
  oreq.set_session_id(res.session_id());
  oreq.mutable_knowledge()->set_mode(v1::KNOWLEDGE_MODE_PARTIAL);
  v1::ObserveResponse obs;
  ASSERT_TRUE(rpc(*t.stub, &Stub::Observe, oreq, obs).ok());
  EXPECT_EQ(obs.objects_size() + obs.hidden_size(), 5);
  for (const auto& o : obs.objects()) EXPECT_GE(o.visible_vertices(), 5);
  EXPECT_EQ(obs.mode(), v1::KNOWLEDGE_MODE_PARTIAL);
  // A selection answers in the enum it was asked in.
  v1::SelectObjectRequest sreq;
  sreq.set_session_id(res.session_id());
  sreq.set_selector("cha");
  *sreq.mutable_knowledge() = oreq.knowledge();
  v1::SelectObjectResponse sel;
  ASSERT_TRUE(rpc(*t.stub, &Stub::SelectObject, sreq, sel).ok());
  EXPECT_EQ(sel.result().knowledge(), v1::KNOWLEDGE_MODE_PARTIAL);
  EXPECT_EQ(sel.result().observed_size(), obs.objects_size());

  // Both readings of partial knowledge give what the library observes; this pile has an observed
  // box touching a hidden one, so the readings differ.
  int contacts[2] = {0, 0};
  for (const bool known : {false, true}) {
    oreq.mutable_knowledge()->set_hidden_contacts_known(known);
    ASSERT_TRUE(rpc(*t.stub, &Stub::Observe, oreq, obs).ok());
    ObserveOptions options;
    options.knowledge = Knowledge::kPartial;
    options.hidden_contacts_known = known;
    const auto expected = observe(pile->pile, options);
    ASSERT_TRUE(expected);
    ASSERT_EQ(obs.objects_size(), static_cast<int>(expected->boxes.size()));
    for (int i = 0; i < obs.objects_size(); ++i) {
      EXPECT_EQ(obs.objects(i).box().id(), expected->boxes[i].box.id);
      EXPECT_EQ(obs.objects(i).contacts_size(),
                static_cast<int>(expected->boxes[i].contacts.size()))
          << known;
      contacts[known] += obs.objects(i).contacts_size();
    }
  }
  EXPECT_GT(contacts[1], contacts[0]);

  // The unknown space and each box's hidden evidence are the library's, cells on request.
  oreq.mutable_knowledge()->set_hidden_contacts_known(false);
  oreq.set_unknown_cells(true);
  ASSERT_TRUE(rpc(*t.stub, &Stub::Observe, oreq, obs).ok());
  ObserveOptions options;
  options.knowledge = Knowledge::kPartial;
  const auto expected = observe(pile->pile, options);
  ASSERT_TRUE(expected && expected->unknown);
  EXPECT_EQ(obs.unknown().cells_size(), static_cast<int>(expected->unknown->cells().size()));
  EXPECT_DOUBLE_EQ(obs.unknown().volume(), expected->unknown->volume());
  EXPECT_DOUBLE_EQ(obs.unknown().resolution(), 0.02);
  for (int i = 0; i < obs.objects_size(); ++i) {
    EXPECT_EQ(obs.objects(i).evidence().may_carry_hidden(), expected->boxes[i].may_carry_hidden);
    EXPECT_EQ(obs.objects(i).evidence().supported_by_hidden(),
              expected->boxes[i].supported_by_hidden);
  }
}

// Every class of bad scene the file parser rejects is INVALID_ARGUMENT over the wire too.
TEST(Server, RejectsEveryBadSceneClassWithInvalidArgument) {
  TestServer t;
  const v1::Scene good = io::to_proto(testing::support_and_lone_box());
  std::vector<std::pair<std::string, std::function<void(v1::Scene&)>>> cases{
      {"nan size", [](v1::Scene& s) { s.mutable_objects(0)->mutable_size()->set_x(NAN); }},
      {"infinite position",
       [](v1::Scene& s) {
         s.mutable_objects(0)->mutable_pose()->mutable_position()->set_x(INFINITY);
       }},
      {"zero size", [](v1::Scene& s) { s.mutable_objects(0)->mutable_size()->set_y(0); }},
      {"absurd size", [](v1::Scene& s) { s.mutable_objects(0)->mutable_size()->set_z(1e6); }},
      {"zero quaternion",
       [](v1::Scene& s) {
         auto* q = s.mutable_objects(0)->mutable_pose()->mutable_orientation();
         q->set_w(0), q->set_x(0), q->set_y(0), q->set_z(0);
       }},
      {"non-unit quaternion",
       [](v1::Scene& s) { s.mutable_objects(0)->mutable_pose()->mutable_orientation()->set_w(2); }},
      {"zero density", [](v1::Scene& s) { s.mutable_objects(0)->set_density(0); }},
      {"below ground",
       [](v1::Scene& s) { s.mutable_objects(2)->mutable_pose()->mutable_position()->set_z(0.0); }},
      {"overlap",
       [](v1::Scene& s) { s.mutable_objects(2)->mutable_pose()->mutable_position()->set_x(0.1); }},
      {"duplicate id", [](v1::Scene& s) { s.mutable_objects(1)->set_id(1); }},
      {"zero id", [](v1::Scene& s) { s.mutable_objects(1)->set_id(0); }},
      {"missing density", [](v1::Scene& s) { s.mutable_objects(1)->clear_density(); }},
      {"missing size", [](v1::Scene& s) { s.mutable_objects(1)->clear_size(); }},
  };
  for (const auto& [name, spoil] : cases) {
    v1::CreateSessionRequest req;
    *req.mutable_scene() = good;
    spoil(*req.mutable_scene());
    v1::CreateSessionResponse res;
    const grpc::Status s = rpc(*t.stub, &Stub::CreateSession, req, res);
    EXPECT_EQ(s.error_code(), StatusCode::INVALID_ARGUMENT) << name;
    EXPECT_FALSE(s.error_message().empty()) << name;
  }
  v1::CreateSessionResponse res;
  EXPECT_EQ(rpc(*t.stub, &Stub::CreateSession, v1::CreateSessionRequest{}, res).error_code(),
            StatusCode::INVALID_ARGUMENT);
  v1::CreateSessionRequest hw;
  *hw.mutable_scene() = good;
  hw.set_backend(v1::BACKEND_HARDWARE);  // with no rig
  EXPECT_EQ(rpc(*t.stub, &Stub::CreateSession, hw, res).error_code(), StatusCode::INVALID_ARGUMENT);
  v1::CreateSessionRequest gen;
  gen.mutable_generator()->set_objects(-3);
  EXPECT_EQ(rpc(*t.stub, &Stub::CreateSession, gen, res).error_code(),
            StatusCode::INVALID_ARGUMENT);
}

TEST(Server, AnswersBadRequestsWithTheirStatusCodes) {
  TestServer t;
  const std::string id = create_session(*t.stub, testing::support_and_lone_box());
  v1::SelectObjectResponse sel;
  EXPECT_EQ(rpc(*t.stub, &Stub::SelectObject, select_request("nope", "kba"), sel).error_code(),
            StatusCode::NOT_FOUND);
  EXPECT_EQ(rpc(*t.stub, &Stub::SelectObject, select_request(id, "xyz"), sel).error_code(),
            StatusCode::NOT_FOUND);
  auto bad_param = select_request(id, "kba");
  (*bad_param.mutable_params())["up_tolerance"] = 7;
  EXPECT_EQ(rpc(*t.stub, &Stub::SelectObject, bad_param, sel).error_code(),
            StatusCode::INVALID_ARGUMENT);
  (*bad_param.mutable_params()).clear();
  (*bad_param.mutable_params())["nonsense"] = 1;
  EXPECT_EQ(rpc(*t.stub, &Stub::SelectObject, bad_param, sel).error_code(),
            StatusCode::INVALID_ARGUMENT);
  auto bad_mode = select_request(id, "kba");
  bad_mode.mutable_knowledge()->set_mode(static_cast<v1::KnowledgeMode>(42));
  EXPECT_EQ(rpc(*t.stub, &Stub::SelectObject, bad_mode, sel).error_code(),
            StatusCode::INVALID_ARGUMENT);
  auto inside = select_request(id, "kba");
  inside.mutable_knowledge()->set_mode(v1::KNOWLEDGE_MODE_PARTIAL);
  auto* v = inside.mutable_knowledge()->mutable_viewpoint();
  v->set_x(0), v->set_y(0), v->set_z(0.2);  // inside the support
  EXPECT_EQ(rpc(*t.stub, &Stub::SelectObject, inside, sel).error_code(),
            StatusCode::INVALID_ARGUMENT);
  v->clear_z();
  EXPECT_EQ(rpc(*t.stub, &Stub::SelectObject, inside, sel).error_code(),
            StatusCode::INVALID_ARGUMENT);
  for (const double resolution : {0.0, -0.02, 1e-5, 0.5}) {
    auto coarse = select_request(id, "osea");
    coarse.mutable_knowledge()->set_mode(v1::KNOWLEDGE_MODE_PARTIAL);
    coarse.mutable_knowledge()->set_unknown_resolution(resolution);
    const grpc::Status s = rpc(*t.stub, &Stub::SelectObject, coarse, sel);
    EXPECT_EQ(s.error_code(), StatusCode::INVALID_ARGUMENT) << resolution;
    EXPECT_NE(s.error_message().find("resolution"), std::string::npos) << s.error_message();
  }

  v1::RemoveObjectRequest rreq;
  rreq.set_session_id(id);
  rreq.set_object_id(99);
  v1::RemoveObjectResponse rres;
  EXPECT_EQ(rpc(*t.stub, &Stub::RemoveObject, rreq, rres).error_code(), StatusCode::NOT_FOUND);
  rreq.set_object_id(3);
  rreq.set_max_du(NAN);
  EXPECT_EQ(rpc(*t.stub, &Stub::RemoveObject, rreq, rres).error_code(),
            StatusCode::INVALID_ARGUMENT);
  rreq.clear_max_du();
  ASSERT_TRUE(rpc(*t.stub, &Stub::RemoveObject, rreq, rres).ok());
  EXPECT_TRUE(rres.within_threshold());  // the lone box supports nothing
  const grpc::Status twice = rpc(*t.stub, &Stub::RemoveObject, rreq, rres);
  EXPECT_EQ(twice.error_code(), StatusCode::FAILED_PRECONDITION);
  EXPECT_NE(twice.error_message().find("already removed"), std::string::npos);
  v1::CloseSessionResponse closed;
  v1::CloseSessionRequest creq;
  creq.set_session_id("nope");
  EXPECT_EQ(rpc(*t.stub, &Stub::CloseSession, creq, closed).error_code(), StatusCode::NOT_FOUND);
}

TEST(Server, EnforcesItsLimits) {
  server::ServerOptions o;
  o.limits.max_sessions = 2;
  o.limits.max_boxes = 3;
  o.limits.idle_expiry = std::chrono::seconds(1);
  o.max_message_bytes = 64 * 1024;
  TestServer t(o);
  const Scene pile = testing::support_and_lone_box();
  const std::string a = create_session(*t.stub, pile);
  create_session(*t.stub, pile);
  v1::CreateSessionRequest req;
  *req.mutable_scene() = io::to_proto(pile);
  v1::CreateSessionResponse res;
  EXPECT_EQ(rpc(*t.stub, &Stub::CreateSession, req, res).error_code(),
            StatusCode::RESOURCE_EXHAUSTED);

  Scene four = pile;
  four.boxes.push_back(testing::aligned_box(4, {0.2, 0.2, 0.2}, -2, 0, 0));
  *req.mutable_scene() = io::to_proto(four);
  EXPECT_EQ(rpc(*t.stub, &Stub::CreateSession, req, res).error_code(),
            StatusCode::RESOURCE_EXHAUSTED);

  v1::SelectObjectRequest big = select_request(a, std::string(100 * 1024, 'x'));
  v1::SelectObjectResponse sel;
  EXPECT_EQ(rpc(*t.stub, &Stub::SelectObject, big, sel).error_code(),
            StatusCode::RESOURCE_EXHAUSTED);

  // Idle sessions expire: after 2.5 s both are gone and a new one fits.
  std::this_thread::sleep_for(std::chrono::milliseconds(2500));
  v1::GetSceneRequest g;
  g.set_session_id(a);
  v1::GetSceneResponse scene;
  EXPECT_EQ(rpc(*t.stub, &Stub::GetScene, g, scene).error_code(), StatusCode::NOT_FOUND);
  *req.mutable_scene() = io::to_proto(pile);
  EXPECT_TRUE(rpc(*t.stub, &Stub::CreateSession, req, res).ok());
}

TEST(Server, ADeadlineShorterThanADbaSelectionReturnsQuickly) {
  TestServer t;
  const std::string id = create_session(*t.stub, sliding_pair());
  auto slow = select_request(id, "dba");
  (*slow.mutable_params())["horizon"] = 20;
  (*slow.mutable_params())["shortcuts"] = 0;
  (*slow.mutable_params())["peak"] = 0;
  v1::SelectObjectResponse sel;
  const auto t0 = std::chrono::steady_clock::now();
  const grpc::Status s =
      rpc(*t.stub, &Stub::SelectObject, slow, sel, std::chrono::milliseconds(100));
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(s.error_code(), StatusCode::DEADLINE_EXCEEDED);
  EXPECT_LT(seconds, 1.0);  // the rollouts poll the deadline every 10 ms of simulated time
  // The server is still healthy and the session usable (its lock was released).
  auto health = grpc::health::v1::Health::NewStub(t.channel);
  grpc::health::v1::HealthCheckResponse h;
  grpc::ClientContext hctx;
  ASSERT_TRUE(health->Check(&hctx, grpc::health::v1::HealthCheckRequest{}, &h).ok());
  EXPECT_EQ(h.status(), grpc::health::v1::HealthCheckResponse::SERVING);
  EXPECT_TRUE(rpc(*t.stub, &Stub::SelectObject, select_request(id, "kba"), sel,
                  std::chrono::milliseconds(2000))
                  .ok());
}

TEST(Server, EnforcesTheBearerToken) {
  const std::string token_file =
      (std::filesystem::temp_directory_path() / ("adom_token_" + std::to_string(getpid())))
          .string();
  ASSERT_TRUE(write_text_file(token_file, "s3cret-token\n"));
  server::ServerOptions o;
  o.token_file = token_file;
  TestServer t(o);
  v1::ListSelectorsResponse res;
  for (const char* header : {"", "Bearer wrong", "s3cret-token", "Bearer s3cret-token"}) {
    grpc::ClientContext ctx;
    if (*header) ctx.AddMetadata("authorization", header);
    const grpc::Status s = t.stub->ListSelectors(&ctx, v1::ListSelectorsRequest{}, &res);
    if (std::string(header) == "Bearer s3cret-token")
      EXPECT_TRUE(s.ok()) << s.error_message();
    else
      EXPECT_EQ(s.error_code(), StatusCode::UNAUTHENTICATED) << header;
  }
  // Health stays open so that probes need no secret.
  auto health = grpc::health::v1::Health::NewStub(t.channel);
  grpc::health::v1::HealthCheckResponse h;
  grpc::ClientContext hctx;
  EXPECT_TRUE(health->Check(&hctx, grpc::health::v1::HealthCheckRequest{}, &h).ok());
  std::filesystem::remove(token_file);
}

TEST(Server, LoadsThePluginAndSelectsWithIt) {
  server::ServerOptions o;
  o.plugin_dir = ADOM_PLUGIN_DIR;
  TestServer t(o);
  v1::ListSelectorsResponse list;
  ASSERT_TRUE(rpc(*t.stub, &Stub::ListSelectors, v1::ListSelectorsRequest{}, list).ok());
  bool found = false;
  for (const auto& s : list.selectors()) found |= s.name() == "top";
  EXPECT_TRUE(found);
  // support_and_lone_box: the carried box's top is at 0.6 m, the support's at 0.4, the lone box's
  // at 0.3.
  const std::string id = create_session(*t.stub, testing::support_and_lone_box());
  v1::SelectObjectResponse sel;
  ASSERT_TRUE(rpc(*t.stub, &Stub::SelectObject, select_request(id, "top"), sel).ok());
  EXPECT_EQ(sel.result().selected(), 2);
  EXPECT_NEAR(sel.result().ranks(1).rank(), 0.6, 1e-12);
  EXPECT_GT(sel.result().seconds(),
            0.0);  // timed by the framework: the plug-in does not time itself

  EXPECT_FALSE(server::Server::start(
      server::ServerOptions{.listen = "127.0.0.1:0", .plugin_dir = "/nonexistent"}));
}

TEST(Server, RefusesBadStartOptions) {
  server::ServerOptions tls;
  tls.listen = "127.0.0.1:0";
  tls.tls_cert = "/nonexistent/cert.pem";
  EXPECT_FALSE(server::Server::start(tls));  // a cert without a key
  tls.tls_key = "/nonexistent/key.pem";
  EXPECT_FALSE(server::Server::start(tls));
  server::ServerOptions port;
  port.listen = "127.0.0.1:99999";
  EXPECT_FALSE(server::Server::start(port));
  // The server may take fewer boxes than adom's one limit (docs/limits.md), not more.
  server::ServerOptions boxes;
  boxes.listen = "127.0.0.1:0";
  boxes.limits.max_boxes = kMaxBoxes + 1;
  const auto refused = server::Server::start(boxes);
  ASSERT_FALSE(refused);
  EXPECT_NE(refused.error().find("at most 100"), std::string::npos) << refused.error();
}

}  // namespace
}  // namespace adom
