// SPDX-License-Identifier: Apache-2.0
#include "adom/io/task_proto.h"

#include "adom/io/proto.h"

namespace adom::io {

v1::PlannerTraits to_proto(const PlannerTraits& t) {
  v1::PlannerTraits m;
  m.set_uses_truth(t.uses_truth);
  m.set_simulates(t.simulates);
  m.set_uses_selector(t.uses_selector);
  m.set_searches(t.searches);
  m.set_hands(t.hands);
  return m;
}

v1::PlannerList to_proto(const std::vector<PlannerInfo>& planners) {
  v1::PlannerList m;
  for (const PlannerInfo& info : planners) {
    v1::PlannerDescription* d = m.add_planners();
    d->set_name(info.name);
    d->set_description(info.description);
    *d->mutable_traits() = to_proto(info.traits);
    add_params(info.params, d->mutable_params());
    d->set_default_selector(info.default_selector);
  }
  return m;
}

v1::TaskKind to_proto(Task task) {
  return task == Task::kClear ? v1::TASK_KIND_CLEAR : v1::TASK_KIND_RETRIEVE;
}

Task task_from_proto(v1::TaskKind kind) {
  return kind == v1::TASK_KIND_RETRIEVE ? Task::kRetrieve : Task::kClear;
}

v1::TaskStep to_proto(const TaskStep& t) {
  v1::TaskStep m;
  m.set_step(t.step);
  m.set_removed(t.removed);
  if (t.held) m.set_held(t.held);
  m.set_safe(t.plan.safe);
  m.set_note(t.plan.note);
  for (const Rank& r : t.plan.ranks) *m.add_ranks() = to_proto(r);
  m.set_plan_seconds(t.plan.seconds);
  m.set_states(t.plan.states);
  if (t.plan.collapse_free) m.set_collapse_free(*t.plan.collapse_free);
  m.set_views(t.views);
  m.set_max_du(t.max_dU);
  m.set_sum_du(t.sum_dU);
  m.set_sum_ds(t.sum_dS);
  m.set_rest(t.rest);
  m.set_measured(t.measured);
  m.set_boxes_left(t.boxes_left);
  m.set_collapse(t.collapse());
  if (t.after) *m.mutable_after() = to_proto(*t.after);
  if (t.plan.direction) *m.mutable_direction() = to_proto(*t.plan.direction);
  return m;
}

v1::TaskResult to_proto(const TaskHeader& h, const TaskOutcome& o) {
  v1::TaskResult m;
  m.set_planner(h.planner);
  *m.mutable_traits() = to_proto(h.traits);
  m.set_task(to_proto(h.goal.task));
  if (h.goal.target) m.set_target(*h.goal.target);
  m.set_knowledge(to_proto(h.knowledge));
  for (const TaskStep& t : o.steps) *m.add_steps() = to_proto(t);
  m.set_cleared(o.cleared);
  m.set_target_removed(o.target_removed);
  m.set_stop_reason(o.stop_reason);
  m.set_boxes_left(o.boxes_left);
  m.set_sum_du(o.sum_dU());
  m.set_max_du(o.max_dU());
  m.set_sum_ds(o.sum_dS());
  m.set_collapses(o.collapses());
  m.set_stopped(o.stopped);
  if (h.before) *m.mutable_before() = to_proto(*h.before);
  return m;
}

}  // namespace adom::io
