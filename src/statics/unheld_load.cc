// SPDX-License-Identifier: Apache-2.0
// The load a set of contacts cannot hold, as a linear program:
//   minimise sum (s+ + s-)  subject to  A lambda + s+ - s- = g,  lambda, s+, s- >= 0,
// where lambda are the forces along the friction pyramids' edges, A maps them to every body's
// force and torque (scaled to force), and g is each body's weight. GLPK's simplex solves it
// (Debian's GLPK keeps its state thread-local, so problems may be solved in parallel).
#include <glpk.h>

#include <cmath>

#include "adom/contacts.h"
#include "adom/statics.h"
#include "statics/glpk_problem.h"
#include "statics/pyramid.h"

namespace adom {
namespace {

struct Column {
  std::vector<int> rows;  // 1-based
  std::vector<double> values;
};

}  // namespace

void static_problem(const Scene& scene, const StaticsOptions& options,
                    std::vector<StaticBody>& bodies, std::vector<PointContact>& contacts) {
  bodies.clear();
  contacts.clear();
  const size_t nb = scene.boxes.size();
  for (const Box& b : scene.boxes) bodies.push_back({b.position, b.mass(), b.half_size().norm()});
  auto index = [&](int id) {
    for (size_t i = 0; i < nb; ++i)
      if (scene.boxes[i].id == id) return static_cast<int>(i);
    return -1;
  };
  const std::vector<BoxContacts> found = find_contacts(scene, options.contact_tolerance);
  const std::vector<Plane> supports = scene.supports();
  for (size_t i = 0; i < nb; ++i)
    for (const Contact& c : found[i].contacts) {
      // A box-box contact is taken once, from the box with the lower index, and acts on both.
      const int j = c.other > 0 ? index(c.other) : -1;
      if (c.other > 0 && (j < 0 || static_cast<size_t>(j) < i)) continue;
      double mu = scene.friction;
      if (c.other < 0) mu = supports[static_cast<size_t>(-c.other)].friction.value_or(mu);
      if (c.other == kGroundId) mu = supports[0].friction.value_or(mu);
      for (const Eigen::Vector3d& p : c.points)
        contacts.push_back({static_cast<int>(i), j, p, -c.normal, mu});
    }
}

UnheldLoadProblem::UnheldLoadProblem(const std::vector<StaticBody>& bodies,
                                     const std::vector<PointContact>& contacts, int cone_sides)
    : bodies_(static_cast<int>(bodies.size())),
      sides_(std::max(3, cone_sides)),
      contacts_(contacts),
      lp_(statics::new_problem()) {
  auto add = [](Column& col, int body, const StaticBody& b, const Eigen::Vector3d& p,
                const Eigen::Vector3d& f) {
    const Eigen::Vector3d t = (p - b.centroid).cross(f) / b.scale;
    for (int k = 0; k < 3; ++k) {
      col.rows.push_back(6 * body + k + 1), col.values.push_back(f[k]);
      col.rows.push_back(6 * body + 3 + k + 1), col.values.push_back(t[k]);
    }
  };
  std::vector<Column> columns;
  for (const PointContact& c : contacts)
    for (const Eigen::Vector3d& f : statics::pyramid_edges(c, sides_)) {
      Column col;
      add(col, c.body, bodies[static_cast<size_t>(c.body)], c.point, f);
      if (c.other >= 0) add(col, c.other, bodies[static_cast<size_t>(c.other)], c.point, -f);
      columns.push_back(std::move(col));
    }
  const int rows = 6 * bodies_, forces = static_cast<int>(columns.size());
  glp_prob* lp = static_cast<glp_prob*>(lp_);
  glp_set_obj_dir(lp, GLP_MIN);
  if (rows == 0) return;
  glp_add_rows(lp, rows);
  weights_.assign(static_cast<size_t>(rows), 0.0);
  for (int i = 0; i < bodies_; ++i) {
    weights_[static_cast<size_t>(6 * i + 2)] = bodies[static_cast<size_t>(i)].mass * kGravity;
    for (int k = 0; k < 6; ++k) {
      const double w = weights_[static_cast<size_t>(6 * i + k)];
      glp_set_row_bnds(lp, 6 * i + k + 1, GLP_FX, w, w);
    }
  }
  glp_add_cols(lp, forces + 2 * rows);
  std::vector<int> ia{0}, ja{0};
  std::vector<double> ar{0.0};
  for (int j = 0; j < forces; ++j) {
    glp_set_col_bnds(lp, j + 1, GLP_LO, 0.0, 0.0);
    const Column& col = columns[static_cast<size_t>(j)];
    for (size_t k = 0; k < col.rows.size(); ++k)
      if (col.values[k] != 0.0)
        ia.push_back(col.rows[k]), ja.push_back(j + 1), ar.push_back(col.values[k]);
  }
  for (int r = 0; r < rows; ++r)
    for (int sign = 0; sign < 2; ++sign) {
      const int j = forces + 2 * r + sign + 1;
      glp_set_col_bnds(lp, j, GLP_LO, 0.0, 0.0);
      glp_set_obj_coef(lp, j, 1.0);
      ia.push_back(r + 1), ja.push_back(j), ar.push_back(sign == 0 ? 1.0 : -1.0);
    }
  glp_load_matrix(lp, static_cast<int>(ia.size()) - 1, ia.data(), ja.data(), ar.data());
}

UnheldLoadProblem::~UnheldLoadProblem() { statics::delete_problem(static_cast<glp_prob*>(lp_)); }

double UnheldLoadProblem::optimise() {
  glp_prob* lp = static_cast<glp_prob*>(lp_);
  glp_smcp parm;
  glp_init_smcp(&parm);
  parm.msg_lev = GLP_MSG_OFF;
  // From the current basis, and if it will not do (singular), from the standard one.
  for (int attempt = 0; attempt < 2; ++attempt) {
    if (glp_simplex(lp, &parm) == 0 && glp_get_status(lp) == GLP_OPT)
      return std::max(0.0, glp_get_obj_val(lp));
    glp_std_basis(lp);
  }
  // The slacks make every problem feasible and bounded: failing is numerical. Count every
  // body's weight as unheld, the verdict that cannot call a pile safe.
  double weight = 0.0;
  for (double w : weights_) weight += w;
  return weight;
}

UnheldLoad UnheldLoadProblem::solve() {
  UnheldLoad out;
  out.normal.assign(contacts_.size(), 0.0);
  if (bodies_ == 0) return out;
  out.load = optimise();
  glp_prob* lp = static_cast<glp_prob*>(lp_);
  for (size_t c = 0; c < contacts_.size(); ++c)
    for (int k = 0; k < sides_; ++k)
      out.normal[c] += glp_get_col_prim(lp, static_cast<int>(c) * sides_ + k + 1);
  // A body's share: the slacks of its six balance rows (the objective is their sum).
  const int forces = static_cast<int>(contacts_.size()) * sides_;
  out.body.assign(static_cast<size_t>(bodies_), 0.0);
  for (int r = 0; r < 6 * bodies_; ++r)
    for (int sign = 0; sign < 2; ++sign)
      out.body[static_cast<size_t>(r / 6)] += glp_get_col_prim(lp, forces + 2 * r + sign + 1);
  return out;
}

double UnheldLoadProblem::without(int body, bool warm) {
  if (bodies_ <= 1) return 0.0;
  glp_prob* lp = static_cast<glp_prob*>(lp_);
  const int rows = glp_get_num_rows(lp), cols = glp_get_num_cols(lp);
  std::vector<int> row_stat(static_cast<size_t>(rows) + 1), col_stat(static_cast<size_t>(cols) + 1);
  for (int r = 1; r <= rows; ++r) row_stat[static_cast<size_t>(r)] = glp_get_row_stat(lp, r);
  for (int j = 1; j <= cols; ++j) col_stat[static_cast<size_t>(j)] = glp_get_col_stat(lp, j);
  // The body's balance is no longer asked for, and its contacts can push no more.
  for (int k = 0; k < 6; ++k) glp_set_row_bnds(lp, 6 * body + k + 1, GLP_FR, 0.0, 0.0);
  std::vector<int> cut;
  for (size_t c = 0; c < contacts_.size(); ++c)
    if (contacts_[c].body == body || contacts_[c].other == body)
      for (int k = 0; k < sides_; ++k) cut.push_back(static_cast<int>(c) * sides_ + k + 1);
  for (int j : cut) glp_set_col_bnds(lp, j, GLP_FX, 0.0, 0.0);
  if (!warm) glp_std_basis(lp);
  const double load = optimise();
  // Back to the whole problem and its optimal basis, from which the next body starts.
  for (int k = 0; k < 6; ++k) {
    const double w = weights_[static_cast<size_t>(6 * body + k)];
    glp_set_row_bnds(lp, 6 * body + k + 1, GLP_FX, w, w);
  }
  for (int j : cut) glp_set_col_bnds(lp, j, GLP_LO, 0.0, 0.0);
  for (int r = 1; r <= rows; ++r) glp_set_row_stat(lp, r, row_stat[static_cast<size_t>(r)]);
  for (int j = 1; j <= cols; ++j) glp_set_col_stat(lp, j, col_stat[static_cast<size_t>(j)]);
  return load;
}

UnheldLoad unheld_load(const std::vector<StaticBody>& bodies,
                       const std::vector<PointContact>& contacts, int cone_sides) {
  return UnheldLoadProblem(bodies, contacts, cone_sides).solve();
}

}  // namespace adom
