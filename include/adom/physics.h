#pragma once
// The physics model: boxes as Simbody free bodies under gravity, with compliant box-box,
// box-ground and box-wall contact. docs/physics.md gives the model and its measured accuracy.

#include <functional>
#include <memory>
#include <string>

#include "adom/result.h"
#include "adom/scene.h"

namespace adom {

struct PhysicsParams {
  double stiffness = 1e7;      // N/m per contact point
  double dissipation = 1.0;    // s/m, Hunt-Crossley: normal force k d (1 + c d')
  double slip_speed = 1e-2;    // m/s, friction regularisation (Simbody HuntCrossleyForce default)
  std::string integrator = "rkmerson";
  double accuracy = 1e-3;      // integrator's relative accuracy
  double fixed_step = 0.0;     // s; > 0 replaces error control by steps of exactly this size
  double rest_speed = 0.01;    // m/s, every box slower than this ...
  double rest_spin = 0.05;     // rad/s, ... and turning slower than this ...
  double rest_hold = 0.2;      // s, ... for this long counts as rest
  double max_time = 20.0;      // s of simulated time before settle gives up
  double check_interval = 0.01;  // s between rest checks, sleep decisions and callbacks
  /// Bodies calm for rest_hold that their contacts hold up (Coulomb friction can balance their
  /// weight and normal forces to within support_slack of their weight) fall asleep: held still,
  /// see docs/physics.md. They wake when that no longer holds (with 25% hysteresis).
  bool sleep = true;
  double support_slack = 0.3;

  /// Why these parameters cannot be used, or an empty string.
  std::string invalid_reason() const;
};

/// A running simulation of a scene. Not thread-safe; make one per thread.
class Simulation {
 public:
  /// The scene must be valid (scene_io validates files); params must be valid. With
  /// `start_asleep`, every box that its contacts hold up starts asleep (a pile known to be at
  /// rest, after a removal: only what lost its support moves).
  Simulation(const Scene& scene, const PhysicsParams& params, bool start_asleep = false);
  ~Simulation();
  Simulation(Simulation&&) noexcept;
  Simulation& operator=(Simulation&&) noexcept;

  void advance(double dt);  // s
  double time() const;      // s since start
  Scene scene() const;      // the boxes where they are now
  double max_speed() const; // m/s, fastest box centroid
  double max_spin() const;  // rad/s
  /// Kinetic + gravitational + contact-spring energy, J.
  double energy() const;
  long force_evaluations() const;
  int awake_count() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

struct SettleOutcome {
  Scene scene;       // where the boxes ended
  bool rest = false; // true when the rest criterion held, false when max_time ran out
  bool stopped = false;  // true when the callback asked to stop early
  double time = 0.0; // simulated s
  long force_evaluations = 0;
};

/// Called every check_interval; returning false stops the settle early.
using SettleMonitor = std::function<bool(const Simulation&)>;

/// Integrates until every box is at rest (params' criterion) or max_time passes.
SettleOutcome settle(const Scene& scene, const PhysicsParams& params,
                     const SettleMonitor& monitor = {}, bool start_asleep = false);

}  // namespace adom
