// SPDX-License-Identifier: Apache-2.0
#pragma once
// An independent check of "at rest": can contact forces that push (never pull) and stay inside
// Coulomb's cone hold every box of the scene still against gravity? No simulation is involved:
// contacts come from the geometry and the forces from a non-negative least-squares problem, so
// the check shares nothing with the engines that settle the pile.

#include <Eigen/Core>
#include <vector>

#include "adom/scene.h"

namespace adom {

struct StaticsOptions {
  double contact_tolerance = 2e-3;  // m: bodies this close may push on each other
  int cone_sides = 8;  // the friction cone is replaced by the pyramid inscribed in it (stricter)
  /// The pyramid circumscribed about the cone instead (more lenient than Coulomb): a box
  /// unbalanced then cannot be held by any force Coulomb allows. For claims that a scene is not
  /// at rest; the inscribed pyramid is for claims that it is.
  bool outside_cone = false;
};

struct StaticEquilibrium {
  /// The largest unbalanced force and torque over the boxes, each as a fraction of the box's
  /// weight (torque: of its weight times its half diagonal). ~1e-9 when balanced.
  double force_residual = 0.0;
  double torque_residual = 0.0;
  int worst = 0;  // the id of the box least in balance (0 for no boxes)
  /// Both residuals below `tolerance`.
  bool balanced(double tolerance = 1e-3) const {
    return force_residual <= tolerance && torque_residual <= tolerance;
  }
};

StaticEquilibrium static_equilibrium(const Scene& scene, const StaticsOptions& options = {});

/// A rigid body of a statics problem.
struct StaticBody {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();  // m
  double mass = 0.0;                                   // kg
  double scale = 1.0;  // m: torques count as forces at this lever arm (a box's half diagonal)
};

/// A point where body `body` is pushed along `push` (unit) within friction `friction`, by body
/// `other` (which is pushed back) or, for other = -1, by something fixed.
struct PointContact {
  int body = 0;
  int other = -1;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  Eigen::Vector3d push = Eigen::Vector3d::UnitZ();
  double friction = 0.0;
};

struct UnheldLoad {
  double load = 0.0;           // N: sum over bodies of |unbalanced force| + |torque| / scale
  std::vector<double> normal;  // N, per contact: the push of the minimising forces
  std::vector<double> body;    // N, per body: its share of `load` at those forces
};

/// The load that contact forces (pushes inside friction pyramids of `cone_sides` sides,
/// inscribed in Coulomb's cone) cannot hold against gravity: the least L1 norm of every body's
/// unbalanced force and torque. 0 when the bodies can stand. A linear program (GLPK).
UnheldLoad unheld_load(const std::vector<StaticBody>& bodies,
                       const std::vector<PointContact>& contacts, int cone_sides = 8);

/// One unheld-load problem, solved whole and then with one body taken out at a time (its
/// balance no longer asked for, its contacts gone). Each `without` starts from the whole
/// problem's optimal basis (a warm start; `warm = false` starts from scratch): the optimum is the
/// same, the pivots far fewer. solve() must come first for the warm start to help.
class UnheldLoadProblem {
 public:
  UnheldLoadProblem(const std::vector<StaticBody>& bodies,
                    const std::vector<PointContact>& contacts, int cone_sides = 8);
  ~UnheldLoadProblem();
  UnheldLoadProblem(const UnheldLoadProblem&) = delete;
  UnheldLoadProblem& operator=(const UnheldLoadProblem&) = delete;

  UnheldLoad solve();
  /// The load the other bodies' contacts cannot hold without body `body` (an index).
  double without(int body, bool warm = true);

 private:
  double optimise();
  int bodies_, sides_;
  std::vector<PointContact> contacts_;
  std::vector<double> weights_;  // each row's right-hand side
  void* lp_;                     // glp_prob; GLPK's header stays in the one file that uses it
};

/// A point where a body touches another, for first-order motion: `away` (unit) is the direction
/// the body's point may move without pushing into the other (the contact normal, from the other
/// body towards this one).
struct TwistContact {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  // m, world
  Eigen::Vector3d away = Eigen::Vector3d::UnitZ();
};

/// The fastest a rigid body can lower its centroid at first order without moving into any of
/// its contacts: the largest -v_z over twists (v, the centroid's velocity, and w) with every
/// |v_k| <= 1 m/s and |w_k| <= 1 / scale rad/s, where each contact point's velocity
/// u = v + w x (p - centroid) satisfies, for sticking contacts (`slip` false: friction holds)
/// u = s away with s >= 0 (it may only lift off), for sliding ones (`slip`: frictionless)
/// u . away >= 0. 0 when the contacts hold the body, rotations included. A small linear program
/// (GLPK); docs/selectors.md ("kbar").
double free_descent(const Eigen::Vector3d& centroid, double scale,
                    const std::vector<TwistContact>& contacts, bool slip);

/// The statics problem of a scene at rest: its boxes, and their contacts (each box-box contact
/// once) from find_contacts within `options.contact_tolerance`.
void static_problem(const Scene& scene, const StaticsOptions& options,
                    std::vector<StaticBody>& bodies, std::vector<PointContact>& contacts);

}  // namespace adom
