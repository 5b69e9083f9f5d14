// SPDX-License-Identifier: Apache-2.0
#include "planners/removal_rollout.h"

#include <algorithm>

#include "adom/metrics.h"

namespace adom::planning {

RemovalRollout removal_rollout(const Scene& scene, int id, const PhysicsParams& physics,
                               double bound, const StopCondition& stop) {
  RemovalRollout r;
  const SettleOutcome out = settle(
      without_box(scene, id), physics,
      [&](const Simulation& sim) {
        r.peak = std::max(r.peak, measure_disturbance(scene, sim.scene()).max_dU);
        return r.peak <= bound;
      },
      stop);
  r.peak = std::max(r.peak, measure_disturbance(scene, out.scene).max_dU);
  r.stopped = out.stopped && stop.should_stop();
  r.after = out.scene;
  return r;
}

}  // namespace adom::planning
