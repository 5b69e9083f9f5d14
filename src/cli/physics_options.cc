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

void add_generation_options(CLI::App* cmd, GenerationOptions& options) {
  cmd->add_option("--drop-engine", options.drop_engine,
                  "the engine that drops and settles the boxes before the pile's engine settles "
                  "them on and certifies them (default: mujoco for a simbody pile, the pile's "
                  "own engine otherwise; docs/generator.md)");
  cmd->add_option("--certify-engines", options.certify_engines,
                  "engines that must also certify each generated pile at rest, each started "
                  "fresh from it (e.g. simbody,mujoco,ode), all, or none; a pile one rejects is "
                  "redrawn (default: every other engine, cheapest first; docs/physics.md)")
      ->delimiter(',');
  cmd->add_option("--certify-creep", options.certify_creep,
                  "m/s: another engine's certificate, and the pile's own after a hand-off, also "
                  "fails a pile with a box moving faster than this over its last half (0: no "
                  "bound, the piles made before 2026-12-25; docs/physics.md)")
      ->capture_default_str();
}

CertifyPolicy certify_policy_from(const GenerationOptions& options) {
  // One option at a time, so that a refusal names the flag that caused it: those set before it
  // were already valid.
  CertifyPolicy policy;
  const auto check = [&](const char* flag) {
    if (auto e = policy.invalid_reason(); !e.empty()) throw BadInput{std::string(flag) + ": " + e};
  };
  policy.drop_engine = options.drop_engine;
  check("--drop-engine");
  policy.other_engines = certify_engines_named(options.certify_engines);
  check("--certify-engines");
  policy.other_creep = options.certify_creep;
  check("--certify-creep");
  return policy;
}

}  // namespace adom::cli
