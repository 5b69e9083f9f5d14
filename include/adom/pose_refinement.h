// SPDX-License-Identifier: Apache-2.0
#pragma once
// Perceived poses made physically consistent before anyone reasons on them (Mojtahedzadeh's
// step): boxes perceived inside each other, inside the ground or a wall are pushed apart, and a
// box perceived floating a little above what lies under it is lowered onto it. Only positions
// move (a perceived orientation comes from a fitted plane and is far better known than the
// depth behind it); the least certain box of a pair moves most. docs/unknown-space.md.

#include <string>
#include <vector>

#include "adom/scene.h"

namespace adom {

struct RefineOptions {
  double max_gap = 0.02;     // m: a box with nothing this close below it is left where it is
  double tolerance = 5e-4;   // m: overlaps and gaps below this are left alone
  int max_iterations = 200;  // sweeps over every pair
  std::string invalid_reason() const;
};

struct RefineReport {
  double worst_overlap_before = 0.0;  // m, over box pairs, ground and walls
  double worst_overlap_after = 0.0;
  double largest_move = 0.0;  // m, one box's whole correction
  int iterations = 0;
};

/// Moves `boxes` as described above. `uncertainty[i]` (m, >= 0) is how far box i may be from
/// where it was perceived: a pair's overlap is shared in proportion to it (equally when both are
/// 0). Ground (z = 0) and `walls` never move.
RefineReport refine_poses(std::vector<Box>& boxes, const std::vector<double>& uncertainty,
                          const std::vector<Plane>& walls, const RefineOptions& options = {});

}  // namespace adom
