// SPDX-License-Identifier: Apache-2.0
#include "selectors/spherical_polygon.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace adom::kba {
namespace {

constexpr double kPi = 3.14159265358979323846;

double angle(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

std::vector<Eigen::Vector3d> unit_distinct(const std::vector<Eigen::Vector3d>& in) {
  std::vector<Eigen::Vector3d> out;
  for (const Eigen::Vector3d& v : in) {
    const double len = v.norm();
    if (!(len > 1e-12)) continue;
    const Eigen::Vector3d u = v / len;
    if (std::none_of(out.begin(), out.end(),
                     [&](const Eigen::Vector3d& w) { return u.dot(w) > 1.0 - 1e-12; }))
      out.push_back(u);
  }
  return out;
}

double worst(const Eigen::Vector3d& d, const std::vector<Eigen::Vector3d>& n) {
  double w = -INFINITY;
  for (const Eigen::Vector3d& m : n) w = std::max(w, d.dot(m));
  return w;
}

// A direction strictly inside F, if F has an interior.
std::optional<Eigen::Vector3d> interior_direction(const std::vector<Eigen::Vector3d>& n) {
  std::vector<Eigen::Vector3d> candidates;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& m : n) sum += m;
  if (sum.norm() > 1e-12) candidates.push_back(-sum.normalized());
  // The mean of F's vertices (pairwise great-circle intersections that violate no constraint).
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < n.size(); ++i)
    for (size_t j = i + 1; j < n.size(); ++j) {
      const Eigen::Vector3d c = n[i].cross(n[j]);
      if (c.norm() < 1e-12) continue;
      for (const Eigen::Vector3d& v :
           {Eigen::Vector3d(c.normalized()), Eigen::Vector3d(-c.normalized())})
        if (worst(v, n) <= 1e-9) mean += v;
    }
  if (mean.norm() > 1e-9) candidates.push_back(mean.normalized());
  for (const Eigen::Vector3d& d : candidates)
    if (worst(d, n) < -1e-9) return d;
  return std::nullopt;
}

// Indices of the planar convex hull of `p`, counter-clockwise (Andrew's monotone chain), without
// collinear points.
std::vector<int> convex_hull(const std::vector<Eigen::Vector2d>& p) {
  std::vector<int> idx(p.size());
  for (size_t i = 0; i < p.size(); ++i) idx[i] = static_cast<int>(i);
  std::sort(idx.begin(), idx.end(), [&](int a, int b) {
    return p[a].x() < p[b].x() || (p[a].x() == p[b].x() && p[a].y() < p[b].y());
  });
  auto cross = [&](int o, int a, int b) {
    return (p[a] - p[o]).x() * (p[b] - p[o]).y() - (p[a] - p[o]).y() * (p[b] - p[o]).x();
  };
  std::vector<int> h(2 * idx.size());
  size_t k = 0;
  for (size_t i = 0; i < idx.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], idx[i]) <= 1e-15) --k;
    h[k++] = idx[i];
  }
  for (size_t i = idx.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross(h[k - 2], h[k - 1], idx[i]) <= 1e-15) --k;
    h[k++] = idx[i];
  }
  h.resize(k > 1 ? k - 1 : k);
  return h;
}

}  // namespace

FreeDirections free_directions(const std::vector<Eigen::Vector3d>& normals) {
  const std::vector<Eigen::Vector3d> n = unit_distinct(normals);
  if (n.empty()) return {4.0 * kPi, std::nullopt};
  if (n.size() == 1) return {2.0 * kPi, Eigen::Vector3d(-n[0])};
  const std::optional<Eigen::Vector3d> inside = interior_direction(n);
  if (!inside) return {0.0, std::nullopt};

  // Gnomonic projection of the normals about c = -inside, where every normal has c . n > 0.
  const Eigen::Vector3d c = -*inside;
  const Eigen::Vector3d e1 = c.unitOrthogonal(), e2 = c.cross(e1);
  std::vector<Eigen::Vector2d> flat;
  for (const Eigen::Vector3d& m : n) flat.emplace_back(m.dot(e1) / m.dot(c), m.dot(e2) / m.dot(c));
  const std::vector<int> hull = convex_hull(flat);

  // Polar duality: area(F) = 2 pi - perimeter(hull); F's edge on the circle of hull vertex h has
  // length pi - (hull's interior angle at h), and the integral of d over F is
  // 1/2 sum_h length_h (-n_h).
  double perimeter = 0.0;
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
  const size_t k = hull.size();
  for (size_t i = 0; i < k; ++i) {
    const Eigen::Vector3d& h = n[hull[i]];
    const Eigen::Vector3d& next = n[hull[(i + 1) % k]];
    const Eigen::Vector3d& prev = n[hull[(i + k - 1) % k]];
    perimeter += angle(h, next);
    const Eigen::Vector3d tp = (prev - prev.dot(h) * h).normalized();
    const Eigen::Vector3d tn = (next - next.dot(h) * h).normalized();
    const double interior = k == 2 ? 0.0 : angle(tp, tn);
    moment -= 0.5 * (kPi - interior) * h;
  }
  const double area = std::max(0.0, 2.0 * kPi - perimeter);
  if (area <= 1e-12 || moment.norm() < 1e-12) return {area, std::nullopt};
  return {area, Eigen::Vector3d(moment.normalized())};
}

}  // namespace adom::kba
