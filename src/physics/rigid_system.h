// SPDX-License-Identifier: Apache-2.0
#pragma once
// Free rigid bodies under gravity and a ForceField, integrated by Simbody. Eigen-free on
// purpose: see body_state.h.

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "physics/body_state.h"

namespace adom::physics {

struct IntegratorSettings {
  int method;         // 0 Runge-Kutta-Merson, 1 Runge-Kutta 3, 2 semi-explicit Euler 2
  double accuracy;    // Simbody's relative accuracy
  double fixed_step;  // s; > 0 turns error control off and steps by exactly this
  double max_step;    // s; > 0 caps the steps error control takes
};

class RigidSystem {
 public:
  /// The field's commit() is called after every accepted integration step.
  RigidSystem(const std::vector<RigidBodyInit>& bodies, std::shared_ptr<ForceField> forces,
              const IntegratorSettings& integrator);
  ~RigidSystem();
  RigidSystem(const RigidSystem&) = delete;
  RigidSystem& operator=(const RigidSystem&) = delete;

  /// Integrates to `time` (s), or until `stopped` (polled after every step) returns true. Throws
  /// std::runtime_error when the integrator gives up (a state no longer finite).
  void advance_to(double time, const std::function<bool()>& stopped);
  double time() const;  // s
  std::vector<BodyState> states() const;
  long force_evaluations() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace adom::physics
