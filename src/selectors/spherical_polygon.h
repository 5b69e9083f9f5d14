// SPDX-License-Identifier: Apache-2.0
#pragma once
// The free translation directions of a box held by unilateral contacts: the spherical polygon
// F = {d : |d| = 1, d . n_i <= 0 for every outward contact normal n_i}. docs/selectors.md.

#include <Eigen/Core>
#include <optional>
#include <vector>

namespace adom::kba {

struct FreeDirections {
  double area = 0.0;                        // sr, in [0, 4 pi]; 2 pi for one normal
  std::optional<Eigen::Vector3d> centroid;  // unit; empty when the area is 0
};

/// Exact area (2 pi minus the perimeter of the normals' spherical convex hull, by polar duality)
/// and centroid (from the boundary arcs) of F. `normals` need not be unit or distinct.
FreeDirections free_directions(const std::vector<Eigen::Vector3d>& normals);

}  // namespace adom::kba
