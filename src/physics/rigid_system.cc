// SPDX-License-Identifier: Apache-2.0
#include "physics/rigid_system.h"

#include <Simbody.h>

#include <algorithm>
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

SimTK::Transform transform_of(const BodyState& s) {
  const SimTK::Mat33 r(s.R[0], s.R[1], s.R[2], s.R[3], s.R[4], s.R[5], s.R[6], s.R[7], s.R[8]);
  const SimTK::Rotation rot(r);  // re-orthonormalises what floating point left
  return SimTK::Transform(rot, SimTK::Vec3(s.p[0], s.p[1], s.p[2]));
}

// Hands Simbody the wrenches of the ForceField. Bodies' origins are their centroids, so the
// torques apply about the body origin as Simbody expects.
class FieldForce : public SimTK::Force::Custom::Implementation {
 public:
  FieldForce(const std::vector<SimTK::MobilizedBody>& mobs, std::shared_ptr<const ForceField> f,
             long& evaluations)
      : mobs_(mobs), field_(std::move(f)), evaluations_(evaluations) {}

  void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>& body_forces,
                 SimTK::Vector_<SimTK::Vec3>&, SimTK::Vector&) const override {
    ++evaluations_;
    states_.resize(mobs_.size());
    for (size_t i = 0; i < mobs_.size(); ++i) states_[i] = read_state(mobs_[i], s);
    field_->compute(states_, wrenches_);
    for (size_t i = 0; i < mobs_.size(); ++i) {
      const BodyWrench& w = wrenches_[i];
      body_forces[mobs_[i].getMobilizedBodyIndex()] += SimTK::SpatialVec(
          SimTK::Vec3(w.t[0], w.t[1], w.t[2]), SimTK::Vec3(w.f[0], w.f[1], w.f[2]));
    }
  }
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }

 private:
  const std::vector<SimTK::MobilizedBody>& mobs_;
  std::shared_ptr<const ForceField> field_;
  long& evaluations_;
  mutable std::vector<BodyState> states_;
  mutable std::vector<BodyWrench> wrenches_;
};

std::unique_ptr<SimTK::Integrator> make_integrator(int method, const SimTK::System& system) {
  switch (method) {
    case 1:
      return std::make_unique<SimTK::RungeKutta3Integrator>(system);
    case 2:
      return std::make_unique<SimTK::SemiExplicitEuler2Integrator>(system);
    default:
      return std::make_unique<SimTK::RungeKuttaMersonIntegrator>(system);
  }
}

}  // namespace

struct RigidSystem::Impl {
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter{system};
  SimTK::GeneralForceSubsystem forces{system};
  std::vector<SimTK::MobilizedBody> mobs;
  std::shared_ptr<ForceField> field;
  std::vector<BodyState> committed;  // reused every step: commit() is on the hot path
  std::unique_ptr<SimTK::Integrator> integrator;
  long evaluations = 0;
};

RigidSystem::RigidSystem(const std::vector<RigidBodyInit>& bodies,
                         std::shared_ptr<ForceField> field, const IntegratorSettings& settings)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  SimTK::Force::UniformGravity(m.forces, m.matter, SimTK::Vec3(0, 0, -9.81));
  m.mobs.reserve(bodies.size());
  m.field = field;
  for (const RigidBodyInit& b : bodies) {
    const SimTK::Body::Rigid body(SimTK::MassProperties(
        b.mass, SimTK::Vec3(0), SimTK::Inertia(b.inertia[0], b.inertia[1], b.inertia[2])));
    if (b.welded)  // the weld's inboard frame is the pose: it has no coordinates to set
      m.mobs.push_back(SimTK::MobilizedBody::Weld(m.matter.Ground(), transform_of(b.state), body,
                                                  SimTK::Transform()));
    else
      m.mobs.push_back(SimTK::MobilizedBody::Free(m.matter.Ground(), SimTK::Transform(), body,
                                                  SimTK::Transform()));
  }
  SimTK::Force::Custom(m.forces, new FieldForce(m.mobs, std::move(field), m.evaluations));
  m.system.realizeTopology();

  SimTK::State state = m.system.getDefaultState();
  for (size_t i = 0; i < bodies.size(); ++i) {
    if (bodies[i].welded) continue;
    const BodyState& s = bodies[i].state;
    m.mobs[i].setQToFitTransform(state, transform_of(s));
    m.mobs[i].setUToFitVelocity(state, SimTK::SpatialVec(SimTK::Vec3(s.w[0], s.w[1], s.w[2]),
                                                         SimTK::Vec3(s.v[0], s.v[1], s.v[2])));
  }
  m.integrator = make_integrator(settings.method, m.system);
  // Every accepted step comes back, so the field's memory (friction anchors) follows each one.
  m.integrator->setReturnEveryInternalStep(true);
  m.integrator->setAccuracy(settings.accuracy);
  if (settings.fixed_step > 0) m.integrator->setFixedStepSize(settings.fixed_step);
  if (settings.max_step > 0) m.integrator->setMaximumStepSize(settings.max_step);
  m.integrator->initialize(state);
}

RigidSystem::~RigidSystem() = default;

void RigidSystem::advance_to(double time, const std::function<bool()>& stopped) {
  Impl& m = *impl_;
  SimTK::Integrator& integ = *m.integrator;
  try {
    while (integ.getTime() < time) {
      const auto status = integ.stepTo(time);
      if (status == SimTK::Integrator::EndOfSimulation) break;
      // The advanced state, not an interpolated report: the one the next step starts from.
      const SimTK::State& s = integ.getAdvancedState();
      m.system.realize(s, SimTK::Stage::Velocity);
      m.committed.clear();
      for (const auto& mob : m.mobs) m.committed.push_back(read_state(mob, s));
      m.field->commit(m.committed);
      if (stopped()) break;
    }
  } catch (const std::exception& e) {
    // Simbody's exception types stay inside this translation unit.
    std::string what = e.what();
    std::replace(what.begin(), what.end(), '\n', ' ');
    throw std::runtime_error("the simulation diverged (" + what + ")");
  }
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

}  // namespace adom::physics
