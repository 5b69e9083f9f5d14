// SPDX-License-Identifier: Apache-2.0
#pragma once
// `adom experiment` and `adom experiment merge`: the paper's Section IV from the command line.

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "adom/perception.h"
#include "cli/physics_options.h"

namespace adom::cli {

struct ExperimentCommand {
  CLI::App* run = nullptr;
  CLI::App* merge = nullptr;
  int piles = 500, threads = 0, min_objects = 5, max_objects = 25;
  uint64_t seed = 1;
  std::vector<std::string> selectors{"cha", "dba", "kba"}, knowledge{"full", "partial"};
  std::string shard = "0/1";
  std::vector<std::string> params;
  std::string out, piles_from;
  bool no_timing = false;
  bool hidden_contacts_known = false;
  bool refine_poses = false;
  int views = 1;
  std::string task = "select";
  std::vector<std::string> planners{"greedy:kba", "lookahead", "oracle"};
  int max_steps = 200;
  int hands = 1;
  double depth_noise = 0.0;
  double uncertainty_pixels = kDefaultUncertaintyPixels;
  std::vector<std::string> merge_dirs;
  GenerationOptions generation;
  PhysicsOptions physics;
};

/// Adds the subcommands; `command` must outlive the parse.
void add_experiment_command(CLI::App& app, ExperimentCommand& command);

/// Runs whichever of them was parsed; throws BadInput on bad flags. Returns the exit code.
int run_experiment_command(const ExperimentCommand& command);

}  // namespace adom::cli
