// SPDX-License-Identifier: Apache-2.0
#include "geometry/box_collision.h"

#include <fcl/narrowphase/detail/primitive_shape_algorithm/box_box.h>

namespace adom::geometry {

bool box_box_contact(const BoxGeom& a, const BoxGeom& b, PairContact& out, double inflate) {
  out.points.clear();
  // Bounding spheres first: cheaper than the 15 separating axes.
  const double reach = a.half.norm() + b.half.norm() + 2.0 * inflate;
  if ((a.center - b.center).squaredNorm() > reach * reach) return false;

  fcl::Transform3d ta = fcl::Transform3d::Identity();
  ta.linear() = a.rotation;
  ta.translation() = a.center;
  fcl::Transform3d tb = fcl::Transform3d::Identity();
  tb.linear() = b.rotation;
  tb.translation() = b.center;
  const fcl::Vector3d side_a = 2.0 * a.half + Eigen::Vector3d::Constant(2.0 * inflate);
  const fcl::Vector3d side_b = 2.0 * b.half + Eigen::Vector3d::Constant(2.0 * inflate);

  fcl::Vector3d normal;
  double depth = 0.0;
  int code = 0;
  std::vector<fcl::ContactPoint<double>> raw;
  raw.reserve(8);
  const int n = fcl::detail::boxBox2(side_a, ta, side_b, tb, normal, &depth, &code, 8, raw);
  if (n <= 0) return false;
  out.normal = normal.normalized();
  out.depth = depth - 2.0 * inflate;
  for (const auto& p : raw) out.points.push_back({p.pos, p.penetration_depth - 2.0 * inflate});
  return true;
}

bool box_plane_contact(const BoxGeom& box, const Eigen::Vector3d& n, double offset,
                       PairContact& out, double inflate) {
  out.points.clear();
  const double reach = box.half.cwiseProduct((box.rotation.transpose() * n).cwiseAbs()).sum();
  if (n.dot(box.center) - reach > offset + inflate) return false;
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3d s((k & 1) ? 1.0 : -1.0, (k & 2) ? 1.0 : -1.0, (k & 4) ? 1.0 : -1.0);
    const Eigen::Vector3d corner = box.center + box.rotation * s.cwiseProduct(box.half);
    const double depth = offset - n.dot(corner);
    if (depth >= -inflate) out.points.push_back({corner, depth});
  }
  out.normal = -n;
  out.depth = offset + reach - n.dot(box.center);
  return !out.points.empty();
}

bool boxes_overlap(const BoxGeom& a, const BoxGeom& b, double tolerance) {
  PairContact c;
  return box_box_contact(a, b, c) && c.depth > tolerance;
}

}  // namespace adom::geometry
