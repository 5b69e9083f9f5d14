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
  return {};
}

struct Simulation::Impl {
  Scene scene;  // initial boxes: ids, sizes, densities
  PhysicsParams params;
  std::shared_ptr<physics::ContactForces> forces;
  std::unique_ptr<physics::RigidSystem> system;  // null for an empty scene
  double empty_time = 0.0;
  std::vector<char> asleep;
  std::vector<double> calm_for;                 // s each body has been calm
  std::vector<physics::BodyWrench> reference;   // non-friction contact wrench when it fell asleep

  void update_sleep(double dt);
  bool disturbed(size_t i, const physics::BodyWrench& now) const {
    return disturbed_from(reference[i], i, now);
  }
  bool disturbed_from(const physics::BodyWrench& ref, size_t i, const physics::BodyWrench& now) const;
};

namespace {

using Vec3Map = Eigen::Map<const Eigen::Vector3d>;

std::vector<physics::BodyWrench> normal_wrenches(const physics::ContactForces& forces,
                                                 const std::vector<BodyState>& states) {
  std::vector<physics::BodyWrench> total, normal;
  forces.compute(states, total, normal);
  return normal;
}

}  // namespace

bool Simulation::Impl::disturbed_from(const physics::BodyWrench& ref, size_t i,
                                      const physics::BodyWrench& now) const {
  const Box& b = scene.boxes[i];
  const double weight = b.mass() * kGravity;
  const double df = (Vec3Map(now.f) - Vec3Map(ref.f)).norm();
  const double dt = (Vec3Map(now.t) - Vec3Map(ref.t)).norm();
  return df > params.wake_fraction * weight ||
         dt > params.wake_fraction * weight * b.half_size().norm();
}

// Wakes sleeping bodies whose contact forces changed and puts calm ones to sleep.
void Simulation::Impl::update_sleep(double dt) {
  const std::vector<BodyState> states = system->states();
  const std::vector<physics::BodyWrench> now = normal_wrenches(*forces, states);
  std::vector<char> next = asleep;
  for (size_t i = 0; i < states.size(); ++i) {
    if (asleep[i]) {
      if (disturbed(i, now[i])) next[i] = 0, calm_for[i] = 0.0;
      continue;
    }
    const bool calm = Vec3Map(states[i].v).norm() < params.rest_speed &&
                      Vec3Map(states[i].w).norm() < params.rest_spin;
    calm_for[i] = calm ? calm_for[i] + dt : 0.0;
    if (calm_for[i] >= params.rest_hold - 1e-12) next[i] = 1, reference[i] = now[i];
  }
  asleep = next;
  system->set_asleep(asleep);
}

Simulation::Simulation(const Scene& scene, const PhysicsParams& params, const Scene* rested_from)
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
  }
  const physics::ContactLaw law{params.stiffness, params.dissipation, scene.friction, params.slip_speed};
  m.forces = std::make_shared<physics::ContactForces>(std::move(halves), scene.supports(), law);
  m.system = std::make_unique<physics::RigidSystem>(
      bodies, m.forces, physics::IntegratorSettings{params.integrator, params.accuracy, params.fixed_step});
  m.asleep.assign(scene.boxes.size(), 0);
  m.calm_for.assign(scene.boxes.size(), 0.0);
  m.reference.assign(scene.boxes.size(), physics::BodyWrench{{0, 0, 0}, {0, 0, 0}});
  if (!params.sleep || !rested_from) return;

  // The wrenches each box felt in the rested pile are its references; start all asleep and let
  // the first check wake the boxes that lost (or gained) a contact.
  std::vector<Eigen::Vector3d> all_halves;
  std::vector<BodyState> all_states;
  for (const Box& b : rested_from->boxes) {
    all_halves.push_back(b.half_size());
    all_states.push_back(state_of(b));
  }
  const physics::ContactForces before(std::move(all_halves), rested_from->supports(), law);
  const std::vector<physics::BodyWrench> felt = normal_wrenches(before, all_states);
  for (size_t i = 0; i < scene.boxes.size(); ++i) {
    for (size_t j = 0; j < rested_from->boxes.size(); ++j) {
      if (rested_from->boxes[j].id != scene.boxes[i].id) continue;
      m.reference[i] = felt[j];
      // Only a box whose contact pressure alone held up its weight was at rest for sure; one
      // leaning on friction, or a scene that merely touches, starts awake.
      const physics::BodyWrench weight{{0, 0, scene.boxes[i].mass() * kGravity}, {0, 0, 0}};
      m.asleep[i] = !m.disturbed_from(weight, i, felt[j]);
    }
  }
  m.system->set_asleep(m.asleep);
  m.update_sleep(0.0);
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

double Simulation::max_speed() const {
  double v = 0.0;
  if (impl_->system)
    for (const BodyState& s : impl_->system->states())
      v = std::max(v, Eigen::Map<const Eigen::Vector3d>(s.v).norm());
  return v;
}

double Simulation::max_spin() const {
  double w = 0.0;
  if (impl_->system)
    for (const BodyState& s : impl_->system->states())
      w = std::max(w, Eigen::Map<const Eigen::Vector3d>(s.w).norm());
  return w;
}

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
                     const Scene* rested_from) {
  Simulation sim(scene, params, rested_from);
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
