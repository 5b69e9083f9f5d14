// SPDX-License-Identifier: Apache-2.0
// Pose refinement by projection: each sweep pushes every overlapping pair apart along its
// separating normal (a Gauss-Seidel pass over the no-overlap constraints, the small-correction
// least squares of Mojtahedzadeh et al. solved by alternating projections), then lowers each
// box that rests on nothing onto what lies within max_gap below it; it stops when a sweep
// changes nothing.
#include "adom/pose_refinement.h"

#include <algorithm>

#include "geometry/box_collision.h"

namespace adom {
namespace {

// A contact normal whose z is below -this points down: the other body is under the box.
constexpr double kDown = 0.05;
// A gap below the box closes along its normal; steep ones (side contacts) are not "below".
constexpr double kBelow = 0.5;

struct Refiner {
  std::vector<Box>& boxes;
  const std::vector<double>& uncertainty;
  std::vector<Plane> planes;
  const RefineOptions& o;
  std::vector<geometry::BoxGeom> g;

  void move(size_t i, const Eigen::Vector3d& d) {
    boxes[i].position += d;
    g[i].center += d;
  }

  double share(size_t i, size_t j) const {
    const double sum = uncertainty[i] + uncertainty[j];
    return sum > 0.0 ? uncertainty[i] / sum : 0.5;
  }

  // The worst overlap found, resolving each as it is found when `resolve`.
  double overlaps(bool resolve) {
    double worst = 0.0;
    geometry::PairContact c;
    for (size_t i = 0; i < boxes.size(); ++i) {
      for (size_t j = i + 1; j < boxes.size(); ++j) {
        if (!geometry::box_box_contact(g[i], g[j], c) || c.depth <= o.tolerance) continue;
        worst = std::max(worst, c.depth);
        if (!resolve) continue;
        const double si = share(i, j);
        move(i, -si * c.depth * c.normal);
        move(j, (1.0 - si) * c.depth * c.normal);
      }
      for (const Plane& p : planes) {
        if (!geometry::box_plane_contact(g[i], p.normal, p.offset, c) || c.depth <= o.tolerance)
          continue;
        worst = std::max(worst, c.depth);
        if (resolve) move(i, c.depth * p.normal);
      }
    }
    return worst;
  }

  // How far box i can drop straight down before it touches something, or 0 when it already
  // rests on something (or nothing lies within max_gap below it).
  double drop(size_t i) const {
    geometry::PairContact c;
    double best = o.max_gap + 1.0;
    for (const Plane& p : planes)
      if (p.normal.z() > kDown &&
          geometry::box_plane_contact(g[i], p.normal, p.offset, c, o.max_gap)) {
        if (-c.depth <= o.tolerance) return 0.0;
        if (p.normal.z() > kBelow) best = std::min(best, -c.depth / p.normal.z());
      }
    for (size_t j = 0; j < boxes.size(); ++j) {
      if (j == i || !geometry::box_box_contact(g[i], g[j], c, 0.5 * o.max_gap) ||
          c.normal.z() >= -kDown)
        continue;
      if (-c.depth <= o.tolerance) return 0.0;
      if (c.normal.z() < -kBelow) best = std::min(best, -c.depth / -c.normal.z());
    }
    return best <= o.max_gap ? best : 0.0;
  }

  bool lower() {
    bool moved = false;
    for (size_t i = 0; i < boxes.size(); ++i)
      if (const double d = drop(i); d > o.tolerance) {
        move(i, {0.0, 0.0, -d});
        moved = true;
      }
    return moved;
  }
};

}  // namespace

std::string RefineOptions::invalid_reason() const {
  if (!(max_gap >= 0.0 && max_gap <= 0.1)) return "the refinement's max gap must be in [0, 0.1] m";
  if (!(tolerance > 0.0 && tolerance <= 0.01))
    return "the refinement's tolerance must be in (0, 0.01] m";
  if (max_iterations < 1 || max_iterations > 10000)
    return "the refinement's iterations must be in [1, 10000]";
  return "";
}

RefineReport refine_poses(std::vector<Box>& boxes, const std::vector<double>& uncertainty,
                          const std::vector<Plane>& walls, const RefineOptions& options) {
  Refiner r{boxes, uncertainty, {Plane{}}, options, {}};
  r.planes.insert(r.planes.end(), walls.begin(), walls.end());
  for (const Box& b : boxes) r.g.push_back(geometry::geom_of(b));
  const std::vector<Box> before = boxes;
  RefineReport report;
  report.worst_overlap_before = r.overlaps(false);
  while (report.iterations < options.max_iterations) {
    ++report.iterations;
    const double worst = r.overlaps(true);
    if (!r.lower() && worst <= options.tolerance) break;
  }
  report.worst_overlap_after = r.overlaps(false);
  for (size_t i = 0; i < boxes.size(); ++i)
    report.largest_move =
        std::max(report.largest_move, (boxes[i].position - before[i].position).norm());
  return report;
}

}  // namespace adom
