// SPDX-License-Identifier: Apache-2.0
#include "cli/pile_stats_command.h"

#include <cstdio>

#include "adom/pile_statistics.h"
#include "cli/bad_input.h"

namespace adom::cli {

void add_pile_stats_command(CLI::App& app, PileStatsCommand& c) {
  c.run = app.add_subcommand(
      "pile-stats",
      "folders of piles side by side: boxes, height, contacts per box, boxes on several boxes, "
      "leaning boxes, piles the statics check flags (docs/generator.md, \"Comparing pile sets\")");
  c.run->add_option("folders", c.folders, "folders of scene files (e.g. an experiment's piles/)")
      ->required();
}

int run_pile_stats_command(const PileStatsCommand& c) {
  std::printf(
      "| piles | count | boxes | height (m) | bodies touched per box | share on 2+ boxes | share "
      "leaning > %g deg | share of piles the statics check flags "
      "|\n|---|---|---|---|---|---|---|---|\n",
      kLeanDegrees);
  for (const std::string& folder : c.folders) {
    const PileSetStatistics s = pile_set_statistics(folder, need(load_pile_folder(folder)));
    const PileStatistics &m = s.mean, &e = s.standard_error;
    std::printf(
        "| %s | %d | %.2f ± %.2f | %.3f ± %.3f | %.2f ± %.2f | %.3f ± %.3f | %.3f ± %.3f | %.3f ± "
        "%.3f |\n",
        s.name.c_str(), s.piles, m.boxes, e.boxes, m.height, e.height, m.contacts_per_box,
        e.contacts_per_box, m.on_several_boxes, e.on_several_boxes, m.leaning, e.leaning,
        m.unbalanced, e.unbalanced);
  }
  std::printf("\nEach figure is the mean over the folder's piles ± its standard error.\n");
  return 0;
}

}  // namespace adom::cli
