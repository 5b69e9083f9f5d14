// SPDX-License-Identifier: Apache-2.0
#include "adom/removal.h"

#include <algorithm>

namespace adom {
namespace {

// One settle of `scene` and, when it rests, its certificate; phases named with `prefix`.
struct Part {
  SettleOutcome settled;
  RestCertificate certificate;
  bool rest() const { return settled.rest && certificate.at_rest; }
  bool stopped() const { return settled.stopped || certificate.stopped; }
};

Part settle_and_certify(const Scene& scene, const PhysicsParams& params,
                        const SettleMonitor& monitor, const StopCondition& stop,
                        const std::string& prefix, std::vector<PhysicsPhase>& phases) {
  Part p;
  p.settled = settle(scene, params, monitor, stop);
  for (PhysicsPhase& ph : collapse_and_hold(p.settled)) {
    ph.name = prefix + ph.name;
    phases.push_back(std::move(ph));
  }
  if (p.settled.rest) {
    p.certificate = certify_rest(p.settled.scene, params, monitor, stop);
    phases.push_back(phase(prefix + "certify", p.certificate));
  }
  return p;
}

}  // namespace

std::string bad_held_id(int id) {
  return "the held box's id must be positive, not " + std::to_string(id);
}

std::string invalid_hold_reason(const Scene& pile, int id, const Hold& hold) {
  if (hold.id == 0) return {};
  if (hold.id < 0) return bad_held_id(hold.id);
  if (hold.id == id)
    return "the second hand cannot hold box " + std::to_string(id) + ", the box being lifted";
  if (!pile.find(hold.id))
    return "no box with id " + std::to_string(hold.id) + " in the scene to hold";
  return {};
}

Result<Removal> remove_box(const Scene& pile, int id, const PhysicsParams& params,
                           const SettleMonitor& monitor, const StopCondition& stop) {
  return remove_box(pile, id, Hold{}, params, monitor, stop);
}

Result<Removal> remove_box(const Scene& pile, int id, const Hold& hold, const PhysicsParams& params,
                           const SettleMonitor& monitor, const StopCondition& stop) {
  if (!pile.find(id)) return Error{"no box with id " + std::to_string(id) + " in the scene"};
  if (auto why = invalid_hold_reason(pile, id, hold); !why.empty()) return Error{why};
  Removal r;
  r.removed = id;
  r.held = hold.id;
  Scene after = without_box(pile, id);
  if (hold.id != 0) after.held.push_back(hold.id);
  Part part = settle_and_certify(after, params, monitor, stop, hold.id ? "held " : "", r.phases);
  r.settle_time = part.settled.time;
  after = part.settled.scene;
  if (hold.id != 0) {
    std::erase(after.held, hold.id);
    // Only a held part at rest goes on: the second hand does not let go of a pile still moving.
    if (part.rest()) {
      if (!hold.release) after = without_box(after, hold.id);
      r.released = hold.release;
      part = settle_and_certify(after, params, monitor, stop, "", r.phases);
      r.settle_time += part.settled.time;
      after = part.settled.scene;
    }
  }
  for (PhysicsPhase& p : r.phases) p.engine = params.engine;
  r.certificate = part.certificate;
  r.rest = part.rest();
  r.stopped = part.stopped();
  r.disturbance = measure_disturbance(pile, after);
  r.after = std::move(after);
  return r;
}

}  // namespace adom
