// Per-selection runtime of every registered selector, full and partial knowledge, on generated
// piles. Piles are cached as scene files (--cache) because generating 25-box piles takes minutes.

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>

#include "adom/generator.h"
#include "adom/scene_io.h"
#include "adom/selector_registry.h"

namespace {

adom::Scene cached_pile(const std::string& dir, int objects, uint64_t seed) {
  const std::string path = dir + "/pile-" + std::to_string(objects) + "-" + std::to_string(seed) + ".json";
  if (auto s = adom::load_scene(path)) return *s;
  adom::PileSpec spec;
  spec.objects = objects;
  spec.seed = seed;
  adom::Scene pile = adom::generate_pile(spec, adom::PhysicsParams{})->pile;
  (void)adom::write_text_file(path, adom::scene_to_json(pile));
  return pile;
}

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
  std::string cache = "bench-piles";
  app.add_option("--sizes", sizes)->capture_default_str();
  app.add_option("--selectors", selectors)->capture_default_str();
  app.add_option("--piles", piles, "piles per size")->capture_default_str();
  app.add_option("--reps", reps, "repetitions of the fast selectors")->capture_default_str();
  app.add_option("--cache", cache, "folder for generated piles")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  std::filesystem::create_directories(cache);

  std::printf("%8s %9s %8s %14s %14s\n", "objects", "selector", "mode", "median s", "max s");
  for (int n : sizes) {
    std::vector<adom::Scene> scenes;
    for (int k = 0; k < piles; ++k) scenes.push_back(cached_pile(cache, n, 2000 + k));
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
          for (int i = 0; i < r; ++i) times.push_back((*selector)->rank(obs, adom::StopCondition{}).seconds);
        }
        std::printf("%8d %9s %8s %14.3e %14.3e\n", n, name.c_str(), adom::to_string(mode), median(times),
                    *std::max_element(times.begin(), times.end()));
        std::fflush(stdout);
      }
    }
  }
}
