// SPDX-License-Identifier: Apache-2.0
#include <algorithm>
#include <cmath>

#include "adom/perception.h"

namespace adom {

double box_orientation_error(const Box& truth, const Eigen::Quaterniond& estimate) {
  const Eigen::Matrix3d E = truth.rotation().transpose() * estimate.toRotationMatrix();
  double best = 180.0;
  // The 24 proper rotations that permute the box's axes (with signs); those that map its size
  // onto itself are its symmetries.
  const int perms[6][3] = {{0, 1, 2}, {1, 2, 0}, {2, 0, 1}, {0, 2, 1}, {2, 1, 0}, {1, 0, 2}};
  for (const auto& p : perms) {
    bool symmetric = true;
    for (int i = 0; i < 3; ++i)
      symmetric = symmetric && std::abs(truth.size[p[i]] - truth.size[i]) <= 1e-3;
    if (!symmetric) continue;
    for (int signs = 0; signs < 8; ++signs) {
      Eigen::Matrix3d S = Eigen::Matrix3d::Zero();
      for (int i = 0; i < 3; ++i) S(p[i], i) = (signs >> i) & 1 ? -1.0 : 1.0;
      if (S.determinant() < 0) continue;
      const double c = std::clamp((E * S.transpose()).trace() * 0.5 - 0.5, -1.0, 1.0);
      best = std::min(best, std::acos(c) * 180.0 / M_PI);
    }
  }
  return best;
}

}  // namespace adom
