#include "adom/removal.h"

namespace adom {

Result<Removal> remove_box(const Scene& pile, int id, const PhysicsParams& params,
                           const SettleMonitor& monitor) {
  if (!pile.find(id)) return Error{"no box with id " + std::to_string(id) + " in the scene"};
  SettleOutcome settled = settle(without_box(pile, id), params, monitor, /*start_asleep=*/true);
  Removal r;
  r.removed = id;
  r.rest = settled.rest;
  r.settle_time = settled.time;
  r.disturbance = measure_disturbance(pile, settled.scene);
  r.after = std::move(settled.scene);
  return r;
}

}  // namespace adom
