// SPDX-License-Identifier: Apache-2.0
#pragma once
// `adom view`: a pile as a self-contained 3-D page (adom/view_page.h, docs/view.md).

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "adom/physics.h"
#include "adom/view_page.h"

namespace adom::cli {

struct ViewCommand {
  CLI::App* run = nullptr;
  std::string scene, out, selector, knowledge = "full", poses, task;
  std::vector<double> viewpoint;
  bool strict = false;  // the global --strict
};

void add_view_command(CLI::App& app, ViewCommand& c);
int run_view_command(const ViewCommand& c, const PhysicsParams& physics);

}  // namespace adom::cli
