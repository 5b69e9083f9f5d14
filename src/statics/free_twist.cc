// SPDX-License-Identifier: Apache-2.0
// The first-order free motions of one body among its contacts, as a linear program:
//   minimise v_z  over  v, w (and s >= 0 per contact point when contacts stick)
//   subject to  v + w x r_i = s_i a_i          (sticking: the point may only lift off)
//          or   a_i . (v + w x r_i) >= 0       (sliding: it may not move into the other body)
//   with |v_k| <= 1, |w_k| <= 1 / scale,
// where r_i is the point's offset from the centroid and a_i its `away` direction. A negative
// optimum is a way down for the body: translation, rotation about an edge or a point, or both.
#include <algorithm>
#include <cmath>

#include "adom/statics.h"
#include "statics/glpk_problem.h"

namespace adom {
namespace {

// The column of w_k in the row of (w x r)_j: (w x r)_j = sum_k cross[j][k] w_k.
Eigen::Matrix3d cross_rows(const Eigen::Vector3d& r) {
  Eigen::Matrix3d m;  // w x r = -[r]x w
  m << 0, r.z(), -r.y(), -r.z(), 0, r.x(), r.y(), -r.x(), 0;
  return m;
}

}  // namespace

double free_descent(const Eigen::Vector3d& centroid, double scale,
                    const std::vector<TwistContact>& contacts, bool slip) {
  glp_prob* lp = statics::new_problem();
  glp_set_obj_dir(lp, GLP_MIN);
  const int points = static_cast<int>(contacts.size());
  glp_add_cols(lp, 6 + (slip ? 0 : points));
  for (int k = 0; k < 3; ++k) {
    glp_set_col_bnds(lp, k + 1, GLP_DB, -1.0, 1.0);
    glp_set_col_bnds(lp, k + 4, GLP_DB, -1.0 / scale, 1.0 / scale);
  }
  glp_set_obj_coef(lp, 3, 1.0);  // v_z
  std::vector<int> ia{0}, ja{0};
  std::vector<double> ar{0.0};
  const auto put = [&](int row, int col, double value) {
    if (value != 0.0) ia.push_back(row), ja.push_back(col), ar.push_back(value);
  };
  if (points > 0) glp_add_rows(lp, slip ? points : 3 * points);
  for (int i = 0; i < points; ++i) {
    const TwistContact& c = contacts[static_cast<size_t>(i)];
    const Eigen::Matrix3d w_part = cross_rows(c.point - centroid);
    if (slip) {
      const int row = i + 1;
      glp_set_row_bnds(lp, row, GLP_LO, 0.0, 0.0);
      const Eigen::Vector3d w_coef = w_part.transpose() * c.away;  // a . (w x r)
      for (int k = 0; k < 3; ++k) put(row, k + 1, c.away[k]), put(row, k + 4, w_coef[k]);
      continue;
    }
    const int lift = 7 + i;
    glp_set_col_bnds(lp, lift, GLP_LO, 0.0, 0.0);
    for (int j = 0; j < 3; ++j) {
      const int row = 3 * i + j + 1;
      glp_set_row_bnds(lp, row, GLP_FX, 0.0, 0.0);
      put(row, j + 1, 1.0);
      for (int k = 0; k < 3; ++k) put(row, k + 4, w_part(j, k));
      put(row, lift, -c.away[j]);
    }
  }
  if (ar.size() > 1)
    glp_load_matrix(lp, static_cast<int>(ar.size()) - 1, ia.data(), ja.data(), ar.data());
  glp_smcp parm;
  glp_init_smcp(&parm);
  parm.msg_lev = GLP_MSG_OFF;
  // v = w = 0 is always feasible and the bounds keep it bounded: a failure is numerical, and
  // reads as the body free to fall, the verdict that cannot call a removal safe.
  double descent = 1.0;
  if (glp_simplex(lp, &parm) == 0 && glp_get_status(lp) == GLP_OPT)
    descent = std::max(0.0, -glp_get_obj_val(lp));
  statics::delete_problem(lp);
  return descent;
}

}  // namespace adom
