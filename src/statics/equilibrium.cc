// SPDX-License-Identifier: Apache-2.0
// Static equilibrium by non-negative least squares (Lawson & Hanson, "Solving Least Squares
// Problems", 1974, ch. 23): each contact point's force is a non-negative combination of the
// edges of a friction pyramid; the residual of the boxes' force and torque balance at the best
// such forces says whether the pile can stand.

#include <Eigen/Dense>
#include <cmath>
#include <vector>

#include "adom/contacts.h"
#include "adom/statics.h"

namespace adom {
namespace {

// min |A x - b| subject to x >= 0.
Eigen::VectorXd nnls(const Eigen::MatrixXd& A, const Eigen::VectorXd& b) {
  const int n = static_cast<int>(A.cols());
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
  std::vector<bool> passive(n, false);
  const double tol = 1e-12 * std::max(1.0, A.cwiseAbs().maxCoeff() * b.cwiseAbs().maxCoeff());
  for (int outer = 0; outer < 3 * n; ++outer) {
    const Eigen::VectorXd w = A.transpose() * (b - A * x);
    int t = -1;
    for (int j = 0; j < n; ++j)
      if (!passive[j] && w[j] > tol && (t < 0 || w[j] > w[t])) t = j;
    if (t < 0) break;
    passive[t] = true;
    for (int inner = 0; inner < 3 * n; ++inner) {
      std::vector<int> p;
      for (int j = 0; j < n; ++j)
        if (passive[j]) p.push_back(j);
      Eigen::MatrixXd Ap(A.rows(), static_cast<int>(p.size()));
      for (size_t k = 0; k < p.size(); ++k) Ap.col(static_cast<int>(k)) = A.col(p[k]);
      const Eigen::VectorXd zp = Ap.colPivHouseholderQr().solve(b);
      if (zp.minCoeff() > 0) {
        x.setZero();
        for (size_t k = 0; k < p.size(); ++k) x[p[k]] = zp[static_cast<int>(k)];
        break;
      }
      double alpha = 1.0;
      for (size_t k = 0; k < p.size(); ++k)
        if (zp[static_cast<int>(k)] <= 0)
          alpha = std::min(alpha, x[p[k]] / (x[p[k]] - zp[static_cast<int>(k)]));
      for (size_t k = 0; k < p.size(); ++k) {
        x[p[k]] += alpha * (zp[static_cast<int>(k)] - x[p[k]]);
        if (x[p[k]] <= 1e-15) x[p[k]] = 0, passive[p[k]] = false;
      }
    }
  }
  return x;
}

}  // namespace

StaticEquilibrium static_equilibrium(const Scene& scene, const StaticsOptions& options) {
  StaticEquilibrium out;
  const size_t nb = scene.boxes.size();
  if (nb == 0) return out;
  auto index = [&](int id) {
    for (size_t i = 0; i < nb; ++i)
      if (scene.boxes[i].id == id) return static_cast<int>(i);
    return -1;
  };
  const std::vector<BoxContacts> contacts = find_contacts(scene, options.contact_tolerance);
  const std::vector<Plane> supports = scene.supports();
  std::vector<double> scale(nb);  // a box's half diagonal: torques in force units
  for (size_t i = 0; i < nb; ++i) scale[i] = scene.boxes[i].half_size().norm();

  // Columns: one per (contact point, pyramid edge); a box-box contact is taken once, from the
  // box with the lower index, and acts on both.
  std::vector<Eigen::VectorXd> columns;
  const int sides = std::max(3, options.cone_sides);
  for (size_t i = 0; i < nb; ++i)
    for (const Contact& c : contacts[i].contacts) {
      const int j = c.other > 0 ? index(c.other) : -1;
      if (c.other > 0 && (j < 0 || static_cast<size_t>(j) < i)) continue;
      double mu = scene.friction;
      if (c.other < 0) mu = supports[static_cast<size_t>(-c.other)].friction.value_or(mu);
      if (c.other == kGroundId) mu = supports[0].friction.value_or(mu);
      const double inscribed = mu * std::cos(M_PI / sides);
      const Eigen::Vector3d push = -c.normal;  // on box i, away from the other body
      const Eigen::Vector3d u = push.unitOrthogonal(), v = push.cross(u);
      for (const Eigen::Vector3d& p : c.points)
        for (int k = 0; k < sides; ++k) {
          const double a = 2 * M_PI * k / sides;
          const Eigen::Vector3d f = push + inscribed * (std::cos(a) * u + std::sin(a) * v);
          Eigen::VectorXd col = Eigen::VectorXd::Zero(6 * static_cast<int>(nb));
          const Box& bi = scene.boxes[i];
          col.segment<3>(6 * i) = f / (bi.mass() * kGravity);
          col.segment<3>(6 * i + 3) =
              (p - bi.position).cross(f) / (bi.mass() * kGravity * scale[i]);
          if (j >= 0) {
            const Box& bj = scene.boxes[static_cast<size_t>(j)];
            col.segment<3>(6 * j) = -f / (bj.mass() * kGravity);
            col.segment<3>(6 * j + 3) = (p - bj.position).cross(-f) /
                                        (bj.mass() * kGravity * scale[static_cast<size_t>(j)]);
          }
          columns.push_back(std::move(col));
        }
    }
  // Rows are each box's balance in units of its own weight: the contact forces must cancel
  // gravity, (0, 0, +1) in those units, and exert no net torque about the centroid.
  Eigen::VectorXd b = Eigen::VectorXd::Zero(6 * static_cast<int>(nb));
  for (size_t i = 0; i < nb; ++i) b[6 * static_cast<int>(i) + 2] = 1.0;
  Eigen::MatrixXd A(6 * static_cast<int>(nb), static_cast<int>(columns.size()));
  for (size_t k = 0; k < columns.size(); ++k) A.col(static_cast<int>(k)) = columns[k];
  const Eigen::VectorXd r = columns.empty() ? b : Eigen::VectorXd(b - A * nnls(A, b));
  double worst = -1.0;
  for (size_t i = 0; i < nb; ++i) {
    const double f = r.segment<3>(6 * i).norm(), t = r.segment<3>(6 * i + 3).norm();
    if (std::max(f, t) > worst) worst = std::max(f, t), out.worst = scene.boxes[i].id;
    out.force_residual = std::max(out.force_residual, f);
    out.torque_residual = std::max(out.torque_residual, t);
  }
  return out;
}

}  // namespace adom
