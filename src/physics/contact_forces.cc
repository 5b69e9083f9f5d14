#include "physics/contact_forces.h"

#include <Eigen/Geometry>
#include <algorithm>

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
    const Vector3d slip = rel + closing * n;
    const double speed = slip.norm();
    const double scale = friction_of(b) * fn / std::max(speed, law_.slip_speed);
    // Force on b: pushed along +n, dragged against its slip; a gets the opposite.
    const Vector3d fb = fn * n - scale * slip;
    add_wrench(wrenches[a], states[a], p.position, -fb);
    if (b < 0) return;
    add_wrench(wrenches[b], states[b], p.position, fb);
  });
}

namespace {

struct Push {
  Vector3d point;
  Vector3d direction;  // unit, of the normal force on the body
  double force;        // N, elastic part k d
  double friction;     // Coulomb coefficient of this contact
};

bool balanced(const std::vector<Push>& pushes, const Vector3d& centre, double mass,
              double reach, double cone_scale, double slack) {
  const double weight = mass * kGravity;
  if (pushes.empty()) return false;
  Vector3d f = Vector3d(0, 0, -weight), t = Vector3d::Zero();
  for (const Push& p : pushes) {
    f += p.force * p.direction;
    t += (p.point - centre).cross(p.force * p.direction);
  }
  // Find friction x (two tangents per point) inside the cones |x_k| <= mu fn_k that best cancels
  // (f, t), residuals measured in units of the weight (and weight * reach): a convex problem,
  // solved by accelerated projected gradient from x = 0.
  const int k = static_cast<int>(pushes.size());
  Eigen::MatrixXd a(6, 2 * k);
  for (int i = 0; i < k; ++i) {
    const Vector3d t1 = pushes[i].direction.unitOrthogonal();
    const Vector3d t2 = pushes[i].direction.cross(t1);
    const Vector3d r = pushes[i].point - centre;
    a.col(2 * i) << t1 / weight, r.cross(t1) / (weight * reach);
    a.col(2 * i + 1) << t2 / weight, r.cross(t2) / (weight * reach);
  }
  Eigen::VectorXd b(6);
  b << -f / weight, -t / (weight * reach);
  const double step = 1.0 / std::max(1e-30, a.squaredNorm());
  Eigen::VectorXd x = Eigen::VectorXd::Zero(2 * k), y = x, previous = x;
  auto project = [&](Eigen::VectorXd& v) {
    for (int i = 0; i < k; ++i) {
      const double cap = cone_scale * pushes[i].friction * pushes[i].force, len = std::hypot(v(2 * i), v(2 * i + 1));
      if (len > cap) v.segment<2>(2 * i) *= cap / len;
    }
  };
  for (int it = 0; it < 200; ++it) {
    previous = x;
    x = y - step * (a.transpose() * (a * y - b));
    project(x);
    y = x + (static_cast<double>(it) / (it + 3)) * (x - previous);
  }
  const Eigen::VectorXd miss = a * x - b;
  return miss.head<3>().norm() <= slack && miss.tail<3>().norm() <= slack;
}

}  // namespace

std::vector<char> ContactForces::held(const std::vector<BodyState>& states,
                                      const std::vector<double>& masses, double cone_scale,
                                      double slack) const {
  std::vector<std::vector<Push>> pushes(states.size());
  for_each_point(states, [&](int a, int b, const geometry::ContactPoint& p, const Vector3d& n) {
    const double fn = law_.stiffness * p.depth;
    pushes[a].push_back({p.position, -n, fn, friction_of(b)});
    if (b >= 0) pushes[b].push_back({p.position, n, fn, friction_of(b)});
  });
  std::vector<char> out(states.size());
  for (size_t i = 0; i < states.size(); ++i)
    out[i] = balanced(pushes[i], Eigen::Map<const Vector3d>(states[i].p), masses[i],
                      half_sizes_[i].norm(), cone_scale, slack);
  return out;
}

double ContactForces::elastic_energy(const std::vector<BodyState>& states) const {
  double e = 0.0;
  for_each_point(states, [&](int, int, const geometry::ContactPoint& p, const Vector3d&) {
    e += 0.5 * law_.stiffness * p.depth * p.depth;
  });
  return e;
}

}  // namespace adom::physics
