// SPDX-License-Identifier: Apache-2.0
#pragma once
// A second look: a selection whose pick could carry unseen mass is unsure, and the camera moves
// to the viewpoint on a ring around the pile that sees most of the unknown space beside that
// pick. The observers fuse the views (observation.h: ObserveOptions::more_viewpoints).
// docs/unknown-space.md.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "adom/observation.h"
#include "adom/selector.h"

namespace adom {

struct SecondLookOptions {
  int ring = 12;                // viewpoints, evenly spaced in azimuth
  double elevation_deg = 30.0;  // above the horizon, as the default viewpoint
  double distance = 0.0;        // m from the observed boxes' centre; 0: default_viewpoint's
  double unsure_mass = 1.0;     // kg: a pick that could carry more unseen mass is unsure
  std::string invalid_reason() const;
};

struct SecondLook {
  bool unsure = false;
  std::optional<Eigen::Vector3d> viewpoint;  // where to look from next, when unsure
  int cells_seen = 0;  // unknown sample points beside the pick that viewpoint has a clear line to
};

/// Whether `selection` is unsure and, if so, the ring viewpoint (not one of `used`, not inside
/// an observed box, above the ground) with a clear line past the observed boxes to the most
/// unknown points beside the pick's hidden faces. Fails when no ring viewpoint is valid.
Result<SecondLook> second_look(const Observation& observation, const Selection& selection,
                               const SecondLookOptions& options,
                               const std::vector<Eigen::Vector3d>& used);

struct LookedSelection {
  Observation observation;  // of every view taken (its viewpoint and more_viewpoints)
  Selection selection;      // on that observation
};

/// Observe, select and, while unsure and fewer than `views` views are taken, look again from
/// second_look's viewpoint and select on the fused observation. Fails on invalid options or
/// views < 1.
Result<LookedSelection> select_with_views(const Scene& truth, ObserveOptions options,
                                          const Selector& selector, int views,
                                          const SecondLookOptions& look, const StopCondition& stop);

}  // namespace adom
