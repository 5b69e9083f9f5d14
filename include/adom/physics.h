// SPDX-License-Identifier: Apache-2.0
#pragma once
// The physics model behind one interface: a PhysicsEngine starts a Simulation of a Scene; settle()
// runs any Simulation until the engine-neutral RestCriteria hold. Engines: "simbody" (the
// default: Simbody free bodies with FCL box contact and anchored-spring stiction), "mujoco"
// (MuJoCo 2.2.2, native box contact, elliptic cones with no-slip) and "ode" (ODE 0.16, the
// paper's engine: dBoxBox contact, friction pyramid, quickstep). docs/physics.md has the models
// and their measured accuracy.

#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "adom/params.h"
#include "adom/registry.h"
#include "adom/result.h"
#include "adom/scene.h"
#include "adom/stop.h"

namespace adom {

/// When a settle counts as at rest, and when it gives up. The same for every engine.
struct RestCriteria {
  double rest_speed = 0.01;  // m/s: every box slower than this ...
  double rest_spin = 0.05;   // rad/s: ... and turning slower than this ...
  double rest_hold = 0.2;    // s: ... for this long ...
  double rest_drift = 2e-4;  // m: ... and no box moved more than this in that time (creep fails)
  double max_time = 20.0;    // s of simulated time before settle gives up
  double check_interval = 0.01;  // s between rest checks and monitor calls
  /// The independent check (certify_rest): a fresh simulation of the settled scene runs at
  /// least this long and must move no box more than certify_drift.
  double certify_time = 1.0;    // s
  double certify_drift = 1e-3;  // m

  std::string invalid_reason() const;
};

/// The RestCriteria as parameters (name, meaning, default, range).
std::vector<ParamSpec> rest_criteria_params();

/// Which engine simulates, the rest criteria, and the engine's own parameters (its ParamSpecs;
/// a missing one takes its default).
struct PhysicsParams {
  std::string engine = "simbody";
  RestCriteria rest;
  ParamValues config;

  /// Why these parameters cannot be used (unknown engine, unknown key, value out of range), or "".
  std::string invalid_reason() const;
};

/// Sets `key` (a RestCriteria field or a key of the engine's config) to `value`; "engine" is not
/// a key. Unknown engine keys are caught later by invalid_reason(), once the engine is known.
Result<bool> set_physics_param(PhysicsParams& params, const std::string& key, double value);

/// Every parameter with the value in force, defaults filled in: rest criteria first, then the
/// engine's config in its declared order. What experiment manifests record. params must be valid.
std::vector<std::pair<std::string, double>> physics_param_list(const PhysicsParams& params);

/// What a Simulation throws when its state stops being finite or its integrator gives up: the
/// physics parameters are too coarse or too stiff for the scene. The request's fault, not adom's:
/// the server answers INVALID_ARGUMENT, the CLI exits 2, each with this sentence.
class SimulationDiverged : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A running simulation of a scene. Not thread-safe; make one per thread.
class Simulation {
 public:
  virtual ~Simulation() = default;
  /// Advances by dt s (a fixed-step engine: the whole steps nearest dt, at least one when dt > 0),
  /// or less once the stop condition fired (see stop_when).
  virtual void advance(double dt) = 0;   // s
  virtual double time() const = 0;       // s since start
  virtual Scene scene() const = 0;       // the boxes where they are now
  virtual double max_speed() const = 0;  // m/s, fastest box centroid
  virtual double max_spin() const = 0;   // rad/s
  /// Kinetic + gravitational energy plus whatever the engine's contacts store, J.
  virtual double energy() const = 0;
  /// The engine's unit of work (force evaluations, time steps): for benchmarks.
  virtual long work() const = 0;

  /// From now on advance() polls `stop` after every unit of engine work (a step, a force
  /// evaluation) and returns early, short of its time, once it fires; stopped() then stays true.
  /// Polling by work, not simulated time, is what makes a step that does not advance the clock
  /// stoppable too.
  void stop_when(StopCondition stop) { stop_ = std::move(stop); }
  bool stopped() const { return stopped_; }

 protected:
  /// For engines, after each unit of work: true once the stop condition fired.
  bool poll_stop() {
    if (!stopped_ && stop_.can_stop()) stopped_ = stop_.should_stop();
    return stopped_;
  }

 private:
  StopCondition stop_;
  bool stopped_ = false;
};

/// A registered engine: its name, what it is, its parameters, and how it starts a simulation of
/// a valid scene with complete, range-checked parameters. Fails (no throw) on what it cannot model.
struct PhysicsEngine {
  std::string name;
  std::string description;
  std::vector<ParamSpec> params;
  std::function<Result<std::unique_ptr<Simulation>>(const Scene&, const ParamValues&)> start;
  /// Why a complete, in-range configuration still cannot be used (a rule across keys, or a
  /// value inside a range with a hole), or "". Optional.
  std::function<std::string(const ParamValues&)> invalid_reason;
};

using EngineRegistry = Registry<PhysicsEngine>;

/// The built-in engines, simbody first (the default).
const EngineRegistry& engine_registry();

/// Starts the engine of `params` (valid) on `scene` (valid). Fails with kInvalidArgument when
/// the engine cannot model the scene with these parameters (e.g. the memory they would take).
Result<std::unique_ptr<Simulation>> start_simulation(const Scene& scene,
                                                     const PhysicsParams& params);

struct SettleOutcome {
  Scene scene;             // where the boxes ended
  bool rest = false;       // true when the rest criteria held, false when max_time ran out
  bool stopped = false;    // true when the monitor or the stop condition ended it early
  double time = 0.0;       // simulated s
  double max_speed = 0.0;  // m/s, fastest box at the end
  long work = 0;           // the engine's work units
  double seconds = 0.0;    // wall time it took
  /// Of the above, until the last calm window opened: the boxes moving. What follows is the
  /// rest criterion's hold (rest_hold). All of it when no rest was reached.
  double moving_time = 0.0;
  long moving_work = 0;
  double moving_seconds = 0.0;
};

/// Called every check_interval; returning false stops the settle early.
using SettleMonitor = std::function<bool(const Simulation&)>;

/// Integrates until every box is at rest (params.rest) or max_time passes, or `stop` fires
/// (polled by the engine after each unit of its work). Throws std::runtime_error when the engine
/// cannot start or integrate the scene.
SettleOutcome settle(const Scene& scene, const PhysicsParams& params,
                     const SettleMonitor& monitor = {}, const StopCondition& stop = {});

/// The largest centroid displacement between two scenes with the same boxes, m, and whose.
struct Drift {
  double distance = 0.0;  // m
  int id = 0;             // the box that moved most (0 for no boxes)
};
Drift max_drift(const Scene& before, const Scene& after);

struct RestCertificate {
  bool at_rest = false;  // no box moved more than certify_drift, nor rest_drift at the end
  Drift drift;           // the largest displacement seen
  Drift second_half;     // the largest displacement over the second half of `time`
  double time = 0.0;     // simulated s checked
  bool stopped = false;  // the monitor or the stop condition ended it early (not at rest then)
  long work = 0;         // the engine's work units
  double seconds = 0.0;  // wall time it took
};

/// The independent rest check: a new simulation of `scene` (nothing carried over from the one
/// that settled it, every box free) runs for certify_time; the scene is at rest when no box ever
/// moved more than certify_drift from where the scene has it, nor more than rest_drift in the
/// last rest_hold (a topple that has only begun).
/// A stopped certificate is not at rest.
RestCertificate certify_rest(const Scene& scene, const PhysicsParams& params,
                             const SettleMonitor& monitor = {}, const StopCondition& stop = {});

/// One simulation of a job that settles and certifies (generate, settle, remove), for the phase
/// report: where the simulated time, the engine's work and the wall time went.
struct PhysicsPhase {
  std::string name;      // "drop" (inside the walls), "settle", "handoff", "certify", "resettle"
  double time = 0.0;     // simulated s
  long work = 0;         // the engine's work units
  double seconds = 0.0;  // wall time
  std::string engine;    // the engine that ran it (generations name it; "": the job's engine)
};
PhysicsPhase phase(std::string name, const SettleOutcome& outcome);
/// A settle in two phases: "collapse" (the boxes moving) and "settle" (the rest criterion's hold).
std::vector<PhysicsPhase> collapse_and_hold(const SettleOutcome& outcome);
PhysicsPhase phase(std::string name, const RestCertificate& certificate);
/// The simulated seconds of a job's phases, one after the other.
double simulated_time(const std::vector<PhysicsPhase>& phases);

}  // namespace adom
