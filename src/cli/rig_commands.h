// SPDX-License-Identifier: Apache-2.0
#pragma once
// `adom render` (a picture of a pile for people) and `adom perceive` (the simulated camera's
// frames and what perception recovers from them, against the truth).

#include <CLI/CLI.hpp>
#include <optional>
#include <string>
#include <vector>

namespace adom::cli {

struct RigCommands {
  CLI::App* render = nullptr;
  CLI::App* perceive = nullptr;
  std::string scene, out;
  std::vector<double> viewpoint, direction;
  std::optional<int> highlight;
  int width = 1280;
  int noise = 0;
  uint64_t noise_seed = 1;
  double inflate = 1.0;
};

void add_rig_commands(CLI::App& app, RigCommands& commands);
/// Runs whichever was parsed; throws BadInput on bad flags. Returns the exit code.
int run_rig_command(const RigCommands& commands);

}  // namespace adom::cli
