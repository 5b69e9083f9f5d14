// SPDX-License-Identifier: Apache-2.0
#include "adom/input_check.h"

#include <cstdio>

#include "adom/statics.h"

namespace adom {

std::string InputCheck::problem() const {
  char buf[240];
  if (!balanced) {
    std::snprintf(buf, sizeof buf,
                  "the scene is not at rest: box %d cannot be held by what it touches (%.0f%% of "
                  "its weight unbalanced)",
                  worst, 100.0 * residual);
    return buf;
  }
  if (certificate && !certificate->at_rest) {
    std::snprintf(buf, sizeof buf,
                  "the scene is not at rest: left to itself, box %d moves %.1f mm in %.2f s",
                  certificate->drift.id, 1e3 * certificate->drift.distance, certificate->time);
    return buf;
  }
  return "";
}

InputCheck check_input(const Scene& scene) {
  // The warning says a box cannot be held: that must be so for Coulomb's cone itself, not only
  // for the stricter pyramid inside it (a mujoco pile that stands 10 s in all three engines was
  // 2% out of balance with the inner one; docs/physics.md).
  StaticsOptions lenient;
  lenient.outside_cone = true;
  const StaticEquilibrium statics = static_equilibrium(scene, lenient);
  InputCheck c;
  c.balanced = statics.balanced();
  c.worst = statics.worst;
  c.residual = std::max(statics.force_residual, statics.torque_residual);
  return c;
}

InputCheck check_input(const Scene& scene, const PhysicsParams& physics,
                       const StopCondition& stop) {
  InputCheck c = check_input(scene);
  c.certificate = certify_rest(scene, physics, {}, stop);
  return c;
}

}  // namespace adom
