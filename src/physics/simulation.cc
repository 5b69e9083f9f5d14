#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "adom/physics.h"
#include "physics/contact_forces.h"
#include "physics/rigid_system.h"

namespace adom {
namespace {

using physics::BodyState;

BodyState state_of(const Box& b) {
  BodyState s{};
  const Eigen::Matrix3d r = b.rotation();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) s.R[3 * i + j] = r(i, j);
    s.p[i] = b.position[i];
  }
  return s;
}

physics::RigidBodyInit body_of(const Box& b) {
  const double m = b.mass();
  const Eigen::Vector3d s2 = b.size.cwiseProduct(b.size);
  return {m, {m * (s2.y() + s2.z()) / 12.0, m * (s2.x() + s2.z()) / 12.0,
              m * (s2.x() + s2.y()) / 12.0}, state_of(b)};
}

}  // namespace

std::string PhysicsParams::invalid_reason() const {
  auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!positive(stiffness)) return "stiffness must be a positive number of N/m";
  if (!std::isfinite(dissipation) || dissipation < 0.0) return "dissipation must be >= 0 s/m";
  if (!positive(slip_speed)) return "slip_speed must be a positive number of m/s";
  if (!physics::RigidSystem::knows_method(integrator))
    return "integrator must be one of rkmerson, rk3, rk2, semiexplicit2, verlet";
  if (!positive(accuracy) || accuracy >= 1.0) return "accuracy must be in (0, 1)";
  if (!std::isfinite(fixed_step) || fixed_step < 0.0 || fixed_step > 0.01)
    return "fixed_step must be in [0, 0.01] s (0: adaptive)";
  if (!positive(rest_speed) || !positive(rest_spin)) return "rest thresholds must be positive";
  if (!std::isfinite(rest_hold) || rest_hold < 0.0) return "rest_hold must be >= 0 s";
  if (!positive(max_time) || max_time > 3600.0) return "max_time must be in (0, 3600] s";
  if (!positive(check_interval)) return "check_interval must be positive";
  if (!positive(support_slack) || support_slack > 1.0) return "support_slack must be in (0, 1]";
  return {};
}

struct Simulation::Impl {
  Scene scene;  // initial boxes: ids, sizes, densities
  PhysicsParams params;
  std::shared_ptr<physics::ContactForces> forces;
  std::unique_ptr<physics::RigidSystem> system;  // null for an empty scene
  double empty_time = 0.0;
  std::vector<double> masses;
  std::vector<char> asleep;
  std::vector<double> calm_for;  // s each body has been calm

  void update_sleep(double dt);
};

namespace {
using Vec3Map = Eigen::Map<const Eigen::Vector3d>;
}  // namespace

// Wakes sleeping bodies that friction can no longer hold and puts calm, held ones to sleep. The
// wake test is looser than the sleep test so that a body does not flicker.
void Simulation::Impl::update_sleep(double dt) {
  const std::vector<BodyState> states = system->states();
  std::vector<char> calm_enough(states.size(), 0);
  bool any_asleep = false, any_ready = false;
  for (size_t i = 0; i < states.size(); ++i) {
    if (asleep[i]) {
      any_asleep = true;
      continue;
    }
    const bool calm = Vec3Map(states[i].v).norm() < params.rest_speed &&
                      Vec3Map(states[i].w).norm() < params.rest_spin;
    calm_for[i] = calm ? calm_for[i] + dt : 0.0;
    calm_enough[i] = calm_for[i] >= params.rest_hold - 1e-12;
    any_ready |= calm_enough[i];
  }
  std::vector<char> next = asleep;
  if (any_asleep) {
    const std::vector<char> held = forces->held(states, masses, 1.25, 1.25 * params.support_slack);
    for (size_t i = 0; i < states.size(); ++i)
      if (asleep[i] && !held[i]) next[i] = 0, calm_for[i] = 0.0;
  }
  if (any_ready) {
    const std::vector<char> held = forces->held(states, masses, 1.0, params.support_slack);
    for (size_t i = 0; i < states.size(); ++i)
      if (calm_enough[i] && held[i]) next[i] = 1;
  }
  asleep = next;
  system->set_asleep(asleep);
}

Simulation::Simulation(const Scene& scene, const PhysicsParams& params, bool start_asleep)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.scene = scene;
  m.params = params;
  if (scene.boxes.empty()) return;
  std::vector<Eigen::Vector3d> halves;
  std::vector<physics::RigidBodyInit> bodies;
  for (const Box& b : scene.boxes) {
    halves.push_back(b.half_size());
    bodies.push_back(body_of(b));
    m.masses.push_back(b.mass());
  }
  const physics::ContactLaw law{params.stiffness, params.dissipation, scene.friction, params.slip_speed};
  m.forces = std::make_shared<physics::ContactForces>(std::move(halves), scene.supports(), law);
  m.system = std::make_unique<physics::RigidSystem>(
      bodies, m.forces, physics::IntegratorSettings{params.integrator, params.accuracy, params.fixed_step});
  m.asleep.assign(scene.boxes.size(), 0);
  m.calm_for.assign(scene.boxes.size(), 0.0);
  if (params.sleep && start_asleep) {
    m.asleep = m.forces->held(m.system->states(), m.masses, 1.0, params.support_slack);
    m.system->set_asleep(m.asleep);
  }
}

Simulation::~Simulation() = default;
Simulation::Simulation(Simulation&&) noexcept = default;
Simulation& Simulation::operator=(Simulation&&) noexcept = default;

void Simulation::advance(double dt) {
  Impl& m = *impl_;
  if (!m.system) {
    m.empty_time += dt;
    return;
  }
  const double end = m.system->time() + dt;
  while (m.system->time() < end - 1e-12) {
    const double h = std::min(m.params.check_interval, end - m.system->time());
    m.system->advance_to(m.system->time() + h);
    if (m.params.sleep) m.update_sleep(h);
  }
}

double Simulation::time() const {
  return impl_->system ? impl_->system->time() : impl_->empty_time;
}

Scene Simulation::scene() const {
  Scene out = impl_->scene;
  if (!impl_->system) return out;
  const std::vector<BodyState> states = impl_->system->states();
  for (size_t i = 0; i < states.size(); ++i) {
    const Eigen::Matrix3d r = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(states[i].R);
    out.boxes[i].position = Eigen::Map<const Eigen::Vector3d>(states[i].p);
    out.boxes[i].orientation = Eigen::Quaterniond(r).normalized();
  }
  return out;
}

int Simulation::awake_count() const {
  return static_cast<int>(std::count(impl_->asleep.begin(), impl_->asleep.end(), 0));
}

namespace {

// The largest |v| (m/s) or |w| (rad/s) over all bodies.
double fastest(const physics::RigidSystem* system, double (BodyState::*field)[3]) {
  double m = 0.0;
  if (system)
    for (const BodyState& s : system->states()) m = std::max(m, Vec3Map(s.*field).norm());
  return m;
}

}  // namespace

double Simulation::max_speed() const { return fastest(impl_->system.get(), &BodyState::v); }
double Simulation::max_spin() const { return fastest(impl_->system.get(), &BodyState::w); }

double Simulation::energy() const {
  if (!impl_->system) return 0.0;
  const std::vector<BodyState> states = impl_->system->states();
  double e = impl_->forces->elastic_energy(states);
  for (size_t i = 0; i < states.size(); ++i) {
    const physics::RigidBodyInit body = body_of(impl_->scene.boxes[i]);
    const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> r(states[i].R);
    const Eigen::Vector3d w_body = r.transpose() * Eigen::Map<const Eigen::Vector3d>(states[i].w);
    const Eigen::Vector3d inertia(body.inertia[0], body.inertia[1], body.inertia[2]);
    e += 0.5 * body.mass * Eigen::Map<const Eigen::Vector3d>(states[i].v).squaredNorm();
    e += 0.5 * w_body.dot(inertia.cwiseProduct(w_body));
    e += body.mass * kGravity * states[i].p[2];
  }
  return e;
}

long Simulation::force_evaluations() const {
  return impl_->system ? impl_->system->force_evaluations() : 0;
}

SettleOutcome settle(const Scene& scene, const PhysicsParams& params, const SettleMonitor& monitor,
                     bool start_asleep) {
  Simulation sim(scene, params, start_asleep);
  SettleOutcome out;
  double calm_since = 0.0;
  while (sim.time() < params.max_time - 1e-12) {
    sim.advance(params.check_interval);
    if (monitor && !monitor(sim)) {
      out.stopped = true;
      break;
    }
    const bool calm = sim.max_speed() < params.rest_speed && sim.max_spin() < params.rest_spin;
    if (!calm) calm_since = sim.time();
    if (calm && sim.time() - calm_since >= params.rest_hold - 1e-12) {
      out.rest = true;
      break;
    }
  }
  out.scene = sim.scene();
  out.time = sim.time();
  out.force_evaluations = sim.force_evaluations();
  return out;
}

}  // namespace adom
