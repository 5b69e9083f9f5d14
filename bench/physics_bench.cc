// Wall time of the physics model: generate+settle piles of several sizes (median over seeds) and
// remove+resettle from a settled pile. Prints a table; numbers go to README's performance section.

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>

#include "adom/generator.h"
#include "adom/removal.h"
#include "bench_piles.h"

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"adom physics benchmark"};
  std::vector<int> sizes{5, 15, 25};
  int seeds = 5, removals = 5, first_seed = 2000;
  adom::PhysicsParams params;
  app.add_option("--sizes", sizes, "pile sizes")->delimiter(',')->capture_default_str();
  app.add_option("--seeds", seeds, "seeds per size")->capture_default_str();
  app.add_option("--removals", removals, "boxes removed from the 15-box pile")->capture_default_str();
  app.add_option("--integrator", params.integrator)->capture_default_str();
  app.add_option("--accuracy", params.accuracy)->capture_default_str();
  app.add_option("--slip-speed", params.slip_speed)->capture_default_str();
  app.add_option("--stiffness", params.stiffness)->capture_default_str();
  app.add_option("--first-seed", first_seed)->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  std::filesystem::create_directories(adom::bench::pile_cache());

  std::printf("generate+settle (drop, settle in walls, settle without)\n");
  std::printf("%8s %10s %10s %10s %10s %12s %10s\n", "objects", "median s", "min s", "max s",
              "sim s", "evals", "us/eval");
  adom::Scene pile15;
  for (int n : sizes) {
    std::vector<double> wall, sim, evals;
    for (int k = 0; k < seeds; ++k) {
      adom::PileSpec spec;
      spec.objects = n;
      spec.seed = first_seed + k;
      const auto t0 = std::chrono::steady_clock::now();
      const adom::Scene drop = adom::drop_boxes(spec);
      const auto boxed = adom::settle(drop, params);
      adom::Scene freed = boxed.scene;
      freed.walls.clear();
      const auto standing = adom::settle(freed, params);
      wall.push_back(seconds_since(t0));
      sim.push_back(boxed.time + standing.time);
      evals.push_back(static_cast<double>(boxed.force_evaluations + standing.force_evaluations));
      if (n == 15 && k == 0) pile15 = standing.scene;
      // Saved for the other benchmarks (bench_piles.h naming).
      (void)adom::write_text_file(adom::bench::pile_cache() + "/pile-" + std::to_string(n) + "-" +
                                      std::to_string(spec.seed) + ".json",
                                  adom::scene_to_json(standing.scene));
    }
    std::printf("%8d %10.2f %10.2f %10.2f %10.2f %12.0f %10.1f\n", n, median(wall),
                *std::min_element(wall.begin(), wall.end()), *std::max_element(wall.begin(), wall.end()),
                median(sim), median(evals), 1e6 * median(wall) / median(evals));
  }
  if (pile15.boxes.empty()) return 0;
  std::printf("\nremove+resettle from a settled 15-box pile\n%8s %10s %10s %10s %8s\n", "box", "wall s",
              "sim s", "max dU J", "rest");
  std::vector<double> wall;
  for (int k = 0; k < removals && k < static_cast<int>(pile15.boxes.size()); ++k) {
    const int id = pile15.boxes[k].id;
    const auto t0 = std::chrono::steady_clock::now();
    const auto r = adom::remove_box(pile15, id, params);
    wall.push_back(seconds_since(t0));
    std::printf("%8d %10.3f %10.2f %10.2f %8s\n", id, wall.back(), r->settle_time,
                r->disturbance.max_dU, r->rest ? "yes" : "no");
  }
  std::printf("median remove+resettle: %.3f s\n", median(wall));
}
