#pragma once
// Free rigid bodies under gravity and a ForceField, integrated by Simbody. Eigen-free on
// purpose: see body_state.h.

#include <memory>
#include <string>
#include <vector>

#include "physics/body_state.h"

namespace adom::physics {

struct IntegratorSettings {
  std::string method;  // "rkmerson", "rk3", "rk2", "semiexplicit2", "verlet"
  double accuracy;     // Simbody's relative accuracy
  double fixed_step;   // s; > 0 turns error control off and steps by exactly this
};

class RigidSystem {
 public:
  /// `method` must be one of IntegratorSettings' names (validated by the caller).
  RigidSystem(const std::vector<RigidBodyInit>& bodies, std::shared_ptr<const ForceField> forces,
              const IntegratorSettings& integrator);
  ~RigidSystem();
  RigidSystem(const RigidSystem&) = delete;
  RigidSystem& operator=(const RigidSystem&) = delete;

  void advance_to(double time);  // s
  /// Puts bodies to sleep (nonzero entries) or wakes them. A sleeping body is held still: its
  /// velocity is zeroed and gravity and contact forces on it are cancelled, while the bodies
  /// awake still collide with it.
  void set_asleep(const std::vector<char>& asleep);
  double time() const;           // s
  std::vector<BodyState> states() const;
  long force_evaluations() const;

  static bool knows_method(const std::string& method);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace adom::physics
