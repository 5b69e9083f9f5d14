// SPDX-License-Identifier: Apache-2.0
// adom-client: scripted sessions against adom-server. Responses go to stdout as protobuf JSON
// (`clear` prints one line per step); errors go to stderr with the gRPC status. Exit codes as
// `adom`'s: 2 for bad input (flags, or a request the server refused as invalid: see
// exit_code_of), 1 for everything else that failed; `clear` exits 3 when the pile was not
// cleared.

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "adom/generator.h"
#include "adom/io/proto.h"
#include "adom/version.h"
#include "cli/grpc_log.h"
#include "cli/parse_errors.h"
#include "commands.h"

namespace {

using adom::client::CallFailed;
using adom::client::knowledge_of;
using adom::client::Options;
using adom::client::select_request;
using adom::v1::PileService;

void print(const google::protobuf::Message& m) {
  std::printf("%s\n", adom::io::to_json(m).c_str());
}

}  // namespace

int main(int argc, char** argv) {
  adom::cli::route_grpc_log_to_debug();
  CLI::App app{"adom-client: scripted sessions against adom-server"};
  app.set_version_flag("--version", std::string(adom::version_line()) + " (adom-client)");
  app.require_subcommand(1);
  app.fallthrough();  // global options are taken after the subcommand too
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
    cmd->add_option("--idle-expiry", o.idle_expiry,
                    "seconds the session may stay without a call before the server closes it "
                    "(default: the server's --idle-expiry; at most its --max-idle-expiry)");
    cmd->add_flag("--strict", o.strict,
                  "refuse a --scene that is not at rest (exit 2) instead of warning");
    cmd->add_option("--certify-engines", o.certify_engines,
                    "engines that must also certify the generated pile at rest (e.g. mujoco,ode), "
                    "all, or none (default: every other engine, cheapest first)")
        ->delimiter(',');
    cmd->add_option("--certify-creep", o.certify_creep,
                    "m/s: another engine's certificate, and the pile's own after a hand-off, "
                    "also fails a pile with a box moving faster than this over its last half "
                    "(default " +
                        std::to_string(adom::kDefaultCertifyCreep) + "; 0: no bound)");
    cmd->add_option("--drop-engine", o.drop_engine,
                    "the engine that drops the boxes before the session's engine settles them on "
                    "(default: mujoco for a simbody session, the session's own otherwise)");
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
    cmd->add_option("--table", o.table_path,
                    "hardware, recorded or driver: the dimension table (JSON, adom perceive's "
                    "markers.json)");
    cmd->add_option("--driver", o.driver,
                    "hardware: the camera driver (kinect, or a plug-in's; `info` lists them)");
    cmd->add_option("--arm", o.arm, "hardware, --driver: the arm driver")->capture_default_str();
    cmd->add_option("--driver-param", o.driver_params,
                    "hardware, --driver: a driver setting key=value, passed to camera and arm "
                    "(repeatable; device paths, serial numbers)");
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
  remove_cmd->add_option("--hold", o.hold,
                         "a second hand holds this box where it is while --object is lifted, "
                         "then lifts it too (docs/two-hands.md)");
  remove_cmd->add_flag("--release", o.release,
                       "with --hold: let the held box go afterwards instead of lifting it");
  auto* clear_cmd = app.add_subcommand(
      "clear", "select and remove until the pile is cleared or the selector refuses");
  clear_cmd->add_option("--session", o.session, "an existing session (default: create one)");
  add_pile(clear_cmd);
  add_selection(clear_cmd);
  clear_cmd
      ->add_option("--max-du", o.max_du,
                   "perturbation threshold, J: a step that moves a box more is marked OVER "
                   "threshold, and clear goes on unless --stop-over-threshold")
      ->capture_default_str();
  clear_cmd->add_flag("--stop-over-threshold", o.stop_over_threshold,
                      "stop after the first step over --max-du (exit 3, not cleared)");
  clear_cmd
      ->add_option("--attempts", o.attempts,
                   "lifts tried per step: the pick along the selector's direction, straight up, "
                   "then the next-ranked boxes (1: stop at the first refusal)")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000));
  auto add_task = [&](CLI::App* cmd) {
    cmd->add_option("--max-steps", o.max_steps, "removals at most")
        ->capture_default_str()
        ->check(CLI::Range(1, 10000));
    cmd->add_option("--planner-param", o.planner_params,
                    "the planner's parameter key=value (repeatable; --param sets its selector's)");
    cmd->add_option("--views", o.views, "views at most per step")->capture_default_str();
    cmd->add_option("--hands", o.hands,
                    "2: a two-handed planner may hold a box while it lifts another "
                    "(docs/two-hands.md)")
        ->capture_default_str();
    cmd->add_option("--step-seconds", o.step_seconds,
                    "a step's time at most, s (0: the call's --timeout only)");
    cmd->add_flag("--stop-when-unsafe", o.stop_when_unsafe,
                  "end the task when the planner finds no safe option (else it takes the least "
                  "bad and goes on)");
    cmd->add_option("--out", o.task_out, "write the task's result as JSON here");
  };
  clear_cmd->add_option("--planner", o.planner,
                        "run the whole task on the server with this planner (NAME or "
                        "NAME:SELECTOR, `planners` lists them) instead of select and remove");
  add_task(clear_cmd);
  auto* retrieve_cmd = app.add_subcommand(
      "retrieve", "free a target box with a planner on the server (RunTask, docs/planners.md)");
  retrieve_cmd->add_option("--session", o.session, "an existing session (default: create one)");
  add_pile(retrieve_cmd);
  add_knowledge(retrieve_cmd);
  retrieve_cmd->add_option("--target", o.target, "id of the box to retrieve")->required();
  retrieve_cmd->add_option("--planner", o.planner, "NAME or NAME:SELECTOR (default: retrieve)");
  retrieve_cmd->add_option("--param", o.params, "the planner's selector's parameter key=value");
  add_task(retrieve_cmd);
  auto* planners_cmd = app.add_subcommand("planners", "list the server's planners and traits");
  auto* watch_cmd = app.add_subcommand("watch", "print the session's events until it closes");
  add_session(watch_cmd);
  watch_cmd->add_option("--record-poses", o.poses,
                        "record the next removal's poses to this file and stop (for view --poses)");
  auto* scene_cmd = app.add_subcommand("scene", "the session's pile now");
  add_session(scene_cmd);
  scene_cmd->add_option("--gltf", o.gltf_path, "also save the pile as binary glTF (.glb) here");
  auto* view_cmd = app.add_subcommand(
      "view", "the session's pile as a 3-D page that opens offline (docs/view.md)");
  add_session(view_cmd);
  view_cmd->add_option("--out", o.view_out, "HTML file to write")->required();
  view_cmd->add_option("--selector", o.view_selector, "colour the boxes by this selector's ranks");
  view_cmd->add_option("--poses", o.poses,
                       "play back a removal `watch --record-poses` recorded (the page shows the "
                       "pile before it)");
  add_knowledge(view_cmd);
  auto* close_cmd = app.add_subcommand("close", "close a session");
  add_session(close_cmd);
  auto* sessions_cmd = app.add_subcommand("sessions", "list the server's sessions");
  auto* selectors_cmd = app.add_subcommand("selectors", "list the server's selectors");
  auto* info_cmd =
      app.add_subcommand("info", "the server's version, engines, selectors and rig drivers");

  try {
    app.parse(argc, argv);
    if (!(o.timeout > 0)) throw CLI::ValidationError("--timeout", "must be > 0 s");
    adom::client::Connection c(o);
    using namespace adom::client;
    using namespace adom::v1;
    if (health_cmd->parsed()) return health(c);
    if (create_cmd->parsed()) std::printf("%s\n", create(c, o).c_str());
    if (clear_cmd->parsed()) return o.planner.empty() ? clear(c, o) : run_task(c, o, false);
    if (retrieve_cmd->parsed()) return run_task(c, o, true);
    if (planners_cmd->parsed())
      print(c.call<ListPlannersRequest, PlannerList>("ListPlanners", {},
                                                     &PileService::Stub::ListPlanners));
    if (watch_cmd->parsed()) return watch(c, o);
    if (view_cmd->parsed()) return view(c, o);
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
    const std::string sentence = adom::cli::parse_error_sentence(app, e, argc, argv, "adom-client");
    if (sentence.empty()) return app.exit(e);  // --help, --version
    std::cerr << sentence << "\n";
    return 2;
  } catch (const CallFailed& f) {
    std::cerr << adom::client::failure_sentence(f, o) << "\n";
    return adom::client::exit_code_of(f.status.error_code());
  } catch (const std::exception& e) {
    std::cerr << "adom-client: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
