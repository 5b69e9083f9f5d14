// SPDX-License-Identifier: Apache-2.0
#include "cli/physics_options.h"

#include "cli/bad_input.h"

namespace adom::cli {

void add_physics_options(CLI::App* cmd, PhysicsOptions& o) {
  cmd->add_option("--engine", o.engine, "physics engine (`adom engines` lists them)")
      ->capture_default_str();
  cmd->add_option(
      "--physics", o.settings,
      "physics parameter key=value (repeatable): a rest criterion or one of the engine's own, "
      "e.g. max_time=5 or timestep=0.001 (`adom engines`)");
}

PhysicsParams physics_from(const PhysicsOptions& o) {
  PhysicsParams p;
  p.engine = o.engine;
  for (const std::string& text : o.settings) {
    ParamValues one;
    need(parse_param(text, one));
    need(set_physics_param(p, one.begin()->first, one.begin()->second));
  }
  if (auto e = p.invalid_reason(); !e.empty()) throw BadInput{"--engine/--physics: " + e};
  return p;
}

void add_certify_engines_option(CLI::App* cmd, std::vector<std::string>& engines) {
  cmd->add_option("--certify-engines", engines,
                  "engines that must also certify each generated pile at rest, each started "
                  "fresh from it (e.g. simbody,mujoco,ode); a pile one rejects is redrawn")
      ->delimiter(',');
}

CertifyPolicy certify_policy_from(const std::vector<std::string>& engines) {
  CertifyPolicy policy;
  policy.other_engines = engines;
  if (auto e = policy.invalid_reason(); !e.empty()) throw BadInput{"--certify-engines: " + e};
  return policy;
}

}  // namespace adom::cli
