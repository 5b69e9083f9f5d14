#include "physics/rigid_system.h"

#include <Simbody.h>

#include <stdexcept>

namespace adom::physics {
namespace {

BodyState read_state(const SimTK::MobilizedBody& mob, const SimTK::State& s) {
  const SimTK::Transform& x = mob.getBodyTransform(s);
  const SimTK::SpatialVec& v = mob.getBodyVelocity(s);
  BodyState out;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) out.R[3 * r + c] = x.R().asMat33()(r, c);
    out.p[r] = x.p()[r];
    out.w[r] = v[0][r];
    out.v[r] = v[1][r];
  }
  return out;
}

// Hands Simbody the wrenches of the ForceField. Bodies' origins are their centroids, so the
// torques apply about the body origin as Simbody expects.
class FieldForce : public SimTK::Force::Custom::Implementation {
 public:
  FieldForce(const std::vector<SimTK::MobilizedBody>& mobs, const std::vector<double>& masses,
             const std::vector<char>& asleep, std::shared_ptr<const ForceField> f, long& evaluations)
      : mobs_(mobs), masses_(masses), asleep_(asleep), field_(std::move(f)), evaluations_(evaluations) {}

  void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>& body_forces,
                 SimTK::Vector_<SimTK::Vec3>&, SimTK::Vector&) const override {
    ++evaluations_;
    states_.resize(mobs_.size());
    for (size_t i = 0; i < mobs_.size(); ++i) states_[i] = read_state(mobs_[i], s);
    field_->compute(states_, wrenches_);
    for (size_t i = 0; i < mobs_.size(); ++i) {
      if (asleep_[i]) {
        body_forces[mobs_[i].getMobilizedBodyIndex()] +=
            SimTK::SpatialVec(SimTK::Vec3(0), SimTK::Vec3(0, 0, masses_[i] * 9.81));
        continue;
      }
      const BodyWrench& w = wrenches_[i];
      body_forces[mobs_[i].getMobilizedBodyIndex()] +=
          SimTK::SpatialVec(SimTK::Vec3(w.t[0], w.t[1], w.t[2]), SimTK::Vec3(w.f[0], w.f[1], w.f[2]));
    }
  }
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }

 private:
  const std::vector<SimTK::MobilizedBody>& mobs_;
  const std::vector<double>& masses_;
  const std::vector<char>& asleep_;
  std::shared_ptr<const ForceField> field_;
  long& evaluations_;
  mutable std::vector<BodyState> states_;
  mutable std::vector<BodyWrench> wrenches_;
};

std::unique_ptr<SimTK::Integrator> make_integrator(const std::string& method,
                                                   const SimTK::System& system) {
  if (method == "rk3") return std::make_unique<SimTK::RungeKutta3Integrator>(system);
  if (method == "rk2") return std::make_unique<SimTK::RungeKutta2Integrator>(system);
  if (method == "semiexplicit2") return std::make_unique<SimTK::SemiExplicitEuler2Integrator>(system);
  if (method == "verlet") return std::make_unique<SimTK::VerletIntegrator>(system);
  return std::make_unique<SimTK::RungeKuttaMersonIntegrator>(system);
}

}  // namespace

struct RigidSystem::Impl {
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter{system};
  SimTK::GeneralForceSubsystem forces{system};
  std::vector<SimTK::MobilizedBody> mobs;
  std::vector<double> masses;
  std::vector<char> asleep;
  std::unique_ptr<SimTK::Integrator> integrator;
  long evaluations = 0;
};

RigidSystem::RigidSystem(const std::vector<RigidBodyInit>& bodies,
                         std::shared_ptr<const ForceField> field,
                         const IntegratorSettings& settings)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  SimTK::Force::UniformGravity(m.forces, m.matter, SimTK::Vec3(0, 0, -9.81));
  m.mobs.reserve(bodies.size());
  m.asleep.assign(bodies.size(), 0);
  for (const RigidBodyInit& b : bodies) {
    m.masses.push_back(b.mass);
    const SimTK::Body::Rigid body(SimTK::MassProperties(
        b.mass, SimTK::Vec3(0), SimTK::Inertia(b.inertia[0], b.inertia[1], b.inertia[2])));
    m.mobs.push_back(SimTK::MobilizedBody::Free(m.matter.Ground(), SimTK::Transform(), body,
                                                SimTK::Transform()));
  }
  SimTK::Force::Custom(m.forces, new FieldForce(m.mobs, m.masses, m.asleep, std::move(field), m.evaluations));
  m.system.realizeTopology();

  SimTK::State state = m.system.getDefaultState();
  for (size_t i = 0; i < bodies.size(); ++i) {
    const BodyState& s = bodies[i].state;
    const SimTK::Mat33 r(s.R[0], s.R[1], s.R[2], s.R[3], s.R[4], s.R[5], s.R[6], s.R[7], s.R[8]);
    const SimTK::Rotation rot(r);  // re-orthonormalises what floating point left
    m.mobs[i].setQToFitTransform(state, SimTK::Transform(rot, SimTK::Vec3(s.p[0], s.p[1], s.p[2])));
    m.mobs[i].setUToFitVelocity(state, SimTK::SpatialVec(SimTK::Vec3(s.w[0], s.w[1], s.w[2]),
                                                         SimTK::Vec3(s.v[0], s.v[1], s.v[2])));
  }
  m.integrator = make_integrator(settings.method, m.system);
  m.integrator->setAccuracy(settings.accuracy);
  if (settings.fixed_step > 0) m.integrator->setFixedStepSize(settings.fixed_step);
  m.integrator->initialize(state);
}

RigidSystem::~RigidSystem() = default;

void RigidSystem::advance_to(double time) {
  SimTK::Integrator& integ = *impl_->integrator;
  try {
    while (integ.getTime() < time) {
      const auto status = integ.stepTo(time);
      if (status == SimTK::Integrator::EndOfSimulation) break;
    }
  } catch (const std::exception& e) {
    // Simbody's exception types stay inside this translation unit.
    throw std::runtime_error(std::string("the physics integration failed: ") + e.what());
  }
}

void RigidSystem::set_asleep(const std::vector<char>& asleep) {
  Impl& m = *impl_;
  if (asleep == m.asleep) return;
  SimTK::State& s = m.integrator->updAdvancedState();
  for (size_t i = 0; i < m.mobs.size(); ++i) {
    if (asleep[i] == m.asleep[i]) continue;
    // A sleeping body is still, so both directions set u = 0; setting it also invalidates the
    // cached forces, which now follow the new mask.
    m.mobs[i].setUToFitVelocity(s, SimTK::SpatialVec(SimTK::Vec3(0), SimTK::Vec3(0)));
  }
  m.asleep = asleep;
  m.integrator->reinitialize(SimTK::Stage::Velocity, false);
}

double RigidSystem::time() const { return impl_->integrator->getTime(); }

std::vector<BodyState> RigidSystem::states() const {
  const SimTK::State& s = impl_->integrator->getState();
  impl_->system.realize(s, SimTK::Stage::Velocity);
  std::vector<BodyState> out;
  out.reserve(impl_->mobs.size());
  for (const auto& mob : impl_->mobs) out.push_back(read_state(mob, s));
  return out;
}

long RigidSystem::force_evaluations() const { return impl_->evaluations; }

bool RigidSystem::knows_method(const std::string& method) {
  return method == "rkmerson" || method == "rk3" || method == "rk2" ||
         method == "semiexplicit2" || method == "verlet";
}

}  // namespace adom::physics
