// SPDX-License-Identifier: Apache-2.0
#include "adom/removal.h"

namespace adom {

Result<Removal> remove_box(const Scene& pile, int id, const PhysicsParams& params,
                           const SettleMonitor& monitor, const StopCondition& stop) {
  if (!pile.find(id)) return Error{"no box with id " + std::to_string(id) + " in the scene"};
  SettleOutcome settled = settle(without_box(pile, id), params, monitor, stop);
  Removal r;
  r.removed = id;
  r.phases = collapse_and_hold(settled);
  if (settled.rest) {
    r.certificate = certify_rest(settled.scene, params, monitor, stop);
    r.phases.push_back(phase("certify", r.certificate));
  }
  for (PhysicsPhase& p : r.phases) p.engine = params.engine;
  r.rest = settled.rest && r.certificate.at_rest;
  r.stopped = settled.stopped || r.certificate.stopped;
  r.settle_time = settled.time;
  r.disturbance = measure_disturbance(pile, settled.scene);
  r.after = std::move(settled.scene);
  return r;
}

}  // namespace adom
