// SPDX-License-Identifier: Apache-2.0
// Per-selection runtime of every registered selector, full and partial knowledge, on generated
// piles (cached, see bench_piles.h).

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>

#include "adom/selector_registry.h"
#include "bench_piles.h"

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"adom selector benchmark"};
  std::vector<int> sizes{5, 15, 25};
  std::vector<std::string> selectors{"cha", "kba", "dba"};
  int piles = 3, reps = 2000;
  std::string cache = adom::bench::pile_cache();
  app.add_option("--sizes", sizes)->delimiter(',')->capture_default_str();
  app.add_option("--selectors", selectors)->delimiter(',')->capture_default_str();
  app.add_option("--piles", piles, "piles per size")->capture_default_str();
  app.add_option("--reps", reps, "repetitions of the fast selectors")->capture_default_str();
  app.add_option("--cache", cache, "folder for generated piles")->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  std::printf("%8s %9s %8s %14s %14s\n", "objects", "selector", "mode", "median s", "max s");
  for (int n : sizes) {
    std::vector<adom::Scene> scenes;
    for (int k = 0; k < piles; ++k) scenes.push_back(adom::bench::cached_pile(cache, n, 2000 + k));
    for (const std::string& name : selectors) {
      const auto selector = adom::default_registry().create(name);
      if (!selector) {
        std::fprintf(stderr, "%s\n", selector.error().c_str());
        return 2;
      }
      for (adom::Knowledge mode : {adom::Knowledge::kFull, adom::Knowledge::kPartial}) {
        std::vector<double> times;
        for (const adom::Scene& s : scenes) {
          adom::ObserveOptions opt;
          opt.knowledge = mode;
          const adom::Observation obs = *adom::observe(s, opt);
          const int r = name == "dba" ? 1 : reps;
          for (int i = 0; i < r; ++i)
            times.push_back((*selector)->rank(obs, adom::StopCondition{}).seconds);
        }
        std::printf("%8d %9s %8s %14.3e %14.3e\n", n, name.c_str(), adom::to_string(mode),
                    median(times), *std::max_element(times.begin(), times.end()));
        std::fflush(stdout);
      }
    }
  }
}
