// SPDX-License-Identifier: Apache-2.0
#pragma once
// Shared by the unknown spaces: whether a point lies in one of the boxes a sensor knows, and in
// the neighbourhood of those boxes the unknown space is clipped to.

#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "adom/scene.h"

namespace adom {

/// Whether `p` lies inside one of `boxes`, each grown by `inflate` (m) on every side.
bool inside_any(const std::vector<Box>& boxes, const Eigen::Vector3d& p, double inflate);

/// The cells of a grid (edge `resolution`, filling `region`) inside the axis-aligned bounds of
/// one of `boxes` grown by `margin`, rasterised once so that a query is a lookup.
class Neighbourhood {
 public:
  Neighbourhood(const std::vector<Box>& boxes, const Eigen::AlignedBox3d& region, double resolution,
                double margin);
  bool contains(const Eigen::Vector3d& p) const;
  /// The grid's cell count, and the index of the cell a point of the region lies in.
  size_t size() const { return near_.size(); }
  size_t cell(const Eigen::Vector3d& p) const;

 private:
  Eigen::AlignedBox3d region_;
  double resolution_;
  int nx_ = 0, ny_ = 0, nz_ = 0;
  std::vector<uint8_t> near_;
};

}  // namespace adom
