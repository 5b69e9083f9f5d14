// SPDX-License-Identifier: Apache-2.0
#pragma once
// `adom clear`, `adom retrieve` and `adom planners`: whole tasks on a scene file, without a server
// (adom/task.h, docs/planners.md).

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "adom/physics.h"
#include "cli/physics_options.h"

namespace adom::cli {

struct TaskCommands {
  CLI::App* clear = nullptr;
  CLI::App* retrieve = nullptr;
  CLI::App* planners = nullptr;
  std::string scene, planner = "greedy:kba", knowledge = "full", out;
  std::vector<std::string> params, selector_params;
  std::vector<double> viewpoint;
  int target = 0, views = 1, max_steps = 200, hands = 1;
  double depth_noise = 0.0;
  bool stop_when_unsafe = false, scenes = false;
  bool strict = false;  // the global --strict
  bool parsed() const;
};

/// `physics` is the command line's shared --engine/--physics (it must outlive the parse).
void add_task_commands(CLI::App& app, TaskCommands& c, PhysicsOptions& physics);
int run_task_command(const TaskCommands& c, const PhysicsParams& physics);

}  // namespace adom::cli
