// SPDX-License-Identifier: Apache-2.0
#pragma once
// `adom pile-stats`: folders of piles side by side, in the figures of adom/pile_statistics.h.

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

namespace adom::cli {

struct PileStatsCommand {
  CLI::App* run = nullptr;
  std::vector<std::string> folders;
};

void add_pile_stats_command(CLI::App& app, PileStatsCommand& c);
int run_pile_stats_command(const PileStatsCommand& c);

}  // namespace adom::cli
