// SPDX-License-Identifier: Apache-2.0
#include <algorithm>
#include <cmath>

#include "adom/observation.h"

namespace adom {
namespace {

// Shrinks boxes by this much (m) so a ray ending on a face or vertex does not count as entering.
constexpr double kSkin = 1e-7;

// True when the segment eye + t (target - eye), t in [0, 1), passes through the box's interior.
bool segment_enters(const Box& box, const Eigen::Vector3d& eye, const Eigen::Vector3d& target) {
  const Eigen::Matrix3d rt = box.rotation().transpose();
  const Eigen::Vector3d o = rt * (eye - box.position);
  const Eigen::Vector3d d = rt * (target - eye);
  const Eigen::Vector3d h = box.half_size() - Eigen::Vector3d::Constant(kSkin);
  double t0 = 0.0, t1 = 1.0 - 1e-9;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(d[k]) < 1e-15) {
      if (std::abs(o[k]) >= h[k]) return false;
      continue;
    }
    double a = (-h[k] - o[k]) / d[k], b = (h[k] - o[k]) / d[k];
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
    if (t0 >= t1) return false;
  }
  return true;
}

}  // namespace

bool sight_blocked(const std::vector<Box>& boxes, const Eigen::Vector3d& eye,
                   const Eigen::Vector3d& target) {
  return std::any_of(boxes.begin(), boxes.end(),
                     [&](const Box& b) { return segment_enters(b, eye, target); });
}

int visible_vertices(const Scene& scene, size_t box_index, const Eigen::Vector3d& eye) {
  int seen = 0;
  for (const Eigen::Vector3d& v : scene.boxes[box_index].corners()) {
    seen += !sight_blocked(scene.boxes, eye, v);
  }
  return seen;
}

std::string invalid_viewpoint_reason(const Scene& scene, const Eigen::Vector3d& eye) {
  if (!eye.allFinite() || eye.z() <= 0.0)
    return "the viewpoint must be finite and above the ground (z > 0)";
  for (const Box& b : scene.boxes) {
    const Eigen::Vector3d local = b.rotation().transpose() * (eye - b.position);
    if ((local.cwiseAbs() - b.half_size()).maxCoeff() < 0.0)
      return "the viewpoint is inside box " + std::to_string(b.id);
  }
  return "";
}

Eigen::Vector3d default_viewpoint(const Scene& scene) {
  if (scene.boxes.empty()) return {2.0, 0.0, 1.0};
  const Eigen::AlignedBox3d bounds = scene.bounds();
  const double distance = std::max(2.0, 3.0 * 0.5 * bounds.diagonal().norm());
  // cos 30 deg, 0, sin 30 deg
  return bounds.center() + distance * Eigen::Vector3d(0.8660254037844386, 0.0, 0.5);
}

}  // namespace adom
