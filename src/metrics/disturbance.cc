// SPDX-License-Identifier: Apache-2.0
#include <algorithm>
#include <cmath>

#include "adom/metrics.h"

namespace adom {

Disturbance measure_disturbance(const Scene& before, const Scene& after) {
  Disturbance d;
  for (const Box& b : after.boxes) {
    const Box* was = before.find(b.id);
    if (!was) continue;
    const Eigen::Vector3d dp = b.position - was->position;
    const BoxDisturbance bd{b.id, b.mass() * kGravity * std::abs(dp.z()), dp.norm()};
    d.boxes.push_back(bd);
    d.max_dU = std::max(d.max_dU, bd.dU);
    d.max_dS = std::max(d.max_dS, bd.dS);
    d.sum_dU += bd.dU;
    d.sum_dS += bd.dS;
  }
  return d;
}

}  // namespace adom
