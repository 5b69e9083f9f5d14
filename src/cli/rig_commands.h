// SPDX-License-Identifier: Apache-2.0
#pragma once
// Views of a pile: `adom render` (a picture for people), `adom export` (a 3-D model for glTF
// viewers) and `adom perceive` (the simulated camera's frames and what perception recovers from
// them, against the truth).

#include <CLI/CLI.hpp>
#include <optional>
#include <string>
#include <vector>

#include "cli/camera_option.h"

namespace adom::cli {

struct RigCommands {
  CLI::App* render = nullptr;
  CLI::App* perceive = nullptr;
  CLI::App* exporter = nullptr;  // `adom export`
  CLI::App* record = nullptr;
  int frames = 1;  // record: frames to write
  std::string record_format = "tum";
  std::string recording, markers;  // record's and perceive's other frame sources
  CameraOption camera;
  std::string scene, out, format = "gltf";
  std::vector<double> viewpoint, direction;
  std::optional<int> highlight;
  int width = 1280;
  int noise = 0;
  uint64_t noise_seed = 1;
  double inflate = 1.0;
  std::string unknown;  // render: draw the unknown space of this knowledge mode
  bool strict = false;  // the global --strict: refuse a scene that is not at rest
  std::string selector, knowledge = "full", caption;  // render: the pick of a selector; a caption

  bool parsed() const {
    return render->parsed() || perceive->parsed() || exporter->parsed() || record->parsed();
  }
};

void add_rig_commands(CLI::App& app, RigCommands& commands);
/// Runs whichever was parsed; throws BadInput on bad flags. Returns the exit code.
int run_rig_command(const RigCommands& commands);

}  // namespace adom::cli
