// SPDX-License-Identifier: Apache-2.0
// One pile's tasks: each planner sees the pile through each knowledge mode and clears it, or
// retrieves the target draw_target names, removing from the *true* pile step after step.

#include "adom/experiment.h"
#include "adom/task.h"

namespace adom {
namespace {

void add_rows(const TaskOutcome& outcome, const TaskRow& base, std::vector<TaskRow>& rows) {
  for (const TaskStep& t : outcome.steps) {
    TaskRow r = base;
    r.step = t.step;
    r.removed = t.removed;
    if (t.held) r.held = t.held;
    r.safe = t.plan.safe;
    r.collapse_free = t.plan.collapse_free;
    r.seconds = t.plan.seconds;
    r.states = t.plan.states;
    r.views = t.views;
    r.max_dU = t.max_dU, r.sum_dU = t.sum_dU, r.sum_dS = t.sum_dS;
    r.boxes_left = t.boxes_left;
    r.rest = t.rest;
    rows.push_back(r);
  }
  TaskRow end = base;
  end.step = static_cast<int>(outcome.steps.size()) + 1;
  end.boxes_left = outcome.boxes_left;
  end.cleared = outcome.cleared;
  end.target_removed = outcome.target_removed;
  end.stop_reason = outcome.stop_reason;
  rows.push_back(end);
}

}  // namespace

Result<std::vector<TaskRow>> run_task_trials(const Scene& pile, int pile_index,
                                             const ExperimentSpec& spec) {
  std::vector<TaskRow> rows;
  const std::string where = "pile " + std::to_string(pile_index) + ": ";
  TaskOptions options;
  options.goal.task = spec.task.value_or(Task::kClear);
  if (options.goal.task == Task::kRetrieve) options.goal.target = draw_target(pile);
  options.views = spec.views;
  options.max_steps = spec.max_steps;
  options.hands = spec.hands;
  options.observe.hidden_contacts_known = spec.hidden_contacts_known;
  options.observe.perception.refine_poses = spec.refine_poses;
  options.observe.perception.uncertainty_pixels = spec.uncertainty_pixels;
  options.observe.depth_noise = spec.depth_noise;
  options.observe.noise_seed = pile.seed.value_or(1);
  for (const PlannerChoice& choice : spec.planners) {
    const PlannerInfo* info = default_planner_registry().find(choice.name);
    if (!info) return Error{"no planner named '" + choice.name + "'"};
    for (const Knowledge mode : spec.knowledge) {
      // The oracle reads the truth: what the sensor knows does not change what it does.
      if (info->traits.uses_truth && mode != spec.knowledge.front()) continue;
      auto planner = default_planner_registry().create(choice, {spec.physics});
      if (!planner) return Error{where + planner.error()};
      options.observe.knowledge = mode;
      auto truth = simulated_pile(pile, spec.physics);
      auto outcome = run_task(*truth, **planner, info->traits, options);
      if (!outcome) return Error{where + outcome.error()};
      TaskRow base;
      base.pile = pile_index;
      base.seed = pile.seed.value_or(0);
      base.objects = static_cast<int>(pile.boxes.size());
      base.planner = choice.label();
      base.knowledge = mode;
      base.target = options.goal.target;
      const size_t first = rows.size();
      add_rows(*outcome, base, rows);
      if (!spec.timing)
        for (size_t i = first; i < rows.size(); ++i) rows[i].seconds = 0.0;
    }
  }
  return rows;
}

}  // namespace adom
