// SPDX-License-Identifier: Apache-2.0
// Planning time per step of whole clearings (README's performance section): each planner clears
// the same generated piles; per planner, the median and largest planning time of a step, the
// steps, and the collapses.
//   adom_bench_planners [--engine mujoco] [--objects 25] [--seeds 5] [--planners lookahead,...]

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>

#include "adom/task.h"
#include "bench_piles.h"

int main(int argc, char** argv) {
  CLI::App app{"planning time per step of whole clearings"};
  std::string engine = "mujoco", knowledge = "full";
  int objects = 25, seeds = 5;
  std::vector<std::string> planners{"greedy:kba", "greedy:dba", "lookahead"};
  app.add_option("--engine", engine)->capture_default_str();
  app.add_option("--objects", objects)->capture_default_str();
  app.add_option("--seeds", seeds, "piles, seeds 3000..")->capture_default_str();
  app.add_option("--knowledge", knowledge)->capture_default_str();
  app.add_option("--planners", planners)->delimiter(',')->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  adom::PhysicsParams physics;
  physics.engine = engine;
  std::printf(
      "| planner | %s, %d boxes, %d piles | median s/step | max s/step | steps | collapses |\n",
      engine.c_str(), objects, seeds);
  std::printf("|---|---|---|---|---|---|\n");
  for (const std::string& label : planners) {
    std::vector<double> seconds;
    int collapses = 0;
    for (int s = 0; s < seeds; ++s) {
      const adom::Scene pile =
          adom::bench::cached_pile(adom::bench::pile_cache(), objects, 3000 + s, physics);
      auto choice = adom::planner_choice_from_string(label);
      if (!choice) return std::fprintf(stderr, "%s\n", choice.error().c_str()), 2;
      auto planner = adom::default_planner_registry().create(*choice, {physics});
      if (!planner) return std::fprintf(stderr, "%s\n", planner.error().c_str()), 2;
      auto truth = adom::simulated_pile(pile, physics);
      adom::TaskOptions options;
      options.observe.knowledge = adom::knowledge_from_string(knowledge).value();
      const auto traits = adom::default_planner_registry().find(choice->name)->traits;
      auto out = adom::run_task(*truth, **planner, traits, options);
      if (!out) return std::fprintf(stderr, "%s\n", out.error().c_str()), 1;
      for (const adom::TaskStep& t : out->steps) seconds.push_back(t.plan.seconds);
      collapses += out->collapses();
    }
    std::sort(seconds.begin(), seconds.end());
    const double median = seconds.empty() ? 0.0 : seconds[seconds.size() / 2];
    std::printf("| %s | %s | %.3f | %.3f | %zu | %d |\n", label.c_str(), knowledge.c_str(), median,
                seconds.empty() ? 0.0 : seconds.back(), seconds.size(), collapses);
  }
  return 0;
}
