// SPDX-License-Identifier: Apache-2.0
// Per-selection runtime of every registered selector in full, partial and perceived knowledge,
// and the time to build each observation's unknown space, on generated piles (cached, see
// bench_piles.h).

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "adom/pose_refinement.h"
#include "adom/render.h"
#include "adom/selector_registry.h"
#include "bench_piles.h"

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

// The unknown space alone, as the observers build it: partial from a depth image of the truth
// just fine enough for its cells, perceived from a 640x480 frame with OctoMap; with `surface`,
// also the unrecognised surface the hidden evidence reads.
double unknown_space_seconds(const adom::Scene& s, adom::Knowledge mode,
                             const adom::UnknownOptions& options, bool surface) {
  const Eigen::Vector3d eye = adom::default_viewpoint(s);
  adom::RenderOptions render;
  render.max_range = INFINITY;
  const Eigen::AlignedBox3d region = adom::unknown_region(s.boxes, options);
  if (mode == adom::Knowledge::kPartial) {
    const auto start = Clock::now();
    const auto camera = *adom::covering_camera(
        eye, region, options.resolution.value_or(adom::kDefaultShadowResolution));
    const adom::Frame depth = adom::render_frame(s, camera, nullptr, render);
    const auto space = adom::shadow_space(depth, camera, s.boxes, options);
    if (surface) (void)space->unrecognised_surface();
    return seconds_since(start);
  }
  const auto camera = *adom::scene_camera(s, eye);
  const adom::Frame frame = adom::render_frame(s, camera, nullptr, render);
  const auto start = Clock::now();
  const auto space = adom::occupancy_space({{&frame, camera}}, s.boxes, options);
  if (surface) (void)space->unrecognised_surface();
  return seconds_since(start);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"adom selector benchmark"};
  std::vector<int> sizes{5, 15, 25};
  std::vector<std::string> selectors{"cha", "kba", "okba", "sea", "osea", "dba"};
  int piles = 3, reps = 200;
  std::string cache = adom::bench::pile_cache();
  adom::PhysicsParams physics;
  adom::UnknownOptions unknown;
  app.add_option("--sizes", sizes)->delimiter(',')->capture_default_str();
  app.add_option("--selectors", selectors)->delimiter(',')->capture_default_str();
  app.add_option("--piles", piles, "piles per size")->capture_default_str();
  app.add_option("--reps", reps, "repetitions of the fast selectors")->capture_default_str();
  app.add_option("--cache", cache, "folder for generated piles")->capture_default_str();
  app.add_option("--engine", physics.engine, "engine that generates the piles")
      ->capture_default_str();
  app.add_option("--resolution", unknown.resolution,
                 "unknown space cell edge, m (default: the knowledge mode's)");
  app.add_option("--stride", unknown.stride, "perceived: pixel stride of the rays")
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  const std::vector<adom::Knowledge> modes{adom::Knowledge::kFull, adom::Knowledge::kPartial,
                                           adom::Knowledge::kPerceived};

  std::printf("%8s %9s %8s %14s %14s\n", "objects", "selector", "mode", "median s", "max s");
  for (int n : sizes) {
    std::vector<adom::Scene> scenes;
    for (int k = 0; k < piles; ++k)
      scenes.push_back(adom::bench::cached_pile(cache, n, 2000 + k, physics));
    for (adom::Knowledge mode : {adom::Knowledge::kPartial, adom::Knowledge::kPerceived})
      for (bool surface : {false, true}) {
        std::vector<double> times;
        for (const adom::Scene& s : scenes)
          for (int i = 0; i < 5; ++i)
            times.push_back(unknown_space_seconds(s, mode, unknown, surface));
        std::printf("%8d %9s %8s %14.3e %14.3e\n", n, surface ? "unk+surf" : "unknown",
                    adom::to_string(mode), median(times),
                    *std::max_element(times.begin(), times.end()));
      }
    std::vector<adom::Observation> observations;
    for (adom::Knowledge mode : modes)
      for (const adom::Scene& s : scenes) {
        adom::ObserveOptions opt;
        opt.knowledge = mode;
        opt.unknown = unknown;
        observations.push_back(*adom::observe(s, opt));
      }
    {
      // Pose refinement alone (--refine-poses), on each perceived observation's boxes.
      std::vector<double> times;
      for (const adom::Observation& obs : observations) {
        if (obs.knowledge != adom::Knowledge::kPerceived) continue;
        std::vector<adom::Box> boxes;
        std::vector<double> uncertainty;
        for (const adom::ObservedBox& b : obs.boxes) {
          boxes.push_back(b.box);
          uncertainty.push_back(b.pose_uncertainty);
        }
        for (int i = 0; i < 5; ++i) {
          std::vector<adom::Box> copy = boxes;
          const auto t0 = std::chrono::steady_clock::now();
          adom::refine_poses(copy, uncertainty, obs.walls);
          times.push_back(
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
        }
      }
      std::printf("%8d %9s %8s %14.3e %14.3e\n", n, "refine", "perceived", median(times),
                  *std::max_element(times.begin(), times.end()));
    }
    for (const std::string& name : selectors) {
      const auto selector = adom::default_registry().create(name);
      if (!selector) {
        std::fprintf(stderr, "%s\n", selector.error().c_str());
        return 2;
      }
      for (size_t m = 0; m < modes.size(); ++m) {
        const adom::Knowledge mode = modes[m];
        std::vector<double> times;
        for (size_t k = 0; k < scenes.size(); ++k) {
          const adom::Observation& obs = observations[m * scenes.size() + k];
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
