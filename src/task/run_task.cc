// SPDX-License-Identifier: Apache-2.0
// The task loop (task.h): observe the current pile -> plan -> remove in the pile's physics (or by
// the arm) -> settle -> next step.

#include <algorithm>
#include <chrono>

#include "adom/observe.h"
#include "adom/task.h"
#include "planners/support_graph.h"

namespace adom {
namespace {

struct Looked {
  Observation observation;
  Plan plan;
};

// Observe and plan; while the choice is unsure and views remain, look again from the second
// look's viewpoint and plan on the fused observation (as select_with_views does for a selector).
Result<Looked> look_and_plan(Pile& pile, Planner& planner, const PlannerTraits& traits,
                             const TaskOptions& o, const StopCondition& stop) {
  ObserveOptions options = o.observe;
  const std::optional<Scene> truth = traits.uses_truth ? pile.truth() : std::nullopt;
  double seconds = 0.0;
  auto plan_on = [&](const Observation& obs) {
    const auto start = std::chrono::steady_clock::now();
    Plan p = planner.next({obs, o.goal, truth ? &*truth : nullptr, o.hands}, stop);
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    p.seconds = seconds;
    return p;
  };
  auto observed = pile.observe(options);
  if (!observed) return observed.failure();
  Looked out{std::move(observed).value(), {}};
  if (out.observation.boxes.empty()) return out;  // nothing to plan on
  out.plan = plan_on(out.observation);
  while (1 + static_cast<int>(out.observation.more_viewpoints.size()) < o.views &&
         !out.plan.stopped && out.plan.choice) {
    std::vector<Eigen::Vector3d> used{out.observation.viewpoint};
    used.insert(used.end(), out.observation.more_viewpoints.begin(),
                out.observation.more_viewpoints.end());
    Selection pick;
    pick.selected = out.plan.choice;
    auto next = second_look(out.observation, pick, {}, used);
    if (!next) return next.failure();
    if (!next->unsure) break;
    options.more_viewpoints.push_back(*next->viewpoint);
    auto again = pile.observe(options);
    if (!again) return again.failure();
    out.observation = std::move(again).value();
    out.plan = plan_on(out.observation);
  }
  return out;
}

// Boxes left: the truth's where there is one, else what the camera saw last.
int boxes_in(const Pile& pile, int seen) {
  const std::optional<Scene> truth = pile.truth();
  return truth ? static_cast<int>(truth->boxes.size()) : seen;
}

}  // namespace

double TaskOutcome::sum_dU() const {
  double s = 0.0;
  for (const TaskStep& t : steps) s += t.sum_dU;
  return s;
}
double TaskOutcome::max_dU() const {
  double m = 0.0;
  for (const TaskStep& t : steps) m = std::max(m, t.max_dU);
  return m;
}
double TaskOutcome::sum_dS() const {
  double s = 0.0;
  for (const TaskStep& t : steps) s += t.sum_dS;
  return s;
}
int TaskOutcome::collapses() const {
  return static_cast<int>(
      std::count_if(steps.begin(), steps.end(), [](const TaskStep& t) { return t.collapse(); }));
}

std::string invalid_task_reason(const Pile& pile, const TaskOptions& o) {
  if (o.max_steps < 1 || o.max_steps > 10000) return "the step limit must be in [1, 10000]";
  if (o.views < 1 || o.views > 64) return "views must be in [1, 64]";
  if (o.hands != 1 && o.hands != 2) return "hands must be 1 or 2";
  if (o.goal.task == Task::kClear && o.goal.target)
    return "a target is for the retrieve task; clear removes every box";
  if (o.goal.task == Task::kRetrieve) {
    if (!o.goal.target) return "retrieve needs a target box";
    const std::optional<Scene> truth = pile.truth();
    if (truth && !truth->find(*o.goal.target))
      return "the target " + std::to_string(*o.goal.target) +
             " is not a box of the pile (absent, or already removed)";
  }
  return invalid_options_reason(o.observe);
}

Result<TaskOutcome> run_task(Pile& pile, Planner& planner, const PlannerTraits& traits,
                             const TaskOptions& o, const StopCondition& stop,
                             const StepSink& sink) {
  if (auto e = invalid_task_reason(pile, o); !e.empty()) return Error{e};
  if (auto e = pile.unchangeable_reason(); !e.empty())
    return Error{e, ErrorCode::kFailedPrecondition};
  TaskOutcome out;
  int seen = 0;  // boxes the last observation saw
  auto end = [&](std::string reason, int left) {
    out.stop_reason = std::move(reason);
    out.boxes_left = left;
    return out;
  };
  for (int step = 1;; ++step) {
    if (stop.should_stop()) {
      out.stopped = true;
      return end("stopped", boxes_in(pile, seen));
    }
    auto looked = look_and_plan(pile, planner, traits, o, stop);
    if (!looked) {
      if (step == 1) return looked.failure();
      return end("observing failed: " + looked.error(), boxes_in(pile, seen));
    }
    const Observation& obs = looked->observation;
    seen = static_cast<int>(obs.boxes.size());
    const int left = boxes_in(pile, seen);
    if (o.goal.task == Task::kRetrieve && step == 1 && !pile.truth() && !obs.find(*o.goal.target))
      return Error{"the target " + std::to_string(*o.goal.target) +
                   " is not among the boxes the camera sees"};
    if (left == 0) {
      out.cleared = true;
      return end("", 0);
    }
    if (obs.boxes.empty()) return end("the sensor sees none of the boxes left", left);
    if (step > o.max_steps)
      return end("the step limit (" + std::to_string(o.max_steps) + ")", left);
    Plan& plan = looked->plan;
    if (plan.stopped) {
      out.stopped = true;
      return end("stopped", left);
    }
    if (!plan.choice) return end(plan.note.empty() ? "the planner chose nothing" : plan.note, left);
    if (!plan.safe && o.stop_when_unsafe) return end(plan.note, left);
    if (plan.hold != 0 && o.hands < 2)
      return Error{"the planner held a box on a one-handed task", ErrorCode::kInternal};
    const Hold hold{plan.hold};
    // A refused approach is retried straight up once (the arm's other way in).
    const Eigen::Vector3d approach = plan.direction.value_or(Eigen::Vector3d::UnitZ());
    auto removal = pile.remove(*plan.choice, hold, approach, stop, {});
    if (!removal && removal.code() == ErrorCode::kFailedPrecondition && plan.direction)
      removal = pile.remove(*plan.choice, hold, Eigen::Vector3d::UnitZ(), stop, {});
    if (!removal) {
      if (stop.should_stop()) out.stopped = true;
      return end(out.stopped ? "stopped"
                             : "removing box " + std::to_string(*plan.choice) +
                                   " failed: " + removal.error(),
                 left);
    }
    TaskStep t;
    t.step = step;
    t.removed = *plan.choice;
    t.held = removal->held != 0 && !removal->released ? removal->held : 0;
    t.views = 1 + static_cast<int>(obs.more_viewpoints.size());
    t.plan = std::move(plan);
    const Disturbance* d = nullptr;
    if (removal->truth) {
      d = &removal->truth->disturbance;
      t.rest = removal->truth->rest;
      t.after = removal->truth->after;
    } else if (removal->observed) {
      d = &*removal->observed;
      t.measured = false;
    }
    if (d) t.max_dU = d->max_dU, t.sum_dU = d->sum_dU, t.sum_dS = d->sum_dS;
    t.boxes_left = left - (t.held ? 2 : 1);
    out.steps.push_back(t);
    if (sink && !sink(out.steps.back())) return end("cancelled", t.boxes_left);
    if (o.goal.task == Task::kRetrieve &&
        (t.removed == *o.goal.target || t.held == *o.goal.target)) {
      out.target_removed = true;
      return end("", t.boxes_left);
    }
  }
}

std::optional<int> draw_target(const Scene& pile) {
  auto observed = observe(pile, ObserveOptions{});
  if (!observed || observed->boxes.empty()) return std::nullopt;
  std::optional<int> best;
  double most = 0.0;
  for (const ObservedBox& b : observed->boxes) {
    const double mass = planning::mass_resting_on(*observed, b.box.id);
    if (mass > most || (mass == most && mass > 0.0 && b.box.id < *best))
      most = mass, best = b.box.id;
  }
  if (best) return best;
  const Box* lowest = &pile.boxes.front();
  for (const Box& b : pile.boxes)
    if (b.position.z() < lowest->position.z() ||
        (b.position.z() == lowest->position.z() && b.id < lowest->id))
      lowest = &b;
  return lowest->id;
}

}  // namespace adom
