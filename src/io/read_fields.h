// SPDX-License-Identifier: Apache-2.0
#pragma once
// Reading proto3 `optional` fields at the boundary: a missing value is an error that names it.

#include <Eigen/Core>
#include <string>

#include "adom/v1/scene.pb.h"

namespace adom::io {

/// Reads a Vec3 whose every coordinate must be present; `what` names it in the error.
inline std::string read_vec3(const v1::Vec3& v, const std::string& what, Eigen::Vector3d& out) {
  if (!v.has_x()) return what + ".x is missing";
  if (!v.has_y()) return what + ".y is missing";
  if (!v.has_z()) return what + ".z is missing";
  out = {v.x(), v.y(), v.z()};
  return {};
}

}  // namespace adom::io
