// SPDX-License-Identifier: Apache-2.0
#pragma once
// adom-client's flags, and the request messages they ask the server for. Flags that do not fit
// a request throw CLI::ValidationError (exit 2).

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "adom/params.h"
#include "adom/v1/pile_service.pb.h"

namespace adom::client {

struct Options {
  std::string server = "127.0.0.1:50051", token_file, tls_ca;
  double timeout = 600.0;  // s per call
  std::string session, selector = "kba", scene_path;
  std::string knowledge;  // empty: the session's default (full; perceived for hardware)
  std::vector<double> viewpoint;
  std::vector<std::vector<double>> more_cameras;  // the simulated rig's further cameras
  bool refine_poses = false;
  bool hidden_contacts_known = false;
  std::string backend = "simulated", recording, table_path, frames_dir, gltf_path;
  std::string driver, arm = "replay";      // hardware: driver plug-ins' camera and arm
  std::vector<std::string> driver_params;  // "key=value", passed to both drivers
  std::string view_out, view_selector;     // view: the page and the selector whose ranks it shows
  std::string poses;  // watch: record the next removal's poses here; view: play them back
  double depth_noise = 0.0;
  uint64_t seed = 1;
  int objects = 0, object = 0, max_steps = 1000;
  int hands = 1;     // tasks: 2 lets a two-handed planner hold a box
  int attempts = 4;  // clear: lifts tried per step (1: stop at the first refusal)
  double max_du = 1.0;
  std::optional<int> hold;           // remove: the box a second hand holds meanwhile
  bool release = false;              // remove --hold: let it go afterwards
  bool stop_over_threshold = false;  // clear: stop after a step over max_du
  std::vector<std::string> params;
  std::string engine;                        // empty: the server's
  std::vector<std::string> physics;          // "key=value"
  std::vector<std::string> certify_engines;  // engines that must also certify a generated pile
  std::string drop_engine;                   // empty: the server's default for the engine
  std::optional<double> certify_creep;       // m/s; empty: the server's default
  bool strict = false;     // refuse a --scene that is not at rest instead of warning
  double idle_expiry = 0;  // s the session may stay unused; 0: the server's
  // clear --planner / retrieve: a task on the server (RunTask)
  std::string planner, task_out;
  std::vector<std::string> planner_params;
  int target = 0, views = 1;
  double step_seconds = 0.0;
  bool stop_when_unsafe = false;
};

v1::Knowledge knowledge_of(const Options& o);
/// The pile (a scene file, a recording or the generator) and, with --backend hardware, the rig.
v1::CreateSessionRequest create_request(const Options& o);
v1::SelectObjectRequest select_request(const Options& o, const std::string& session);
/// "key=value" flags as values; throws CLI::ValidationError naming `flag` on a bad one.
ParamValues key_values(const std::vector<std::string>& texts, const char* flag);

}  // namespace adom::client
