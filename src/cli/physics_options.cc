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

}  // namespace adom::cli
