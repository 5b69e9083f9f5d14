// SPDX-License-Identifier: Apache-2.0
#pragma once
// Compliant contact between boxes, the ground and fixed walls: per contact point a Hunt-Crossley
// normal force k d (1 + c d') and Coulomb friction from an anchored tangential spring (true
// stiction), falling back to regularised Coulomb where a point has no anchor yet. See
// docs/physics.md.

#include <Eigen/Core>
#include <unordered_map>
#include <vector>

#include "adom/scene.h"
#include "physics/body_state.h"

namespace adom::physics {

struct ContactLaw {
  double stiffness;             // N/m per contact point
  double dissipation;           // s/m, Hunt-Crossley c
  double friction;              // Coulomb coefficient
  double slip_speed;            // m/s, friction damping mu f_n / slip_speed (regularised Coulomb)
  double tangential_stiffness;  // N/m per point of the stiction spring; 0: no anchors (creeps)
};

class ContactForces final : public ForceField {
 public:
  /// `half_sizes[i]` is body i's half edge lengths (m); `planes` are the fixed supports,
  /// the ground among them.
  ContactForces(std::vector<Eigen::Vector3d> half_sizes, std::vector<Plane> planes, ContactLaw law);

  void compute(const std::vector<BodyState>& states,
               std::vector<BodyWrench>& wrenches) const override;

  /// After an integration step: anchors where a point has none, keeps the matched ones, drops
  /// the rest, and drags a spring stretched past the Coulomb limit back onto it (slip).
  void commit(const std::vector<BodyState>& states) override;

  /// Energy stored in the contact springs (normal k d^2 / 2 and anchored tangential), J.
  double elastic_energy(const std::vector<BodyState>& states) const;

 private:
  double friction_of(int other) const;  // other: a body index, or -1 - k for plane k
  template <class Visit>
  void for_each_point(const std::vector<BodyState>& states, Visit&& visit) const;

  /// A stiction spring's two ends: material points of body a (its frame) and of b (its frame,
  /// or the world for a plane), made where they coincided.
  struct Anchor {
    Eigen::Vector3d on_a, on_b;
  };
  long pair_key(int a, int b) const;
  /// The anchor of pair (a, b) nearest `point` within the match radius, or null.
  const Anchor* anchor_near(long key, const Eigen::Vector3d& point,
                            const std::vector<BodyState>& states, int a) const;

  std::unordered_map<long, std::vector<Anchor>> anchors_;
  std::vector<Eigen::Vector3d> half_sizes_;
  std::vector<Plane> planes_;
  ContactLaw law_;
};

}  // namespace adom::physics
