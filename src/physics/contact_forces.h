#pragma once
// Compliant contact between boxes, the ground and fixed walls: per contact point a Hunt-Crossley
// normal force k d (1 + c d') and regularised Coulomb friction. See docs/physics.md.

#include <Eigen/Core>
#include <vector>

#include "adom/scene.h"
#include "physics/body_state.h"

namespace adom::physics {

struct ContactLaw {
  double stiffness;    // N/m per contact point
  double dissipation;  // s/m, Hunt-Crossley c
  double friction;     // Coulomb coefficient
  double slip_speed;   // m/s, below it friction grows linearly with slip
};

class ContactForces final : public ForceField {
 public:
  /// `half_sizes[i]` is body i's half edge lengths (m); `planes` are the fixed supports,
  /// the ground among them.
  ContactForces(std::vector<Eigen::Vector3d> half_sizes, std::vector<Plane> planes, ContactLaw law);

  void compute(const std::vector<BodyState>& states,
               std::vector<BodyWrench>& wrenches) const override;

  /// For each body, whether friction within `cone_scale` times its Coulomb cones at the body's
  /// contact points could balance gravity and the (elastic) normal contact forces on it, up to
  /// `slack` times its weight (and weight times half-diagonal for torques): resting boxes are
  /// frozen mid micro-oscillation, 10-20% off equilibrium. One-sided: the friction tried is the
  /// normal-force-weighted least-norm one, so "false" can be conservative.
  std::vector<char> held(const std::vector<BodyState>& states, const std::vector<double>& masses,
                         double cone_scale, double slack) const;

  /// Energy stored in the contact springs, sum of k d^2 / 2 over contact points, J.
  double elastic_energy(const std::vector<BodyState>& states) const;

 private:
  double friction_of(int other) const;  // other: a body index, or -1 - k for plane k
  template <class Visit>
  void for_each_point(const std::vector<BodyState>& states, Visit&& visit) const;

  std::vector<Eigen::Vector3d> half_sizes_;
  std::vector<Plane> planes_;
  ContactLaw law_;
};

}  // namespace adom::physics
