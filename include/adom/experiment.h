// SPDX-License-Identifier: Apache-2.0
#pragma once
// The paper's Section IV experiment: for every pile, selector and knowledge mode, observe the true
// pile, select, remove the chosen box from the true pile, settle and record each remaining box's
// disturbance. docs/experiment.md describes the output directory and the statistics.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "adom/generator.h"
#include "adom/observation.h"
#include "adom/physics.h"
#include "adom/planner.h"
#include "adom/result.h"
#include "adom/scene.h"
#include "adom/selector.h"

namespace adom {

struct ExperimentSpec {
  int piles = 500;  // piles 1..piles
  uint64_t seed = 1;
  std::vector<SelectorChoice> selectors{{"cha", {}}, {"dba", {}}, {"kba", {}}};
  std::vector<Knowledge> knowledge{Knowledge::kFull, Knowledge::kPartial};
  int min_objects = 5, max_objects = 25;
  int shard = 0, shards = 1;           // this run does piles k with (k - 1) % shards == shard
  int threads = 0;                     // piles in parallel; 0: one per core
  bool hidden_contacts_known = false;  // partial knowledge's reading (ObserveOptions)
  int views = 1;              // partial and perceived knowledge: views at most (select_with_views)
  bool refine_poses = false;  // perceived knowledge: PerceptionOptions::refine_poses
  bool timing = true;         // false: runtimes recorded as 0, so outputs compare byte for byte
  std::string piles_from;     // a directory of saved piles (DIR/piles/); empty: generate
  PhysicsParams physics;
  CertifyPolicy certify;  // how generated piles are certified (the engines that must agree)
  // The task each pile is given: none, one selection per selector x mode (Table I); clear or
  // retrieve, a whole task per planner x mode (docs/planners.md), `selectors` unused.
  std::optional<Task> task;
  std::vector<PlannerChoice> planners;
  int max_steps = 200;       // a task's removals at most
  int hands = 1;             // a task's hands: 2 lets two-handed planners hold a box
  double depth_noise = 0.0;  // perceived knowledge: the rendered depth's noise (render.h)
  // perceived knowledge: PerceptionOptions::uncertainty_pixels (0: poses taken as exact, the
  // reading before 2026-12-16)
  double uncertainty_pixels = kDefaultUncertaintyPixels;

  /// Why this spec cannot run (unknown selector, bad parameter, bad shard...), or "".
  std::string invalid_reason() const;
};

/// One remaining box after one selector-mode's removal on one pile; a refusal ("no safe
/// option") is a single row without `object`.
struct ResultRow {
  int pile = 0;
  uint64_t seed = 0;
  int objects = 0;  // boxes in the pile before the removal
  std::string selector;
  Knowledge knowledge = Knowledge::kFull;
  std::optional<int> selected;
  double seconds = 0.0;  // the selection's wall time
  bool rest = false;     // the pile came to rest after the removal
  std::optional<int> object;
  double dU = 0.0, dS = 0.0;  // J, m
  int views = 1;              // the views the selection was made on (second looks taken + 1)
  bool refused() const { return !selected; }
};

/// One step of one planner x mode's task on one pile; each task ends with one row whose
/// `removed` is empty, saying how it ended.
struct TaskRow {
  int pile = 0;
  uint64_t seed = 0;
  int objects = 0;      // boxes in the pile at the start
  std::string planner;  // PlannerChoice::label()
  Knowledge knowledge = Knowledge::kFull;
  std::optional<int> target;  // retrieve
  int step = 0;               // 1-based; the end row: the steps taken + 1
  std::optional<int> removed;
  std::optional<int> held;  // held by the second hand while `removed` was lifted, then lifted
  bool safe = true;
  std::optional<bool> collapse_free;  // what a searching planner found at this step
  double seconds = 0.0;               // planning wall time
  int states = 0;
  int views = 1;
  double max_dU = 0.0, sum_dU = 0.0, sum_dS = 0.0;
  int boxes_left = 0;
  bool rest = true;
  // The end row:
  bool cleared = false, target_removed = false;
  std::string stop_reason;  // commas become semicolons
  bool end() const { return !removed; }
};

/// Every planner x knowledge task on one settled pile, in spec order (the oracle, which reads the
/// truth, once: in the first mode).
Result<std::vector<TaskRow>> run_task_trials(const Scene& pile, int pile_index,
                                             const ExperimentSpec& spec);
/// steps.csv: header `pile,seed,objects,planner,knowledge,target,step,removed,safe,collapse_free,
/// seconds,states,views,max_dU,sum_dU,sum_dS,boxes_left,rest,cleared,target_removed,stop_reason`.
std::string task_rows_to_csv(const std::vector<TaskRow>& rows, bool header = true);
Result<std::vector<TaskRow>> task_rows_from_csv(std::string_view csv);
/// tasks.md: per planner x mode, what the tasks did (docs/planners.md), the oracle's floor beside.
std::string tasks_markdown(const std::vector<TaskRow>& rows, const ExperimentSpec& spec);
/// cumulative-dU.png/.svg: the mean summed dU against the step, one line per planner x mode.
Result<bool> write_task_plots(const std::string& dir, const std::vector<TaskRow>& rows,
                              const ExperimentSpec& spec);

/// Pile k's seed (k >= 1): derive_seed(seed, k).
uint64_t pile_seed(uint64_t seed, int pile);

/// Every selector x knowledge trial on one settled pile, in spec order, remaining boxes in pile
/// order.
Result<std::vector<ResultRow>> run_trials(const Scene& pile, int pile_index,
                                          const ExperimentSpec& spec);

/// results.csv: header `pile,seed,objects,selector,knowledge,selected,refused,seconds,rest,
/// object,dU,dS,views`; numbers in shortest round-trip form. Reads files without the views
/// column too (one view each).
std::string rows_to_csv(const std::vector<ResultRow>& rows, bool header = true);
Result<std::vector<ResultRow>> rows_from_csv(std::string_view csv);

/// The paper's Table I (per selector x mode: runtime, dU and dS statistics) from `rows`, with the
/// paper's own figures beside it.
std::string table1_markdown(const std::vector<ResultRow>& rows, const ExperimentSpec& spec);

/// Fig. 6 (running mean dU against piles) and Fig. 7 (histograms of individual dU, full and
/// partial) as PNG and SVG in `dir`, drawn by gnuplot.
Result<bool> write_plots(const std::string& dir, const std::vector<ResultRow>& rows,
                         const ExperimentSpec& spec);

struct Progress {
  int done = 0, total = 0;  // piles of this shard, including those finished before a resume
  int resumed = 0;          // finished before this run started
  double seconds = 0.0;     // since this run started
};
/// Called after every pile; returning false stops the run after the piles in flight.
using ProgressMonitor = std::function<bool(const Progress&)>;

struct ExperimentOutcome {
  int piles_done = 0;
  bool complete = false;  // every pile of the shard is done and the report written
};

/// Runs (or resumes) the spec's shard into `dir` and, once complete, writes the report
/// (results.csv, table1.md, plots). Fails on a directory holding a different experiment.
Result<ExperimentOutcome> run_experiment(const ExperimentSpec& spec, const std::string& dir,
                                         const ProgressMonitor& monitor = {});

/// Combines the shard directories of one experiment into `out`: the same report an unsharded
/// run writes. Fails when they disagree, overlap or leave piles out.
Result<bool> merge_experiments(const std::vector<std::string>& dirs, const std::string& out);

}  // namespace adom
