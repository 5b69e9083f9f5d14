// SPDX-License-Identifier: Apache-2.0
// Running an experiment into its directory (docs/experiment.md): experiment.json (the manifest),
// piles/pile-NNNNN.json (each pile once generated), rows/pile-NNNNN.csv (each pile's rows, written
// when the pile is done: resuming skips those piles), and the report (results.csv, table1.md,
// plots), written once every pile of the shard is done.

#include "adom/experiment.h"

#include <spdlog/spdlog.h>

#include <atomic>
#include <charconv>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <thread>

#include "adom/generator.h"
#include "adom/io/proto.h"
#include "adom/scene_io.h"
#include "experiment/experiment_dir.h"

namespace adom {
namespace fs = std::filesystem;
namespace {

using namespace experiment_dir;

Result<Scene> load_or_make_pile(const ExperimentSpec& spec, const std::string& dir, int k) {
  const std::string path = pile_path(dir, k);
  if (fs::exists(path)) return load_scene(path);
  Scene pile;
  if (!spec.piles_from.empty()) {
    auto loaded = load_scene(pile_path(spec.piles_from, k));
    if (!loaded) return Error{"--piles-from: " + loaded.error()};
    // Pile k of this experiment is the one drawn from its seed, whoever generated it.
    if (loaded->seed != pile_seed(spec.seed, k))
      return Error{"--piles-from: " + pile_path(spec.piles_from, k) + " was drawn from " +
                   (loaded->seed ? "seed " + std::to_string(*loaded->seed) : "no recorded seed") +
                   ", but pile " + std::to_string(k) + " of experiment seed " +
                   std::to_string(spec.seed) + " is seed " +
                   std::to_string(pile_seed(spec.seed, k))};
    pile = std::move(loaded).value();
  } else {
    PileSpec p;
    p.seed = pile_seed(spec.seed, k);
    p.min_objects = spec.min_objects;
    p.max_objects = spec.max_objects;
    auto made = generate_pile(p, spec.physics, spec.certify);
    if (!made) return Error{made.error()};
    if (!made->rest)
      spdlog::warn("pile {} (seed {}) did not come to rest when generated", k, p.seed);
    pile = std::move(made->pile);
  }
  if (auto w = write_atomically(path, scene_to_json(pile)); !w) return Error{w.error()};
  return pile;
}

// Pile k's rows file: one selection per selector x mode, or one task per planner x mode.
Result<std::string> trial_rows(const Scene& pile, int k, const ExperimentSpec& spec) {
  if (spec.task) {
    auto rows = run_task_trials(pile, k, spec);
    if (!rows) return Error{rows.error()};
    return task_rows_to_csv(*rows, false);
  }
  auto rows = run_trials(pile, k, spec);
  if (!rows) return Error{rows.error()};
  return rows_to_csv(*rows, false);
}

}  // namespace

Result<ExperimentOutcome> run_experiment(const ExperimentSpec& spec, const std::string& dir,
                                         const ProgressMonitor& monitor) {
  if (auto e = spec.invalid_reason(); !e.empty()) return Error{e};
  if (!spec.piles_from.empty() && !fs::is_directory(spec.piles_from))
    return Error{"--piles-from: " + spec.piles_from + " is not a readable directory"};
  v1::ExperimentManifest manifest = manifest_of(spec);
  if (!spec.piles_from.empty() && fs::exists(spec.piles_from + "/experiment.json")) {
    auto source = read_manifest(spec.piles_from);
    if (!source) return Error{"--piles-from: " + source.error()};
    if (source->seed() != spec.seed)
      return Error{"--piles-from: " + spec.piles_from + " holds the piles of seed " +
                   std::to_string(source->seed()) + ", not of this experiment's seed " +
                   std::to_string(spec.seed)};
    *manifest.mutable_piles_origin() = pile_origin_of(*source);
  }
  if (auto p = prepare(dir, manifest); !p) return Error{p.error()};

  std::vector<int> mine, todo;
  for (int k = 1; k <= spec.piles; ++k)
    if ((k - 1) % spec.shards == spec.shard) {
      mine.push_back(k);
      if (!fs::exists(rows_path(dir, k))) todo.push_back(k);
    }
  Progress progress{static_cast<int>(mine.size() - todo.size()), static_cast<int>(mine.size()),
                    static_cast<int>(mine.size() - todo.size()), 0.0};
  const auto t0 = std::chrono::steady_clock::now();
  std::atomic<size_t> next{0};
  std::atomic<bool> stop{false};
  std::mutex mutex;
  std::optional<Error> failure;
  auto work = [&] {
    for (size_t i; !stop && (i = next++) < todo.size();) {
      const int k = todo[i];
      auto pile = load_or_make_pile(spec, dir, k);
      auto rows = pile ? trial_rows(*pile, k, spec) : Result<std::string>(Error{pile.error()});
      auto written =
          rows ? write_atomically(rows_path(dir, k), *rows) : Result<bool>(Error{rows.error()});
      std::lock_guard lock(mutex);
      if (!written) {
        if (!failure) failure = Error{"pile " + std::to_string(k) + ": " + written.error()};
        stop = true;
        continue;
      }
      ++progress.done;
      progress.seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (monitor && !monitor(progress)) stop = true;
    }
  };
  const int threads = spec.threads > 0
                          ? spec.threads
                          : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  {
    std::vector<std::jthread> workers;
    for (int t = 0; t < threads; ++t) workers.emplace_back(work);
  }
  if (failure) return *failure;
  if (progress.done < progress.total) return ExperimentOutcome{progress.done, false};

  if (auto w = write_report(dir, mine, spec); !w) return Error{w.error()};
  return ExperimentOutcome{progress.done, true};
}

}  // namespace adom
