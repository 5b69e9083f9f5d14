// SPDX-License-Identifier: Apache-2.0
#pragma once
// The friction pyramid both statics solvers use: `sides` edges inscribed in Coulomb's cone.

#include <Eigen/Geometry>
#include <cmath>
#include <vector>

#include "adom/statics.h"

namespace adom::statics {

/// The edges of the pyramid of the forces `c` can exert: push + inscribed friction, unit push.
inline std::vector<Eigen::Vector3d> pyramid_edges(const PointContact& c, int sides) {
  const double inscribed = c.friction * std::cos(M_PI / sides);
  const Eigen::Vector3d u = c.push.unitOrthogonal(), v = c.push.cross(u);
  std::vector<Eigen::Vector3d> edges;
  for (int k = 0; k < sides; ++k) {
    const double a = 2 * M_PI * k / sides;
    edges.push_back(c.push + inscribed * (std::cos(a) * u + std::sin(a) * v));
  }
  return edges;
}

}  // namespace adom::statics
