// SPDX-License-Identifier: Apache-2.0
#pragma once
// The free translation directions of a box held by unilateral contacts: the spherical polygon
// F = {d : |d| = 1, d . n_i <= 0 for every outward contact normal n_i}. docs/selectors.md.

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "adom/observation.h"
#include "adom/params.h"
#include "adom/selector.h"

namespace adom::kba {

struct FreeDirections {
  double area = 0.0;                        // sr, in [0, 4 pi]; 2 pi for one normal
  std::optional<Eigen::Vector3d> centroid;  // unit; empty when the area is 0
};

/// Exact area (2 pi minus the perimeter of the normals' spherical convex hull, by polar duality)
/// and centroid (from the boundary arcs) of F. `normals` need not be unit or distinct.
FreeDirections free_directions(const std::vector<Eigen::Vector3d>& normals);

/// KBA's reading of one observed box (docs/selectors.md): its contacts' normals (and, with
/// `hidden_supports`, those of its inferred hidden supports); none when a normal's z exceeds
/// `up_tolerance` (it carries something); with `assume_support`, a support below when no
/// normal points down.
FreeDirections box_free_directions(const ObservedBox& box, double up_tolerance, bool assume_support,
                                   bool hidden_supports);

/// The parameters every KBA-family selector reads box_free_directions with: up_tolerance and
/// assume_support.
std::vector<ParamSpec> free_direction_params();

/// KBA's choice from its ranks (areas, sr) and each box's centroid direction: the best of
/// best_of (higher wins, within `resolution`) when its area is positive, else none.
void choose_free(Selection& s, const std::vector<std::optional<Eigen::Vector3d>>& directions,
                 double resolution = 0.0);

/// `area` rounded to 1e-6 sr: equal areas computed from different normals differ in their last
/// bits, and a tie-break must see them as equal.
double tie_area(double area);

/// okba's and osea's class of a box, compared before its rank (docs/selectors.md): a box free to
/// move (area > 0) is in its occlusion_risk's tier (0, 1 or 2), one not free (area 0) in 3.
int occlusion_tier(const ObservedBox& box, double area);

}  // namespace adom::kba
