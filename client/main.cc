// SPDX-License-Identifier: Apache-2.0
// adom-client: scripted sessions against adom-server. Responses go to stdout as protobuf JSON
// (`clear` prints one line per step); errors go to stderr with the gRPC status, exit code 1
// (2 for bad flags).

#include <grpcpp/grpcpp.h>
#include <grpcpp/health_check_service_interface.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "adom/io/proto.h"
#include "adom/v1/pile_service.grpc.pb.h"
#include "adom/version.h"
#include "grpc/health/v1/health.grpc.pb.h"
#include "requests.h"

namespace {

using adom::client::knowledge_of;
using adom::client::Options;
using adom::client::select_request;
using adom::v1::PileService;

struct CallFailed {
  std::string what;
  grpc::Status status;
};

const char* status_name(grpc::StatusCode code) {
  static const char* const names[] = {"OK",
                                      "CANCELLED",
                                      "UNKNOWN",
                                      "INVALID_ARGUMENT",
                                      "DEADLINE_EXCEEDED",
                                      "NOT_FOUND",
                                      "ALREADY_EXISTS",
                                      "PERMISSION_DENIED",
                                      "RESOURCE_EXHAUSTED",
                                      "FAILED_PRECONDITION",
                                      "ABORTED",
                                      "OUT_OF_RANGE",
                                      "UNIMPLEMENTED",
                                      "INTERNAL",
                                      "UNAVAILABLE",
                                      "DATA_LOSS",
                                      "UNAUTHENTICATED"};
  const int i = static_cast<int>(code);
  return i >= 0 && i < static_cast<int>(std::size(names)) ? names[i] : "UNKNOWN";
}

class Client {
 public:
  explicit Client(const Options& o) : o_(o) {
    std::shared_ptr<grpc::ChannelCredentials> creds = grpc::InsecureChannelCredentials();
    if (!o.tls_ca.empty()) {
      grpc::SslCredentialsOptions ssl;
      ssl.pem_root_certs = need_file(o.tls_ca);
      creds = grpc::SslCredentials(ssl);
    }
    if (!o.token_file.empty()) {
      token_ = need_file(o.token_file);
      while (!token_.empty() && std::isspace(static_cast<unsigned char>(token_.back())))
        token_.pop_back();
    }
    channel_ = grpc::CreateChannel(o.server, creds);
    stub_ = PileService::NewStub(channel_);
  }

  template <class Req, class Res, class Fn>
  Res call(const char* what, const Req& req, Fn fn) {
    grpc::ClientContext ctx;
    prepare(ctx);
    Res res;
    grpc::Status s = (stub_.get()->*fn)(&ctx, req, &res);
    if (!s.ok()) throw CallFailed{what, s};
    return res;
  }

  void prepare(grpc::ClientContext& ctx) const {
    ctx.set_deadline(std::chrono::system_clock::now() +
                     std::chrono::milliseconds(static_cast<long>(o_.timeout * 1000)));
    if (!token_.empty()) ctx.AddMetadata("authorization", "Bearer " + token_);
  }

  PileService::Stub& stub() { return *stub_; }
  std::shared_ptr<grpc::Channel> channel() { return channel_; }

 private:
  static std::string need_file(const std::string& path) {
    auto text = adom::read_text_file(path);
    if (!text) throw std::runtime_error(text.error());
    return *text;
  }
  const Options& o_;
  std::string token_;
  std::shared_ptr<grpc::Channel> channel_;
  std::unique_ptr<PileService::Stub> stub_;
};

std::string create(Client& c, const Options& o) {
  return c
      .call<adom::v1::CreateSessionRequest, adom::v1::CreateSessionResponse>(
          "CreateSession", adom::client::create_request(o), &PileService::Stub::CreateSession)
      .session_id();
}

adom::v1::RemoveObjectResponse remove(Client& c, const Options& o, const std::string& session,
                                      int id, const adom::v1::Vec3* approach = nullptr) {
  adom::v1::RemoveObjectRequest req;
  req.set_session_id(session);
  req.set_object_id(id);
  if (approach) *req.mutable_approach() = *approach;
  req.set_max_du(o.max_du);
  return c.call<adom::v1::RemoveObjectRequest, adom::v1::RemoveObjectResponse>(
      "RemoveObject", req, &PileService::Stub::RemoveObject);
}

void close_session(Client& c, const std::string& session) {
  adom::v1::CloseSessionRequest req;
  req.set_session_id(session);
  c.call<adom::v1::CloseSessionRequest, adom::v1::CloseSessionResponse>(
      "CloseSession", req, &PileService::Stub::CloseSession);
}

int clear_session(Client& c, const Options& o, const std::string& session);

// Select and remove until the pile is gone or the selector refuses. A session `clear` created
// is closed when it ends, also on an error; a session it was given is left open.
int clear(Client& c, const Options& o) {
  if (!o.session.empty()) return clear_session(c, o, o.session);
  // A misspelt selector is refused before a pile is generated for it.
  const auto listed = c.call<adom::v1::ListSelectorsRequest, adom::v1::ListSelectorsResponse>(
      "ListSelectors", {}, &PileService::Stub::ListSelectors);
  bool found = false;
  std::string known;
  for (const auto& d : listed.selectors()) {
    found = found || d.name() == o.selector;
    known += (known.empty() ? "" : ", ") + d.name();
  }
  if (!found)
    throw std::invalid_argument("the server has no selector named '" + o.selector +
                                "' (known: " + known + ")");
  const std::string session = create(c, o);
  try {
    const int code = clear_session(c, o, session);
    close_session(c, session);
    return code;
  } catch (...) {
    try {
      close_session(c, session);
    } catch (const CallFailed&) {  // the first failure is the one to report
    }
    throw;
  }
}

int clear_session(Client& c, const Options& o, const std::string& session) {
  std::printf("session %s: clearing with %s (%s knowledge)\n", session.c_str(), o.selector.c_str(),
              o.knowledge.empty() ? "the session's default" : o.knowledge.c_str());
  double total = 0.0;
  for (int step = 1; step <= o.max_steps; ++step) {
    const auto sel = c.call<adom::v1::SelectObjectRequest, adom::v1::SelectObjectResponse>(
        "SelectObject", select_request(o, session), &PileService::Stub::SelectObject);
    if (sel.result().observed_size() == 0) {
      std::printf("cleared in %d removals, total sum dU %.4g J\n", step - 1, total);
      return 0;
    }
    if (!sel.result().has_selected()) {
      std::printf("step %d: %s found no safe option among %d boxes; stopping\n", step,
                  o.selector.c_str(), sel.result().observed_size());
      return 0;
    }
    const int id = sel.result().selected();
    // The arm leaves along the selector's direction where it suggests one (KBA).
    adom::v1::RemoveObjectResponse rem;
    try {
      rem = remove(c, o, session, id,
                   sel.result().has_direction() ? &sel.result().direction() : nullptr);
    } catch (const CallFailed& f) {
      if (f.status.error_code() != grpc::StatusCode::FAILED_PRECONDITION) throw;
      // A grasp failure (the paper's Fig. 11 DBA case): an outcome, not a broken call.
      std::printf("step %d: the arm could not remove box %d: %s; stopping\n", step, id,
                  f.status.error_message().c_str());
      return 0;
    }
    // Recorded frames have no truth: what the camera measured is all there is.
    const auto& r = rem.has_result() ? rem.result() : rem.observed();
    total += r.sum_du();
    std::printf(
        "step %d: removed box %d (selection %.3g s): max dU %.4g J, sum dU %.4g J%s, %s, %d left\n",
        step, id, sel.result().seconds(), r.max_du(), r.sum_du(),
        rem.has_result() ? "" : " (observed)",
        rem.within_threshold() ? "within threshold" : "OVER threshold", rem.scene().objects_size());
    std::fflush(stdout);
  }
  return 0;
}

int watch(Client& c, const Options& o) {
  grpc::ClientContext ctx;
  if (o.timeout > 0) c.prepare(ctx);
  adom::v1::WatchSessionRequest req;
  req.set_session_id(o.session);
  auto reader = c.stub().WatchSession(&ctx, req);
  adom::v1::WatchSessionResponse event;
  while (reader->Read(&event)) {
    // One line per event (README): the kind without its prefix, then what it carries.
    std::string kind = adom::v1::SessionEventKind_Name(event.kind());
    kind = kind.substr(std::string("SESSION_EVENT_KIND_").size());
    std::printf("%s sim_time=%.2f object=%d boxes=%d", kind.c_str(), event.sim_time(),
                event.object_id(), event.scene().objects_size());
    if (event.has_result())
      std::printf(" max_du=%.4g sum_du=%.4g rest=%s", event.result().max_du(),
                  event.result().sum_du(), event.result().rest() ? "true" : "false");
    std::printf("\n");
    std::fflush(stdout);
  }
  const grpc::Status s = reader->Finish();
  if (!s.ok() && s.error_code() != grpc::StatusCode::DEADLINE_EXCEEDED)
    throw CallFailed{"WatchSession", s};
  return 0;
}

int health(Client& c) {
  auto stub = grpc::health::v1::Health::NewStub(c.channel());
  grpc::ClientContext ctx;
  c.prepare(ctx);
  grpc::health::v1::HealthCheckRequest req;
  grpc::health::v1::HealthCheckResponse res;
  const grpc::Status s = stub->Check(&ctx, req, &res);
  if (!s.ok()) throw CallFailed{"Health/Check", s};
  const bool serving = res.status() == grpc::health::v1::HealthCheckResponse::SERVING;
  std::printf("%s\n", serving ? "SERVING" : "NOT_SERVING");
  return serving ? 0 : 1;
}

void print(const google::protobuf::Message& m) {
  std::printf("%s\n", adom::io::to_json(m).c_str());
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"adom-client: scripted sessions against adom-server"};
  app.set_version_flag("--version", std::string(adom::version_line()) + " (adom-client)");
  app.require_subcommand(1);
  Options o;
  app.add_option("--server", o.server, "HOST:PORT of adom-server")->capture_default_str();
  app.add_option("--token-file", o.token_file,
                 "send this file's token as 'authorization: Bearer ...'");
  app.add_option("--tls-ca", o.tls_ca, "PEM root certificate: connect with TLS");
  app.add_option("--timeout", o.timeout, "deadline per call, s")->capture_default_str();
  auto add_session = [&](CLI::App* cmd) {
    cmd->add_option("--session", o.session, "session id")->required();
  };
  // One --viewpoint per command: the rig's camera (create) and the knowledge's (select) are the
  // same place.
  auto add_viewpoint = [&](CLI::App* cmd) {
    if (!cmd->get_option_no_throw("--viewpoint"))
      cmd->add_option("--viewpoint", o.viewpoint,
                      "camera position x,y,z (m): partial or perceived knowledge, or the "
                      "simulated rig's camera")
          ->delimiter(',');
  };
  auto add_knowledge = [&](CLI::App* cmd) {
    cmd->add_option("--knowledge", o.knowledge,
                    "full|partial|perceived (default: full; perceived on hardware)");
    cmd->add_flag("--hidden-contacts-known", o.hidden_contacts_known,
                  "partial knowledge: observed boxes' contacts with hidden boxes are known");
    add_viewpoint(cmd);
  };
  auto add_pile = [&](CLI::App* cmd) {
    add_viewpoint(cmd);
    cmd->add_option("--seed", o.seed, "generator seed")
        ->capture_default_str()
        ->check(CLI::Validator(
            [](std::string& s) {
              return !s.empty() && s[0] == '-' ? std::string("a seed is a whole number >= 0") : "";
            },
            "SEED"));
    cmd->add_option("--objects", o.objects, "boxes (0: uniform in [5, 25])")->capture_default_str();
    cmd->add_option("--scene", o.scene_path, "scene file instead of a generated pile");
    cmd->add_option("--certify-engines", o.certify_engines,
                    "engines that must also certify the generated pile at rest (e.g. mujoco,ode)")
        ->delimiter(',');
    cmd->add_option("--engine", o.engine, "the session's physics engine (default: the server's)");
    cmd->add_option("--backend", o.backend, "simulated|hardware (a camera and an arm)")
        ->capture_default_str()
        ->check(CLI::IsMember({"simulated", "hardware"}));
    cmd->add_option("--depth-noise", o.depth_noise,
                    "hardware, simulated rig: depth noise k, 1/m (1.425e-3: Kinect)")
        ->capture_default_str();
    cmd->add_option("--more-camera", o.more_cameras,
                    "hardware, simulated rig: a further camera at x,y,z (m), repeatable (at most "
                    "7); every look fuses what all cameras perceive")
        ->delimiter(',')
        ->allow_extra_args(false);
    cmd->add_flag("--refine-poses", o.refine_poses,
                  "hardware: refine perceived poses before reasoning (docs/unknown-space.md)");
    cmd->add_option("--recording", o.recording,
                    "hardware: replay this folder of the server's --recordings-dir");
    cmd->add_option("--table", o.table_path, "hardware, recorded: the dimension table (JSON)");
    cmd->add_option("--physics", o.physics,
                    "the session's physics parameter key=value (repeatable)");
  };
  auto add_selection = [&](CLI::App* cmd) {
    cmd->add_option("--selector", o.selector, "selector name")->capture_default_str();
    add_knowledge(cmd);
    cmd->add_option("--param", o.params, "selector parameter key=value (repeatable)");
  };
  auto* health_cmd =
      app.add_subcommand("health", "ask the gRPC health service (exit 0 when SERVING)");
  auto* create_cmd = app.add_subcommand("create", "create a session; prints its id");
  add_pile(create_cmd);
  auto* observe_cmd = app.add_subcommand("observe", "what a sensor sees of the session's pile");
  add_session(observe_cmd);
  add_knowledge(observe_cmd);
  observe_cmd->add_option("--frames", o.frames_dir,
                          "hardware: save the camera's colour.png and depth.png here");
  auto* select_cmd = app.add_subcommand("select", "ask a selector which box to remove");
  add_session(select_cmd);
  add_selection(select_cmd);
  auto* remove_cmd = app.add_subcommand("remove", "remove one box and report the disturbance");
  add_session(remove_cmd);
  remove_cmd->add_option("--object", o.object, "box id")->required();
  remove_cmd->add_option("--max-du", o.max_du, "perturbation threshold, J")->capture_default_str();
  auto* clear_cmd = app.add_subcommand(
      "clear", "select and remove until the pile is cleared or the selector refuses");
  clear_cmd->add_option("--session", o.session, "an existing session (default: create one)");
  add_pile(clear_cmd);
  add_selection(clear_cmd);
  clear_cmd->add_option("--max-du", o.max_du, "perturbation threshold, J")->capture_default_str();
  auto* watch_cmd = app.add_subcommand("watch", "print the session's events until it closes");
  add_session(watch_cmd);
  auto* scene_cmd = app.add_subcommand("scene", "the session's pile now");
  add_session(scene_cmd);
  scene_cmd->add_option("--gltf", o.gltf_path, "also save the pile as binary glTF (.glb) here");
  auto* close_cmd = app.add_subcommand("close", "close a session");
  add_session(close_cmd);
  auto* sessions_cmd = app.add_subcommand("sessions", "list the server's sessions");
  auto* selectors_cmd = app.add_subcommand("selectors", "list the server's selectors");
  auto* info_cmd =
      app.add_subcommand("info", "the server's version, engines, selectors and rig drivers");

  try {
    app.parse(argc, argv);
    if (!(o.timeout > 0)) throw CLI::ValidationError("--timeout", "must be > 0 s");
    Client c(o);
    using namespace adom::v1;
    if (health_cmd->parsed()) return health(c);
    if (create_cmd->parsed()) std::printf("%s\n", create(c, o).c_str());
    if (clear_cmd->parsed()) return clear(c, o);
    if (watch_cmd->parsed()) return watch(c, o);
    if (observe_cmd->parsed()) {
      ObserveRequest req;
      req.set_session_id(o.session);
      *req.mutable_knowledge() = knowledge_of(o);
      req.set_frames(!o.frames_dir.empty());
      auto res =
          c.call<ObserveRequest, ObserveResponse>("Observe", req, &PileService::Stub::Observe);
      if (!o.frames_dir.empty()) {
        std::filesystem::create_directories(o.frames_dir);
        for (const auto& [name, bytes] : {std::pair{"colour.png", &res.colour_png()},
                                          std::pair{"depth.png", &res.depth_png()}}) {
          std::ofstream f(std::filesystem::path(o.frames_dir) / name, std::ios::binary);
          f << *bytes;
          if (!f) throw std::runtime_error("cannot write " + o.frames_dir + "/" + name);
        }
        res.clear_colour_png(), res.clear_depth_png();  // saved; not printed as base64
      }
      print(res);
    }
    if (select_cmd->parsed())
      print(c.call<SelectObjectRequest, SelectObjectResponse>(
          "SelectObject", select_request(o, o.session), &PileService::Stub::SelectObject));
    if (remove_cmd->parsed()) print(remove(c, o, o.session, o.object));
    if (scene_cmd->parsed()) {
      GetSceneRequest req;
      req.set_session_id(o.session);
      req.set_gltf(!o.gltf_path.empty());
      auto res =
          c.call<GetSceneRequest, GetSceneResponse>("GetScene", req, &PileService::Stub::GetScene);
      if (!o.gltf_path.empty()) {
        std::ofstream f(o.gltf_path, std::ios::binary);
        f << res.glb();
        if (!f) throw std::runtime_error("cannot write " + o.gltf_path);
        res.clear_glb();  // saved; not printed as base64
      }
      print(res);
    }
    if (close_cmd->parsed()) {
      CloseSessionRequest req;
      req.set_session_id(o.session);
      c.call<CloseSessionRequest, CloseSessionResponse>("CloseSession", req,
                                                        &PileService::Stub::CloseSession);
    }
    if (sessions_cmd->parsed())
      print(c.call<ListSessionsRequest, ListSessionsResponse>("ListSessions", {},
                                                              &PileService::Stub::ListSessions));
    if (info_cmd->parsed())
      print(c.call<GetServerInfoRequest, GetServerInfoResponse>("GetServerInfo", {},
                                                                &PileService::Stub::GetServerInfo));
    if (selectors_cmd->parsed())
      print(c.call<ListSelectorsRequest, ListSelectorsResponse>("ListSelectors", {},
                                                                &PileService::Stub::ListSelectors));
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  } catch (const CallFailed& f) {
    std::cerr << "adom-client: " << f.what << " failed: " << f.status.error_message() << " ("
              << status_name(f.status.error_code()) << ")\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "adom-client: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
