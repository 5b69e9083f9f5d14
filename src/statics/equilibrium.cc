// SPDX-License-Identifier: Apache-2.0
// Static equilibrium by non-negative least squares (Lawson & Hanson, "Solving Least Squares
// Problems", 1974, ch. 23): each contact point's force is a non-negative combination of the
// edges of a friction pyramid; the residual of the boxes' force and torque balance at the best
// such forces says whether the pile can stand.

#include <Eigen/Dense>
#include <cmath>
#include <vector>

#include "adom/statics.h"
#include "statics/pyramid.h"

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
  std::vector<StaticBody> bodies;
  std::vector<PointContact> contacts;
  static_problem(scene, options, bodies, contacts);

  // Columns: one per (contact point, pyramid edge), in each box's units of weight.
  std::vector<Eigen::VectorXd> columns;
  const int sides = std::max(3, options.cone_sides);
  auto add = [&](Eigen::VectorXd& col, int body, const Eigen::Vector3d& p,
                 const Eigen::Vector3d& f) {
    const StaticBody& b = bodies[static_cast<size_t>(body)];
    col.segment<3>(6 * body) = f / (b.mass * kGravity);
    col.segment<3>(6 * body + 3) = (p - b.centroid).cross(f) / (b.mass * kGravity * b.scale);
  };
  for (const PointContact& c : contacts)
    for (const Eigen::Vector3d& f : statics::pyramid_edges(c, sides, options.outside_cone)) {
      Eigen::VectorXd col = Eigen::VectorXd::Zero(6 * static_cast<int>(nb));
      add(col, c.body, c.point, f);
      if (c.other >= 0) add(col, c.other, c.point, -f);
      columns.push_back(std::move(col));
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
