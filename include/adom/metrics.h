// SPDX-License-Identifier: Apache-2.0
#pragma once
// How much a pile moved: the paper's Table I measures.

#include <vector>

#include "adom/scene.h"

namespace adom {

struct BoxDisturbance {
  int id = 0;
  double dU = 0.0;  // m g |dz|, J
  double dS = 0.0;  // |dp| of the centroid, m
};

struct Disturbance {
  double max_dU = 0.0, sum_dU = 0.0;  // J
  double max_dS = 0.0, sum_dS = 0.0;  // m
  std::vector<BoxDisturbance> boxes;  // in `after`'s order
};

/// Compares every box of `after` with the box of the same id in `before` (boxes missing from
/// `before` are skipped).
Disturbance measure_disturbance(const Scene& before, const Scene& after);

}  // namespace adom
