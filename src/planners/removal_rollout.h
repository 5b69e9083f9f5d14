// SPDX-License-Identifier: Apache-2.0
#pragma once
// A planner's prediction of one removal: the scene settled without the box, and the largest dU
// of any other box while it settled (the peak, as DBA ranks by).

#include <limits>

#include "adom/physics.h"
#include "adom/stop.h"

namespace adom::planning {

struct RemovalRollout {
  double peak = 0.0;     // J; once past `bound` the rollout ended there, so a lower bound
  bool stopped = false;  // the stop condition ended it: no prediction
  Scene after;
};

/// Settles `scene` without box `id` in `physics`, ending once the peak passes `bound`.
RemovalRollout removal_rollout(const Scene& scene, int id, const PhysicsParams& physics,
                               double bound = std::numeric_limits<double>::infinity(),
                               const StopCondition& stop = {});

/// The same with a second hand: `hold` fixed where it is while box `id` leaves and the rest
/// settle, then lifted too and the rest settle again (removal.h's Hold); the peak over both,
/// of the boxes left, measured from `scene`.
RemovalRollout held_rollout(const Scene& scene, int id, int hold, const PhysicsParams& physics,
                            double bound = std::numeric_limits<double>::infinity(),
                            const StopCondition& stop = {});

}  // namespace adom::planning
