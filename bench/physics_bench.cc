// SPDX-License-Identifier: Apache-2.0
// Generation (with its rest certificate), remove+resettle and DBA on 15 boxes, per engine, side
// by side. Figures for README's performance section.

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <optional>

#include "adom/removal.h"
#include "adom/selector_registry.h"
#include "bench_piles.h"

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

double largest(const std::vector<double>& v) {
  return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end());
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"adom physics benchmark"};
  std::vector<int> sizes{5, 15, 25};
  std::vector<std::string> engines{"simbody", "mujoco", "ode"};
  int seeds = 5, removals = 5, first_seed = 2000;
  app.add_option("--engines", engines, "engines to compare")->delimiter(',')->capture_default_str();
  app.add_option("--sizes", sizes, "pile sizes")->delimiter(',')->capture_default_str();
  app.add_option("--seeds", seeds, "seeds per size")->capture_default_str();
  app.add_option("--removals", removals, "boxes removed from the 15-box pile (and DBA runs)")
      ->capture_default_str();
  app.add_option("--first-seed", first_seed)->capture_default_str();
  adom::CertifyPolicy policy;
  app.add_option("--drop-engine", policy.drop_engine,
                 "the engine that drops every pile (default: each engine's default hand-off)");
  CLI11_PARSE(app, argc, argv);
  const std::string cache = adom::bench::pile_cache();

  std::printf(
      "generate+settle+certify (drop, settle in walls, settle without, hand-off, re-settle "
      "checks)\n");
  std::printf(
      "(sim s: simulated seconds of every phase, the certificate's too; s/sim s: wall time per\n"
      "simulated second; medians over the seeds)\n");
  std::printf("%8s %8s %9s %9s %9s %8s %8s %9s %9s\n", "engine", "objects", "median s", "min s",
              "max s", "sim s", "s/sim s", "resettle", "redraws");
  for (const std::string& engine : engines) {
    adom::PhysicsParams params;
    params.engine = engine;
    for (int n : sizes) {
      std::vector<double> wall, sim, per_sim;
      int resettles = 0, redraws = 0;
      for (int k = 0; k < seeds; ++k) {
        adom::PileSpec spec;
        spec.objects = n;
        spec.seed = first_seed + k;
        const auto t0 = std::chrono::steady_clock::now();
        const auto g = adom::generate_pile(spec, params, policy);
        wall.push_back(seconds_since(t0));
        if (!g) {
          std::printf("%8s %8d seed %d: %s\n", engine.c_str(), n, first_seed + k,
                      g.error().c_str());
          continue;
        }
        const double simulated = adom::simulated_time(g->phases);
        sim.push_back(simulated);
        per_sim.push_back(wall.back() / simulated);
        resettles += g->resettles;
        redraws += g->redraws;
        // Saved for the other benchmarks (bench_piles.h naming).
        (void)adom::write_text_file(cache + "/pile-" + engine + "-" + std::to_string(n) + "-" +
                                        std::to_string(spec.seed) + ".json",
                                    adom::scene_to_json(g->pile));
      }
      std::printf("%8s %8d %9.2f %9.2f %9.2f %8.2f %8.2f %9d %9d\n", engine.c_str(), n,
                  median(wall), *std::min_element(wall.begin(), wall.end()), largest(wall),
                  median(sim), median(per_sim), resettles, redraws);
      std::fflush(stdout);
    }
  }

  std::printf("\nremove+resettle+certify and DBA (full knowledge) on the 15-box pile of seed %d\n",
              first_seed);
  std::printf("%8s %8s %10s %10s %10s %8s\n", "engine", "box", "wall s", "sim s", "max dU J",
              "rest");
  for (const std::string& engine : engines) {
    adom::PhysicsParams params;
    params.engine = engine;
    const adom::Scene pile15 = adom::bench::cached_pile(cache, 15, first_seed, params);
    const adom::Observation obs = *adom::observe(pile15, {});
    // Each lift, then the same lift with a second hand holding the highest box it touches
    // (docs/two-hands.md): what a hold costs against the lift alone.
    std::vector<double> wall, wall_ratio, sim_ratio;
    const auto timed = [&](int id, adom::Hold hold) -> std::optional<std::pair<double, double>> {
      const auto t0 = std::chrono::steady_clock::now();
      const auto r = adom::remove_box(pile15, id, hold, params);
      if (!r) {
        std::fprintf(stderr, "%s: removing box %d failed: %s\n", engine.c_str(), id,
                     r.error().c_str());
        return std::nullopt;
      }
      const double s = seconds_since(t0);
      const std::string what =
          std::to_string(id) + (hold.id ? " hold " + std::to_string(hold.id) : "");
      std::printf("%8s %8s %10.3f %10.2f %10.3f %8s\n", engine.c_str(), what.c_str(), s,
                  r->settle_time, r->disturbance.max_dU, r->rest ? "yes" : "no");
      return std::pair{s, r->settle_time};
    };
    for (int k = 0; k < removals && k < static_cast<int>(pile15.boxes.size()); ++k) {
      const int id = pile15.boxes[k].id;
      const auto lift = timed(id, {});
      if (!lift) continue;
      wall.push_back(lift->first);
      int hold = 0;
      for (const adom::Contact& c : obs.boxes[k].contacts)
        if (c.other > 0 &&
            (!hold || pile15.find(c.other)->position.z() > pile15.find(hold)->position.z()))
          hold = c.other;
      if (!hold) continue;
      if (const auto held = timed(id, {hold})) {
        wall_ratio.push_back(held->first / lift->first);
        sim_ratio.push_back(held->second / lift->second);
      }
    }
    if (!wall.empty())  // --removals 0 times DBA alone
      std::printf(
          "%8s median remove+resettle+certify: %.3f s; held / lifted: %.2fx wall, %.2fx "
          "simulated (median)\n",
          engine.c_str(), median(wall), median(wall_ratio), median(sim_ratio));
    double serial = 0.0;
    for (int threads : {1, 2}) {
      const auto dba = adom::default_registry().create("dba", {{"threads", threads}}, {params});
      std::vector<double> dba_s;
      for (int k = 0; k < std::max(1, removals / 2); ++k)
        dba_s.push_back(dba.value()->rank(obs, {}).seconds);
      if (threads == 1) serial = median(dba_s);
      std::printf("%8s DBA on 15 boxes, %d thread(s): median %.3f s, max %.3f s (%zu runs)",
                  engine.c_str(), threads, median(dba_s), largest(dba_s), dba_s.size());
      if (threads > 1) std::printf(" = %.2fx serial", median(dba_s) / serial);
      std::printf("\n");
    }
    std::fflush(stdout);
  }
}
