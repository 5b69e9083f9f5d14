// SPDX-License-Identifier: Apache-2.0
#pragma once
// An independent check of "at rest": can contact forces that push (never pull) and stay inside
// Coulomb's cone hold every box of the scene still against gravity? No simulation is involved:
// contacts come from the geometry and the forces from a non-negative least-squares problem, so
// the check shares nothing with the engines that settle the pile.

#include "adom/scene.h"

namespace adom {

struct StaticsOptions {
  double contact_tolerance = 2e-3;  // m: bodies this close may push on each other
  int cone_sides = 8;  // the friction cone is replaced by the pyramid inscribed in it (stricter)
};

struct StaticEquilibrium {
  /// The largest unbalanced force and torque over the boxes, each as a fraction of the box's
  /// weight (torque: of its weight times its half diagonal). ~1e-9 when balanced.
  double force_residual = 0.0;
  double torque_residual = 0.0;
  int worst = 0;  // the id of the box least in balance (0 for no boxes)
  /// Both residuals below `tolerance`.
  bool balanced(double tolerance = 1e-3) const {
    return force_residual <= tolerance && torque_residual <= tolerance;
  }
};

StaticEquilibrium static_equilibrium(const Scene& scene, const StaticsOptions& options = {});

}  // namespace adom
