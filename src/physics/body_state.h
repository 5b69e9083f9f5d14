// SPDX-License-Identifier: Apache-2.0
#pragma once
// Plain arrays shared by the Simbody translation unit and the Eigen/FCL one. Debian's Simbody
// and Eigen clash when both are visible in one translation unit (operator!=), so the two sides
// of the physics meet only through these types.

#include <vector>

namespace adom::physics {

/// Kinematic state of one free body, world frame: R row-major (box -> world), p the centroid
/// (m), v its velocity (m/s), w the angular velocity (rad/s).
struct BodyState {
  double R[9];
  double p[3];
  double v[3];
  double w[3];
};

/// Force (N) at the centroid and torque (N m) about it, world frame.
struct BodyWrench {
  double f[3];
  double t[3];
};

/// Computes the non-gravity forces on all bodies from their states. A field with memory (friction
/// anchors) updates it in commit(), called with the state after each accepted integration step,
/// never inside one, so compute() stays a function of the state during a step.
class ForceField {
 public:
  virtual ~ForceField() = default;
  virtual void compute(const std::vector<BodyState>& states,
                       std::vector<BodyWrench>& wrenches) const = 0;
  virtual void commit(const std::vector<BodyState>& states) { (void)states; }
};

struct RigidBodyInit {
  double mass;        // kg
  double inertia[3];  // principal moments about the centroid, box frame, kg m^2
  BodyState state;
  bool welded = false;  // held where `state` puts it: welded to the ground, velocities ignored
};

}  // namespace adom::physics
