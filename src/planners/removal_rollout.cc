// SPDX-License-Identifier: Apache-2.0
#include "planners/removal_rollout.h"

#include <algorithm>

#include "adom/metrics.h"

namespace adom::planning {

namespace {

// Settles `start` in `physics`, raising r.peak with every box's dU from `before`.
void settle_from(const Scene& before, const Scene& start, const PhysicsParams& physics,
                 double bound, const StopCondition& stop, RemovalRollout& r) {
  const SettleOutcome out = settle(
      start, physics,
      [&](const Simulation& sim) {
        r.peak = std::max(r.peak, measure_disturbance(before, sim.scene()).max_dU);
        return r.peak <= bound;
      },
      stop);
  r.peak = std::max(r.peak, measure_disturbance(before, out.scene).max_dU);
  r.stopped = out.stopped && stop.should_stop();
  r.after = out.scene;
}

}  // namespace

RemovalRollout removal_rollout(const Scene& scene, int id, const PhysicsParams& physics,
                               double bound, const StopCondition& stop) {
  RemovalRollout r;
  settle_from(scene, without_box(scene, id), physics, bound, stop, r);
  return r;
}

RemovalRollout held_rollout(const Scene& scene, int id, int hold, const PhysicsParams& physics,
                            double bound, const StopCondition& stop) {
  RemovalRollout r;
  Scene held = without_box(scene, id);
  held.held.push_back(hold);
  settle_from(scene, held, physics, bound, stop, r);
  if (r.stopped || r.peak > bound) return r;
  settle_from(scene, without_box(r.after, hold), physics, bound, stop, r);
  return r;
}

}  // namespace adom::planning
