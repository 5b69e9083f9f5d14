// SPDX-License-Identifier: Apache-2.0
#pragma once
// Planners: given what the sensor knows now and a goal (clear the pile, or free a target), choose
// the next box to remove. A selector ranks one removal; a planner may look further (a search over
// removal orders) and is asked again after every removal, since each removal reveals more of the
// pile. A planner is a small class behind this interface, registered by name in a
// PlannerRegistry; only a planner whose traits say `uses_truth` (an oracle) is handed the truth.
// docs/planners.md.

#include <Eigen/Core>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "adom/observation.h"
#include "adom/params.h"
#include "adom/physics.h"
#include "adom/registry.h"
#include "adom/selector.h"
#include "adom/stop.h"

namespace adom {

enum class Task {
  kClear,     // remove every box
  kRetrieve,  // remove the target box, with as few and as gentle removals before it as can be
};
const char* to_string(Task task);
Result<Task> task_from_string(const std::string& name);

struct Goal {
  Task task = Task::kClear;
  std::optional<int> target;  // kRetrieve: the box to free
};

/// What a planner reads and does, declared so that reports and clients can tell an oracle from a
/// planner a robot could run.
struct PlannerTraits {
  bool uses_truth = false;     // reads the true pile and simulates it in the truth engine
  bool simulates = false;      // runs physics (rollouts) on what it plans with
  bool uses_selector = false;  // ranks with a selector (PlannerChoice::selector)
  bool searches = false;       // looks more than one removal ahead
  int hands = 1;  // 2: may hold one box with a second hand while lifting another (removal.h)
};

struct PlanInput {
  const Observation& observation;
  Goal goal;
  const Scene* truth = nullptr;  // only for planners whose traits say uses_truth
  int hands = 1;                 // the task's: 2 lets a two-handed planner hold a box
};

/// One step's answer.
struct Plan {
  std::optional<int> choice;  // empty only when stopped or when no box can be chosen
  // With two hands: a second hand holds this box where it is while `choice` is lifted, then
  // lifts it too (0: one hand). docs/two-hands.md.
  int hold = 0;
  std::optional<Eigen::Vector3d> direction;  // suggested removal direction, when it has one
  std::vector<Rank> ranks;  // what it chose by: its selector's ranks or its own scores
  // False: no option it judged safe, and `choice` is the least bad (see `note`).
  bool safe = true;
  std::string note;  // why this choice, in a few words
  bool stopped = false;
  double seconds = 0.0;  // wall time, measured by the task runner
  int states = 0;        // search states scored (0 for a planner that does not search)
  // Planners that search for an order with no collapse: found (true), none exists in their model
  // (false), or not decided within their budget (empty).
  std::optional<bool> collapse_free;
};

class Planner {
 public:
  virtual ~Planner() = default;
  virtual std::string name() const = 0;
  /// The next box to remove towards `input.goal`; a planner may remember what it learnt between
  /// calls of one task (a planner object serves one task).
  virtual Plan next(const PlanInput& input, const StopCondition& stop) = 0;
};

struct PlannerChoice {
  std::string name;
  ParamValues params;       // as given; the registry fills in the rest
  SelectorChoice selector;  // for planners that use one; empty name: the planner's default
  /// "greedy:kba" (with a selector) or "lookahead".
  std::string label() const;
};
/// Reads "name[:selector]"; the error names the bad text.
Result<PlannerChoice> planner_choice_from_string(const std::string& text);

/// What a planner may use besides its parameters.
struct PlannerContext {
  PhysicsParams physics;  // the pile's engine: rollouts, and the oracle's truth
};

struct PlannerInfo {
  std::string name;  // lower case, unique
  std::string description;
  PlannerTraits traits;
  std::vector<ParamSpec> params;
  std::string default_selector;  // for traits.uses_selector
  /// Makes the planner from complete, range-checked parameters and its selector's choice.
  std::function<Result<std::unique_ptr<Planner>>(const ParamValues&, const SelectorChoice&,
                                                 const PlannerContext&)>
      make;
};

class PlannerRegistry : public Registry<PlannerInfo> {
 public:
  /// Fills in defaults, rejects unknown names, out-of-range values, a selector given to a planner
  /// that uses none and unknown selectors, then makes the planner.
  Result<std::unique_ptr<Planner>> create(const PlannerChoice& choice,
                                          const PlannerContext& context = {}) const;
};

/// Adds greedy, lookahead, retrieve and oracle.
void register_builtin_planners(PlannerRegistry& registry);
/// A process-wide registry holding the built-in planners.
PlannerRegistry& default_planner_registry();

}  // namespace adom
