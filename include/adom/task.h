// SPDX-License-Identifier: Apache-2.0
#pragma once
// A whole task on a pile: observe the current pile -> plan -> remove the chosen box -> settle ->
// next step, until the goal is met, the planner stops, or a step limit. The same loop serves
// `adom clear`/`retrieve`, the experiment's clear and retrieve tasks and the server's RunTask.

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "adom/pile.h"
#include "adom/planner.h"
#include "adom/second_look.h"

namespace adom {

/// A step that moves a box by more than this is a collapse (docs/planners.md).
inline constexpr double kCollapseDU = 1.0;  // J

struct TaskOptions {
  Goal goal;
  ObserveOptions observe;  // the knowledge mode and its views, as for one selection
  int views = 1;           // views at most per step: second looks while the choice is unsure
  int max_steps = 200;
  int hands = 1;  // 2: a two-handed planner may hold a box while lifting another
  // true: stop when the planner finds no safe option (the old clear loop); false: take the least
  // bad option it names and go on, since a stop is not an answer while boxes remain.
  bool stop_when_unsafe = false;
};

struct TaskStep {
  int step = 0;  // 1-based
  int removed = 0;
  int held = 0;  // the box the second hand held and lifted after it (0: none)
  Plan plan;
  int views = 1;                      // views the plan was made on
  double max_dU = 0.0, sum_dU = 0.0;  // J, over the other boxes (truth where there is one)
  double sum_dS = 0.0;                // m, the summed translation of the other boxes
  bool rest = true;                   // the pile came to rest after the removal
  bool measured = true;               // false: the disturbance is what the camera saw
  int boxes_left = 0;
  std::optional<Scene> after;  // the true pile after the step, where there is one
  bool collapse() const { return max_dU > kCollapseDU; }
};

struct TaskOutcome {
  std::vector<TaskStep> steps;
  bool cleared = false;         // no box left
  bool target_removed = false;  // kRetrieve
  bool stopped = false;         // the stop condition fired: not a result
  std::string stop_reason;      // why the task ended before its goal; empty when it reached it
  int boxes_left = 0;
  double sum_dU() const;
  double max_dU() const;
  double sum_dS() const;
  int collapses() const;
};

/// Called after every step; returning false ends the task there (stop_reason "cancelled").
using StepSink = std::function<bool(const TaskStep&)>;

/// Why the options or goal cannot be used on `pile` (an absent target, a bad step limit), or "".
std::string invalid_task_reason(const Pile& pile, const TaskOptions& options);

/// Runs the task. Fails (the pile unchanged) on invalid options; a failure mid-way (a removal the
/// arm refused twice, an observation that failed) ends the task with what was done, in
/// `stop_reason`. `stop` is polled by every stage of every step; what was removed before it fired
/// stays removed and nothing else changes.
Result<TaskOutcome> run_task(Pile& pile, Planner& planner, const PlannerTraits& traits,
                             const TaskOptions& options, const StopCondition& stop = {},
                             const StepSink& sink = {});

/// The retrieval target the experiment draws (docs/planners.md): among boxes with another box
/// resting on them, the one with the most mass resting on it, directly or through others (ties:
/// the lowest id); without such a box, the lowest box (ties: lowest id). Empty for an empty pile.
std::optional<int> draw_target(const Scene& pile);

}  // namespace adom
