// SPDX-License-Identifier: Apache-2.0
// The "simbody" engine: boxes as Simbody free bodies (rigid_system.cc) under the compliant
// contact of contact_forces.cc. docs/physics.md gives the model and its measured accuracy.

#include <Eigen/Geometry>
#include <algorithm>
#include <cstdio>

#include "adom/physics.h"
#include "physics/contact_forces.h"
#include "physics/rigid_system.h"

namespace adom {
namespace {

using physics::BodyState;
using Vec3Map = Eigen::Map<const Eigen::Vector3d>;
using Mat3Map = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>;

physics::RigidBodyInit body_of(const Box& b) {
  const double m = b.mass();
  const Eigen::Vector3d s2 = b.size.cwiseProduct(b.size);
  physics::RigidBodyInit init{
      m,
      {m * (s2.y() + s2.z()) / 12.0, m * (s2.x() + s2.z()) / 12.0, m * (s2.x() + s2.y()) / 12.0},
      BodyState{}};
  const Eigen::Matrix3d r = b.rotation();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) init.state.R[3 * i + j] = r(i, j);
    init.state.p[i] = b.position[i];
  }
  return init;
}

class SimbodySimulation final : public Simulation {
 public:
  SimbodySimulation(const Scene& scene, const ParamValues& c) : scene_(scene) {
    if (scene.boxes.empty()) return;
    std::vector<Eigen::Vector3d> halves;
    for (const Box& b : scene.boxes) {
      halves.push_back(b.half_size());
      bodies_.push_back(body_of(b));
      bodies_.back().welded = scene.is_held(b.id);
    }
    const physics::ContactLaw law{c.at("stiffness"), c.at("dissipation"), scene.friction,
                                  c.at("slip_speed"), c.at("tangential_stiffness")};
    forces_ = std::make_shared<physics::ContactForces>(std::move(halves), scene.supports(), law);
    system_ = std::make_unique<physics::RigidSystem>(
        bodies_, forces_,
        physics::IntegratorSettings{static_cast<int>(c.at("integrator")), c.at("accuracy"),
                                    c.at("fixed_step"), c.at("max_step")});
  }

  void advance(double dt) override {
    if (!system_) {
      empty_time_ += dt;
      return;
    }
    try {
      system_->advance_to(system_->time() + dt, [this] { return poll_stop(); });
    } catch (const std::runtime_error& e) {  // the integrator gave up: the state is not finite
      throw SimulationDiverged(std::string("simbody: ") + e.what() +
                               "; try a smaller fixed_step or accuracy, or a softer stiffness");
    }
  }
  double time() const override { return system_ ? system_->time() : empty_time_; }

  Scene scene() const override {
    Scene out = scene_;
    if (!system_) return out;
    const std::vector<BodyState> states = system_->states();
    for (size_t i = 0; i < states.size(); ++i) {
      out.boxes[i].position = Vec3Map(states[i].p);
      out.boxes[i].orientation =
          Eigen::Quaterniond(Eigen::Matrix3d(Mat3Map(states[i].R))).normalized();
    }
    return out;
  }

  double max_speed() const override { return fastest(&BodyState::v); }
  double max_spin() const override { return fastest(&BodyState::w); }

  double energy() const override {
    if (!system_) return 0.0;
    const std::vector<BodyState> states = system_->states();
    double e = forces_->elastic_energy(states);
    for (size_t i = 0; i < states.size(); ++i) {
      const physics::RigidBodyInit& body = bodies_[i];
      const Eigen::Vector3d w_body = Mat3Map(states[i].R).transpose() * Vec3Map(states[i].w);
      const Eigen::Vector3d inertia(body.inertia[0], body.inertia[1], body.inertia[2]);
      e += 0.5 * body.mass * Vec3Map(states[i].v).squaredNorm();
      e += 0.5 * w_body.dot(inertia.cwiseProduct(w_body));
      e += body.mass * kGravity * states[i].p[2];
    }
    return e;
  }

  long work() const override { return system_ ? system_->force_evaluations() : 0; }

 private:
  // The largest |v| (m/s) or |w| (rad/s) over all bodies.
  double fastest(double (BodyState::*field)[3]) const {
    double m = 0.0;
    if (system_)
      for (const BodyState& s : system_->states()) m = std::max(m, Vec3Map(s.*field).norm());
    return m;
  }

  Scene scene_;  // initial boxes: ids, sizes, densities
  std::vector<physics::RigidBodyInit> bodies_;
  std::shared_ptr<physics::ContactForces> forces_;
  std::unique_ptr<physics::RigidSystem> system_;  // null for an empty scene
  double empty_time_ = 0.0;
};

// A fixed step below a microsecond is hundreds of times finer than the error-controlled steps
// (~0.3 ms at rest) and, far enough below, does not move the clock at all.
constexpr double kMinFixedStep = 1e-6;  // s

std::string invalid_config(const ParamValues& config) {
  const double step = config.at("fixed_step");
  if (step != 0.0 && step < kMinFixedStep) {
    char given[32];
    std::snprintf(given, sizeof given, "%g", step);
    return "fixed_step is 0 (error control) or at least 1e-06 s, not " + std::string(given);
  }
  return {};
}

}  // namespace

void register_simbody(EngineRegistry& registry) {
  (void)registry.add(
      {"simbody",
       "Simbody 3.7 free bodies, FCL box-box contact, Hunt-Crossley normal force and Coulomb "
       "friction "
       "with anchored stiction springs (docs/physics.md)",
       {{"stiffness", "normal contact stiffness, N/m per point", 1e7, 1e3, 1e10},
        {"dissipation", "Hunt-Crossley dissipation c, s/m: f_n = k d (1 + c d')", 10.0, 0.0, 100.0},
        {"tangential_stiffness",
         "stiction spring, N/m per point (0: regularised Coulomb only, which creeps)", 1e7, 0.0,
         1e10},
        {"slip_speed", "friction damping mu f_n / slip_speed, m/s (the regularised Coulomb law)",
         1e-2, 1e-6, 1.0},
        // Below 1e-6 the error control only chases the penalty contacts' stiffness: hours of
        // steps for nothing the 1 mm rest bound can see.
        {"accuracy", "integrator relative accuracy", 1e-3, 1e-6, 0.1},
        {"integrator",
         "0: Runge-Kutta-Merson, 1: Runge-Kutta 3, 2: semi-explicit Euler 2 (faster through "
         "impacts, but its free fall is cm off: docs/physics.md)",
         0, 0, 2, ParamType::kInteger},
        {"fixed_step", "s; 0: error control, else steps of exactly this size (at least 1e-6 s)",
         0.0, 0.0, 0.01},
        {"max_step", "s; 0: as error control likes, else the longest step it may take", 0.0, 0.0,
         0.1}},
       [](const Scene& scene, const ParamValues& config) -> Result<std::unique_ptr<Simulation>> {
         if (auto why = invalid_config(config); !why.empty()) return Error{why};
         return std::unique_ptr<Simulation>(std::make_unique<SimbodySimulation>(scene, config));
       },
       invalid_config});
}

}  // namespace adom
