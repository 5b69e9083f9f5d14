// SPDX-License-Identifier: Apache-2.0
#pragma once
// Is a scene given as input physical: does it stand as it is? A floating box, or one that
// cannot be held by what it touches, would otherwise be ranked, removed and charged to the
// removal's dU. Two independent checks: the static one (statics.h, no simulation), and, for
// commands that simulate anyway, the rest certificate of the scene as given.

#include <optional>
#include <string>

#include "adom/physics.h"
#include "adom/scene.h"
#include "adom/stop.h"

namespace adom {

struct InputCheck {
  bool balanced = true;   // contact forces can hold every box (StaticEquilibrium::balanced)
  int worst = 0;          // the box least in balance
  double residual = 0.0;  // its unbalanced force or torque, as a fraction of its weight
  std::optional<RestCertificate> certificate;  // where the check simulated

  bool at_rest() const { return balanced && (!certificate || certificate->at_rest); }
  /// Why the scene is not at rest, one sentence ("" when it is).
  std::string problem() const;
};

/// The static check only: no simulation, milliseconds for a pile.
InputCheck check_input(const Scene& scene);
/// The static check and the rest certificate of `scene` as given, in `physics`'s engine.
InputCheck check_input(const Scene& scene, const PhysicsParams& physics,
                       const StopCondition& stop = {});

}  // namespace adom
