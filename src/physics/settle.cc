// SPDX-License-Identifier: Apache-2.0
// Engine-neutral physics: parameters, the engine list, settling to rest and certifying it.

#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>
#include <stdexcept>

#include "adom/physics.h"
#include "adom/quote.h"

namespace adom {

void register_simbody(EngineRegistry& registry);
void register_mujoco(EngineRegistry& registry);
void register_ode(EngineRegistry& registry);

const EngineRegistry& engine_registry() {
  // The one list of built-in engines: a new engine is a new file and one line here.
  static const EngineRegistry registry = [] {
    EngineRegistry r;
    register_simbody(r);
    register_mujoco(r);
    register_ode(r);
    return r;
  }();
  return registry;
}

namespace {

// The RestCriteria fields by name, with their ranges: for --physics KEY=VALUE, validation,
// `adom engines` and manifests.
struct RestField {
  const char* name;
  const char* description;
  double RestCriteria::*field;
  double min, max;
};
constexpr double kTiny = 1e-12;
constexpr RestField kRestFields[] = {
    {"rest_speed", "m/s: at rest, every box is slower than this ...", &RestCriteria::rest_speed,
     kTiny, 10.0},
    {"rest_spin", "rad/s: ... turns slower than this ...", &RestCriteria::rest_spin, kTiny, 100.0},
    {"rest_hold", "s: ... for this long ...", &RestCriteria::rest_hold, 0.0, 60.0},
    {"rest_drift", "m: ... and moved no more than this in that time", &RestCriteria::rest_drift,
     kTiny, 1.0},
    {"max_time", "simulated s before a settle gives up", &RestCriteria::max_time, kTiny, 3600.0},
    {"check_interval", "s between rest checks", &RestCriteria::check_interval, 1e-4, 1.0},
    // A certificate longer than a minute of simulated time tells nothing a minute does not, and
    // costs a minute of CPU per removal.
    {"certify_time", "s the independent re-settle of a rest runs", &RestCriteria::certify_time, 0.0,
     60.0},
    {"certify_drift", "m a box may move in that re-settle", &RestCriteria::certify_drift, kTiny,
     1.0},
};

}  // namespace

std::vector<ParamSpec> rest_criteria_params() {
  const RestCriteria defaults;
  std::vector<ParamSpec> out;
  for (const RestField& f : kRestFields)
    out.push_back({f.name, f.description, defaults.*f.field, f.min, f.max});
  return out;
}

std::string RestCriteria::invalid_reason() const {
  for (const RestField& f : kRestFields) {
    const double v = this->*f.field;
    if (!std::isfinite(v) || v < f.min || v > f.max) {
      char range[96];
      std::snprintf(range, sizeof range, " must be in [%g, %g], not %g", f.min, f.max, v);
      return f.name + std::string(range);
    }
  }
  return {};
}

std::string PhysicsParams::invalid_reason() const {
  if (auto e = rest.invalid_reason(); !e.empty()) return e;
  const PhysicsEngine* e = engine_registry().find(engine);
  if (!e)
    return "unknown physics engine " + quoted(engine) + " (known: " + engine_registry().names() +
           ")";
  auto complete = complete_params(e->params, config, "engine " + quoted(engine));
  if (!complete) return complete.error();
  if (e->invalid_reason)
    if (auto why = e->invalid_reason(*complete); !why.empty()) return engine + ": " + why;
  return {};
}

Result<bool> set_physics_param(PhysicsParams& params, const std::string& key, double value) {
  if (key == "engine") return Error{"choose the engine with --engine, not a physics parameter"};
  for (const RestField& f : kRestFields)
    if (key == f.name) {
      params.rest.*f.field = value;
      return true;
    }
  params.config[key] = value;
  return true;
}

std::vector<std::pair<std::string, double>> physics_param_list(const PhysicsParams& params) {
  std::vector<std::pair<std::string, double>> out;
  for (const RestField& f : kRestFields) out.emplace_back(f.name, params.rest.*f.field);
  const PhysicsEngine* e = engine_registry().find(params.engine);
  if (!e) return out;
  for (const ParamSpec& p : e->params) {
    auto it = params.config.find(p.name);
    out.emplace_back(p.name, it == params.config.end() ? p.default_value : it->second);
  }
  return out;
}

Result<std::unique_ptr<Simulation>> start_simulation(const Scene& scene,
                                                     const PhysicsParams& params) {
  const PhysicsEngine* e = engine_registry().find(params.engine);
  if (!e) return Error{"unknown physics engine " + quoted(params.engine)};
  auto config = complete_params(e->params, params.config, "engine " + quoted(params.engine));
  if (!config) return Error{config.error()};
  return e->start(scene, *config);
}

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::unique_ptr<Simulation> start_or_throw(const Scene& scene, const PhysicsParams& params,
                                           const StopCondition& stop) {
  auto sim = start_simulation(scene, params);
  if (!sim) throw std::runtime_error(sim.error());
  (*sim)->stop_when(stop);
  return std::move(*sim);
}

}  // namespace

Drift max_drift(const Scene& before, const Scene& after) {
  Drift d;
  for (size_t i = 0; i < before.boxes.size() && i < after.boxes.size(); ++i) {
    const double moved = (after.boxes[i].position - before.boxes[i].position).norm();
    if (moved > d.distance || d.id == 0) d = {moved, before.boxes[i].id};
  }
  return d;
}

SettleOutcome settle(const Scene& scene, const PhysicsParams& params, const SettleMonitor& monitor,
                     const StopCondition& stop) {
  const auto t0 = std::chrono::steady_clock::now();
  const RestCriteria& c = params.rest;
  const std::unique_ptr<Simulation> sim = start_or_throw(scene, params, stop);
  SettleOutcome out;
  // A hold window opens when every box turns calm; at its end the boxes must also be within
  // rest_drift of where they were when it opened, so a pile creeping below rest_speed is not at
  // rest. A window that crept opens the next one.
  double calm_since = -1.0;
  Scene window_start;
  while (sim->time() < c.max_time - 1e-12) {
    sim->advance(c.check_interval);
    if (sim->stopped() || (monitor && !monitor(*sim))) {
      out.stopped = true;
      break;
    }
    if (sim->max_speed() >= c.rest_speed || sim->max_spin() >= c.rest_spin) {
      calm_since = -1.0;
      continue;
    }
    if (calm_since < 0.0) {
      calm_since = sim->time();
      window_start = sim->scene();
      out.moving_time = sim->time();
      out.moving_work = sim->work();
      out.moving_seconds = seconds_since(t0);
      continue;
    }
    if (sim->time() - calm_since < c.rest_hold - 1e-12) continue;
    Scene now = sim->scene();
    if (max_drift(window_start, now).distance <= c.rest_drift) {
      out.rest = true;
      break;
    }
    calm_since = sim->time();
    window_start = std::move(now);
    out.moving_time = sim->time();
    out.moving_work = sim->work();
    out.moving_seconds = seconds_since(t0);
  }
  out.scene = sim->scene();
  out.time = sim->time();
  out.max_speed = sim->max_speed();
  out.work = sim->work();
  out.seconds = seconds_since(t0);
  if (!out.rest) {
    out.moving_time = out.time;
    out.moving_work = out.work;
    out.moving_seconds = out.seconds;
  }
  return out;
}

RestCertificate certify_rest(const Scene& scene, const PhysicsParams& params,
                             const SettleMonitor& monitor, const StopCondition& stop) {
  const auto t0 = std::chrono::steady_clock::now();
  const RestCriteria& c = params.rest;
  const std::unique_ptr<Simulation> sim = start_or_throw(scene, params, stop);
  RestCertificate cert;
  bool stopped = false;
  std::optional<Scene> late;  // where the boxes were rest_hold before the end
  std::optional<Scene> half;  // where they were half way
  while (sim->time() < c.certify_time - 1e-12 && cert.drift.distance <= c.certify_drift) {
    if (!late && sim->time() >= c.certify_time - c.rest_hold - 1e-12) late = sim->scene();
    if (!half && sim->time() >= c.certify_time / 2 - 1e-12) half = sim->scene();
    sim->advance(c.check_interval);
    const Drift d = max_drift(scene, sim->scene());
    if (d.distance > cert.drift.distance || cert.drift.id == 0) cert.drift = d;
    if (sim->stopped() || (monitor && !monitor(*sim))) {
      stopped = true;
      break;
    }
  }
  cert.time = sim->time();
  if (half) cert.second_half = max_drift(*half, sim->scene());
  cert.stopped = stopped;
  cert.work = sim->work();
  // Still moving at the end is not rest either (a slow topple has only begun): the last rest_hold
  // must pass the rest_drift test. Displacement, not speed: integration buzz of a few mm/s that
  // goes nowhere is not motion.
  cert.at_rest = !stopped && cert.drift.distance <= c.certify_drift &&
                 (!late || max_drift(*late, sim->scene()).distance <= c.rest_drift);
  cert.seconds = seconds_since(t0);
  return cert;
}

PhysicsPhase phase(std::string name, const SettleOutcome& outcome) {
  return {std::move(name), outcome.time, outcome.work, outcome.seconds, {}};
}

std::vector<PhysicsPhase> collapse_and_hold(const SettleOutcome& o) {
  return {
      {"collapse", o.moving_time, o.moving_work, o.moving_seconds, {}},
      {"settle", o.time - o.moving_time, o.work - o.moving_work, o.seconds - o.moving_seconds, {}}};
}

PhysicsPhase phase(std::string name, const RestCertificate& certificate) {
  return {std::move(name), certificate.time, certificate.work, certificate.seconds, {}};
}

double simulated_time(const std::vector<PhysicsPhase>& phases) {
  double t = 0.0;
  for (const PhysicsPhase& p : phases) t += p.time;
  return t;
}

}  // namespace adom
