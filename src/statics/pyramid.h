// SPDX-License-Identifier: Apache-2.0
#pragma once
// The friction pyramid both statics solvers use: `sides` edges inside Coulomb's cone, or (for a
// proof that a box cannot be held) about it.

#include <Eigen/Geometry>
#include <cmath>
#include <vector>

#include "adom/statics.h"

namespace adom::statics {

/// The edges of the pyramid of the forces `c` can exert: unit push + friction. Inside the cone
/// (`outside` false) the edges lie at cos(pi/sides) of the friction limit, so every force of the
/// pyramid is one Coulomb allows; outside, at 1/cos(pi/sides), the pyramid circumscribed about
/// the cone, which holds every force Coulomb allows.
inline std::vector<Eigen::Vector3d> pyramid_edges(const PointContact& c, int sides,
                                                  bool outside = false) {
  const double inscribed =
      c.friction * (outside ? 1.0 / std::cos(M_PI / sides) : std::cos(M_PI / sides));
  const Eigen::Vector3d u = c.push.unitOrthogonal(), v = c.push.cross(u);
  std::vector<Eigen::Vector3d> edges;
  for (int k = 0; k < sides; ++k) {
    const double a = 2 * M_PI * k / sides;
    edges.push_back(c.push + inscribed * (std::cos(a) * u + std::sin(a) * v));
  }
  return edges;
}

}  // namespace adom::statics
