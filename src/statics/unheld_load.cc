// SPDX-License-Identifier: Apache-2.0
// The load a set of contacts cannot hold, as a linear program:
//   minimise sum (s+ + s-)  subject to  A lambda + s+ - s- = g,  lambda, s+, s- >= 0,
// where lambda are the forces along the friction pyramids' edges, A maps them to every body's
// force and torque (scaled to force), and g is each body's weight. GLPK's simplex solves it.
#include <glpk.h>

#include <cmath>
#include <mutex>

#include "adom/contacts.h"
#include "adom/statics.h"
#include "statics/pyramid.h"

namespace adom {
namespace {

// GLPK keeps its environment in thread-local storage only when built for it; one problem at a
// time is cheap (a 25-box problem solves in about a millisecond) and safe either way.
std::mutex glpk_mutex;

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

UnheldLoad unheld_load(const std::vector<StaticBody>& bodies,
                       const std::vector<PointContact>& contacts, int cone_sides) {
  UnheldLoad out;
  out.normal.assign(contacts.size(), 0.0);
  const int nb = static_cast<int>(bodies.size());
  if (nb == 0) return out;
  const int sides = std::max(3, cone_sides);
  std::vector<Column> columns;
  auto add = [](Column& col, int body, const StaticBody& b, const Eigen::Vector3d& p,
                const Eigen::Vector3d& f) {
    const Eigen::Vector3d t = (p - b.centroid).cross(f) / b.scale;
    for (int k = 0; k < 3; ++k) {
      col.rows.push_back(6 * body + k + 1), col.values.push_back(f[k]);
      col.rows.push_back(6 * body + 3 + k + 1), col.values.push_back(t[k]);
    }
  };
  for (const PointContact& c : contacts)
    for (const Eigen::Vector3d& f : statics::pyramid_edges(c, sides)) {
      Column col;
      add(col, c.body, bodies[static_cast<size_t>(c.body)], c.point, f);
      if (c.other >= 0) add(col, c.other, bodies[static_cast<size_t>(c.other)], c.point, -f);
      columns.push_back(std::move(col));
    }
  const int rows = 6 * nb, forces = static_cast<int>(columns.size());
  std::lock_guard<std::mutex> lock(glpk_mutex);
  glp_prob* lp = glp_create_prob();
  glp_set_obj_dir(lp, GLP_MIN);
  glp_add_rows(lp, rows);
  for (int i = 0; i < nb; ++i)
    for (int k = 0; k < 6; ++k) {
      const double weight = k == 2 ? bodies[static_cast<size_t>(i)].mass * kGravity : 0.0;
      glp_set_row_bnds(lp, 6 * i + k + 1, GLP_FX, weight, weight);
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
  glp_smcp parm;
  glp_init_smcp(&parm);
  parm.msg_lev = GLP_MSG_OFF;
  parm.presolve = GLP_OFF;
  if (glp_simplex(lp, &parm) == 0 && glp_get_status(lp) == GLP_OPT) {
    out.load = std::max(0.0, glp_get_obj_val(lp));
    for (size_t c = 0; c < contacts.size(); ++c)
      for (int k = 0; k < sides; ++k)
        out.normal[c] += glp_get_col_prim(lp, static_cast<int>(c) * sides + k + 1);
  } else {
    // The slacks make every problem feasible and bounded; failing to solve is numerical.
    double weight = 0.0;
    for (const StaticBody& b : bodies) weight += b.mass * kGravity;
    out.load = weight;
  }
  glp_delete_prob(lp);
  return out;
}

}  // namespace adom
