// SPDX-License-Identifier: Apache-2.0
#include "physics/contact_forces.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <unordered_set>

#include "geometry/box_collision.h"

namespace adom::physics {
namespace {

using Eigen::Vector3d;

geometry::BoxGeom geom_of(const BodyState& s, const Vector3d& half) {
  return {half, Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(s.R),
          Eigen::Map<const Vector3d>(s.p)};
}

Vector3d point_velocity(const BodyState& s, const Vector3d& x) {
  return Eigen::Map<const Vector3d>(s.v) +
         Eigen::Map<const Vector3d>(s.w).cross(x - Eigen::Map<const Vector3d>(s.p));
}

Vector3d to_world(const BodyState& s, const Vector3d& local) {
  return Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(s.R) * local +
         Eigen::Map<const Vector3d>(s.p);
}

Vector3d to_local(const BodyState& s, const Vector3d& world) {
  return Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(s.R).transpose() *
         (world - Eigen::Map<const Vector3d>(s.p));
}

// An anchor follows its contact point within this distance, m: resting points jitter by
// micrometres; a point that moved further (a sliding clip vertex) gets a new anchor.
constexpr double kMatchRadius = 2e-3;

void add_wrench(BodyWrench& w, const BodyState& s, const Vector3d& x, const Vector3d& f) {
  Eigen::Map<Vector3d>(w.f) += f;
  Eigen::Map<Vector3d>(w.t) += (x - Eigen::Map<const Vector3d>(s.p)).cross(f);
}

}  // namespace

double ContactForces::friction_of(int other) const {
  if (other >= 0) return law_.friction;
  return planes_[-1 - other].friction.value_or(law_.friction);
}

ContactForces::ContactForces(std::vector<Vector3d> half_sizes, std::vector<Plane> planes,
                             ContactLaw law)
    : half_sizes_(std::move(half_sizes)), planes_(std::move(planes)), law_(law) {}

// Calls visit(a, b, point, normal a->b) for every penetrating contact point; b = -1 - k is plane k.
template <class Visit>
void ContactForces::for_each_point(const std::vector<BodyState>& states, Visit&& visit) const {
  const int n = static_cast<int>(states.size());
  geometry::PairContact pc;
  for (int a = 0; a < n; ++a) {
    const geometry::BoxGeom ga = geom_of(states[a], half_sizes_[a]);
    for (size_t k = 0; k < planes_.size(); ++k) {
      const Plane& plane = planes_[k];
      if (!geometry::box_plane_contact(ga, plane.normal, plane.offset, pc)) continue;
      for (const auto& p : pc.points) visit(a, -1 - static_cast<int>(k), p, pc.normal);
    }
    for (int b = a + 1; b < n; ++b) {
      if (!geometry::box_box_contact(ga, geom_of(states[b], half_sizes_[b]), pc)) continue;
      for (const auto& p : pc.points)
        if (p.depth > 0.0) visit(a, b, p, pc.normal);
    }
  }
}

long ContactForces::pair_key(int a, int b) const {
  const long slots = static_cast<long>(half_sizes_.size() + planes_.size());
  return a * slots + (b >= 0 ? b : static_cast<long>(half_sizes_.size()) - 1 - b);
}

const ContactForces::Anchor* ContactForces::anchor_near(long key, const Vector3d& point,
                                                        const std::vector<BodyState>& states,
                                                        int a) const {
  const auto it = anchors_.find(key);
  if (it == anchors_.end()) return nullptr;
  const Anchor* best = nullptr;
  double nearest = kMatchRadius;
  for (const Anchor& an : it->second) {
    const double d = (to_world(states[a], an.on_a) - point).norm();
    if (d < nearest) nearest = d, best = &an;
  }
  return best;
}

namespace {

// The stretch of an anchor's spring in the tangent plane of n: b's end relative to a's, m.
template <class Anchor>
Vector3d stretch_of(const Anchor& an, const std::vector<BodyState>& states, int a, int b,
                    const Vector3d& n) {
  const Vector3d e =
      (b >= 0 ? to_world(states[b], an.on_b) : an.on_b) - to_world(states[a], an.on_a);
  return e - e.dot(n) * n;
}

}  // namespace

void ContactForces::compute(const std::vector<BodyState>& states,
                            std::vector<BodyWrench>& wrenches) const {
  wrenches.assign(states.size(), BodyWrench{{0, 0, 0}, {0, 0, 0}});
  for_each_point(states, [&](int a, int b, const geometry::ContactPoint& p, const Vector3d& n) {
    const Vector3d va = point_velocity(states[a], p.position);
    const Vector3d vb = b >= 0 ? point_velocity(states[b], p.position) : Vector3d::Zero();
    const Vector3d rel = vb - va;  // of the other body, seen from a
    const double closing = -rel.dot(n);
    const double fn = std::max(0.0, law_.stiffness * p.depth * (1.0 + law_.dissipation * closing));
    if (fn == 0.0) return;
    const double limit = friction_of(b) * fn;
    // Friction on b: damping against its slip (alone, the regularised Coulomb law) plus the
    // anchored spring that holds it still, together no more than the Coulomb limit.
    Vector3d ft = -(limit / law_.slip_speed) * (rel + closing * n);
    if (law_.tangential_stiffness > 0.0)
      if (const Anchor* an = anchor_near(pair_key(a, b), p.position, states, a))
        ft -= law_.tangential_stiffness * stretch_of(*an, states, a, b, n);
    if (const double f = ft.norm(); f > limit) ft *= limit / f;
    const Vector3d fb = fn * n + ft;  // a gets the opposite
    add_wrench(wrenches[a], states[a], p.position, -fb);
    if (b < 0) return;
    add_wrench(wrenches[b], states[b], p.position, fb);
  });
}

void ContactForces::commit(const std::vector<BodyState>& states) {
  if (law_.tangential_stiffness <= 0.0) return;
  std::unordered_map<long, std::vector<Anchor>> next;
  std::unordered_set<const Anchor*> used;  // each old anchor serves one point
  for_each_point(states, [&](int a, int b, const geometry::ContactPoint& p, const Vector3d& n) {
    const long key = pair_key(a, b);
    const Anchor* old = anchor_near(key, p.position, states, a);
    if (old && used.count(old)) old = nullptr;
    if (!old) {
      next[key].push_back(
          {to_local(states[a], p.position), b >= 0 ? to_local(states[b], p.position) : p.position});
      return;
    }
    used.insert(old);
    Anchor an = *old;
    // Slip: a spring stretched past mu k d / k_t is dragged back onto the limit.
    const double reach = friction_of(b) * law_.stiffness * p.depth / law_.tangential_stiffness;
    const Vector3d e = stretch_of(an, states, a, b, n);
    if (const double len = e.norm(); len > reach) {
      const Vector3d end_b =
          (b >= 0 ? to_world(states[b], an.on_b) : an.on_b) - e + e * (reach / len);
      an.on_b = b >= 0 ? to_local(states[b], end_b) : end_b;
    }
    next[key].push_back(an);
  });
  anchors_ = std::move(next);
}

double ContactForces::elastic_energy(const std::vector<BodyState>& states) const {
  double e = 0.0;
  for_each_point(states, [&](int a, int b, const geometry::ContactPoint& p, const Vector3d& n) {
    e += 0.5 * law_.stiffness * p.depth * p.depth;
    if (law_.tangential_stiffness > 0.0)
      if (const Anchor* an = anchor_near(pair_key(a, b), p.position, states, a))
        e += 0.5 * law_.tangential_stiffness * stretch_of(*an, states, a, b, n).squaredNorm();
  });
  return e;
}

}  // namespace adom::physics
