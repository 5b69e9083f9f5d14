// SPDX-License-Identifier: Apache-2.0
// The "ode" engine: ODE 0.16 (Debian libode-dev, double precision), the engine under the
// paper's Gazebo. Native box-box (dBoxBox) and box-plane contact; Coulomb friction as ODE models
// it, a pyramid bounded by mu times the normal impulse (dContactApprox1) and solved at the
// velocity level, so a box inside the cone has no slip at all (true stiction); contacts are soft
// through ODE's own ERP/CFM. Either the exact world step (a Dantzig LCP) or quickstep
// (projected Gauss-Seidel). docs/physics.md compares it with the other two engines.

#include <ode/ode.h>
#include <spdlog/spdlog.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdarg>
#include <cstdint>
#include <cstdio>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include "adom/physics.h"
#include "physics/ode_random.h"

namespace adom {
namespace {

std::string formatted(const char* fmt, va_list ap) {
  char buf[512];
  std::vsnprintf(buf, sizeof buf, fmt, ap);
  return buf;
}

// ODE reports through process-wide handlers whose defaults print and abort: its messages go to
// the debug log and its errors become exceptions, like MuJoCo's.
void init_ode() {
  static std::once_flag once;
  std::call_once(once, [] {
    dInitODE2(0);  // flags 0: a thread's collision data is freed when the thread ends
    dSetMessageHandler(
        [](int, const char* fmt, va_list ap) { spdlog::debug("ode: {}", formatted(fmt, ap)); });
    dMessageFunction* const fail = [](int, const char* fmt, va_list ap) {
      throw std::runtime_error("ode: " + formatted(fmt, ap));
    };
    dSetErrorHandler(fail);
    dSetDebugHandler(fail);
  });
  // The colliders' working memory is per thread; this is a no-op once a thread has it.
  if (!dAllocateODEDataForThread(dAllocateMaskAll))
    throw std::runtime_error("ode: could not allocate the collision data of this thread");
}

// Quickstep reorders its constraints with ODE's random generator: each simulation keeps its own
// state of it, so results do not depend on what other threads simulate. The generator is per
// thread (physics/ode_random.h); should a program reach ODE's process-wide one instead,
// quicksteps take turns under this lock. The world step draws nothing.
std::mutex& quickstep_mutex() {
  static std::mutex m;
  return m;
}

// The world step's LCP takes memory with the square of its constraint rows (3 per contact
// point, one island for a pile): refuse a step that would need more than this.
constexpr double kMaxLcpBytes = 1024.0 * (1 << 20);

enum Stepper { kWorldStep = 0, kQuickStep = 1 };
constexpr int kMaxContactsPerPair = 8;  // the most dBoxBox returns

class OdeSimulation final : public Simulation {
 public:
  OdeSimulation(const Scene& scene, const ParamValues& c)
      : scene_(scene),
        planes_(scene.supports()),
        h_(c.at("timestep")),
        stepper_(static_cast<Stepper>(c.at("stepper"))),
        erp_(c.at("erp")),
        cfm_(c.at("cfm")),
        contacts_per_pair_(static_cast<int>(c.at("contacts_per_pair"))) {
    init_ode();
    world_ = dWorldCreate();
    // Without its own threading implementation a world steps on one that ODE shares between
    // worlds, which fails when two threads step at once.
    threading_ = dThreadingAllocateSelfThreadedImplementation();
    dWorldSetStepThreadingImplementation(world_, dThreadingImplementationGetFunctions(threading_),
                                         threading_);
    dWorldSetGravity(world_, 0, 0, -kGravity);
    dWorldSetQuickStepNumIterations(world_, static_cast<int>(c.at("iterations")));
    dWorldSetContactSurfaceLayer(world_, c.at("surface_layer"));
    dWorldSetContactMaxCorrectingVel(world_, c.at("max_correcting_vel"));
    dWorldSetAutoDisableFlag(world_, 0);   // settle decides rest, never the engine
    space_ = dSimpleSpaceCreate(nullptr);  // pairs in insertion order: deterministic
    contacts_ = dJointGroupCreate(0);
    for (size_t i = 0; i < planes_.size(); ++i) {
      const Plane& p = planes_[i];
      dGeomID g = dCreatePlane(space_, p.normal.x(), p.normal.y(), p.normal.z(), p.offset);
      dGeomSetData(g, const_cast<Plane*>(&planes_[i]));
    }
    for (const Box& b : scene.boxes) {
      if (scene.is_held(b.id)) {  // a geom without a body: fixed in the world, like the ground
        dGeomID g = dCreateBox(space_, b.size.x(), b.size.y(), b.size.z());
        dGeomSetPosition(g, b.position.x(), b.position.y(), b.position.z());
        const Eigen::Quaterniond q = b.orientation.normalized();
        const dQuaternion dq = {q.w(), q.x(), q.y(), q.z()};
        dGeomSetQuaternion(g, dq);
        bodies_.push_back(nullptr);
        continue;
      }
      dBodyID body = dBodyCreate(world_);
      dMass m;
      dMassSetBoxTotal(&m, b.mass(), b.size.x(), b.size.y(), b.size.z());
      dBodySetMass(body, &m);
      dBodySetPosition(body, b.position.x(), b.position.y(), b.position.z());
      const Eigen::Quaterniond q = b.orientation.normalized();
      const dQuaternion dq = {q.w(), q.x(), q.y(), q.z()};
      dBodySetQuaternion(body, dq);
      dGeomID g = dCreateBox(space_, b.size.x(), b.size.y(), b.size.z());
      dGeomSetBody(g, body);
      bodies_.push_back(body);
    }
  }
  ~OdeSimulation() override {
    dJointGroupDestroy(contacts_);
    dSpaceDestroy(space_);  // destroys its geoms
    dWorldDestroy(world_);  // and its bodies
    dThreadingFreeImplementation(threading_);
  }
  OdeSimulation(const OdeSimulation&) = delete;
  OdeSimulation& operator=(const OdeSimulation&) = delete;

  void advance(double dt) override {
    init_ode();  // this thread may not be the one that started the simulation
    if (!(dt > 0.0)) return;
    const double end = time_ + dt;
    // At least one step: an interval under half a step would otherwise never advance, and a
    // loop that waits for the time to pass would never end.
    do {
      step();
      if (poll_stop()) return;
    } while (time_ < end - 0.5 * h_);
  }

  double time() const override { return time_; }

  Scene scene() const override {
    Scene out = scene_;
    for (size_t i = 0; i < bodies_.size(); ++i) {
      if (!bodies_[i]) continue;  // held: where the scene has it
      const dReal* p = dBodyGetPosition(bodies_[i]);
      const dReal* q = dBodyGetQuaternion(bodies_[i]);
      out.boxes[i].position = Eigen::Vector3d(p[0], p[1], p[2]);
      out.boxes[i].orientation = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized();
    }
    return out;
  }

  double max_speed() const override { return fastest(dBodyGetLinearVel); }
  double max_spin() const override { return fastest(dBodyGetAngularVel); }

  // Constraint contacts store no energy: kinetic plus gravitational.
  double energy() const override {
    double e = 0.0;
    for (size_t i = 0; i < bodies_.size(); ++i) {
      const Box& b = scene_.boxes[i];
      if (!bodies_[i]) {
        e += b.mass() * kGravity * b.position.z();
        continue;
      }
      const Eigen::Vector3d v = vec(dBodyGetLinearVel(bodies_[i]));
      const Eigen::Vector3d w = vec(dBodyGetAngularVel(bodies_[i]));
      const dReal* r = dBodyGetRotation(bodies_[i]);  // 3x4, row-major
      Eigen::Matrix3d rot;
      for (int row = 0; row < 3; ++row)
        for (int col = 0; col < 3; ++col) rot(row, col) = r[4 * row + col];
      const Eigen::Vector3d s2 = b.size.cwiseProduct(b.size);
      const Eigen::Vector3d inertia =
          b.mass() / 12.0 * Eigen::Vector3d(s2.y() + s2.z(), s2.x() + s2.z(), s2.x() + s2.y());
      const Eigen::Vector3d w_body = rot.transpose() * w;
      e += 0.5 * b.mass() * v.squaredNorm() + 0.5 * w_body.dot(inertia.cwiseProduct(w_body)) +
           b.mass() * kGravity * dBodyGetPosition(bodies_[i])[2];
    }
    return e;
  }

  long work() const override { return steps_; }

 private:
  static Eigen::Vector3d vec(const dReal* v) { return {v[0], v[1], v[2]}; }

  double fastest(const dReal* (*get)(dBodyID)) const {
    double m = 0.0;
    for (dBodyID b : bodies_)
      if (b) m = std::max(m, vec(get(b)).norm());
    return m;
  }

  void step() {
    contact_points_ = 0;
    dSpaceCollide(space_, this, &OdeSimulation::near_callback);
    const double rows = 3.0 * contact_points_;
    if (stepper_ == kWorldStep && 8.0 * rows * rows > kMaxLcpBytes)
      throw std::runtime_error("ode: the world step would need " +
                               std::to_string(static_cast<long>(8.0 * rows * rows / (1 << 20))) +
                               " MiB for " + std::to_string(contact_points_) +
                               " contact points (at most 1024 MiB): use stepper=1 (quickstep)");
    int ok = 0;
    if (stepper_ == kQuickStep && ode_random::per_thread()) {
      std::uint32_t& state = ode_random::thread_state();
      state = rand_state_;
      ok = dWorldQuickStep(world_, h_);
      rand_state_ = state;
    } else if (stepper_ == kQuickStep) {
      std::lock_guard lock(quickstep_mutex());
      dRandSetSeed(rand_state_);
      ok = dWorldQuickStep(world_, h_);
      rand_state_ = static_cast<std::uint32_t>(dRandGetSeed());
    } else {
      ok = dWorldStep(world_, h_);
    }
    dJointGroupEmpty(contacts_);
    if (!ok) throw std::runtime_error("ode: out of memory for a step");
    time_ += h_;
    ++steps_;
    for (dBodyID b : bodies_)
      if (b && (!std::isfinite(dBodyGetPosition(b)[2]) || !std::isfinite(dBodyGetLinearVel(b)[2])))
        throw SimulationDiverged(
            "ode: the simulation diverged (non-finite state); try a smaller timestep");
  }

  static void near_callback(void* data, dGeomID a, dGeomID b) {
    static_cast<OdeSimulation*>(data)->collide(a, b);
  }

  void collide(dGeomID a, dGeomID b) {
    dBodyID ba = dGeomGetBody(a), bb = dGeomGetBody(b);
    if (!ba && !bb) return;  // two fixed supports (planes, held boxes)
    // A fixed support's own friction, when it has one, is the pair's (as in the other engines);
    // a held box's geom has no plane and the scene's friction.
    double mu = scene_.friction;
    for (dGeomID g : {a, b})
      if (const auto* plane = static_cast<const Plane*>(dGeomGetData(g)); !dGeomGetBody(g) && plane)
        mu = plane->friction.value_or(mu);
    dContact found[kMaxContactsPerPair];
    const int n = dCollide(a, b, contacts_per_pair_, &found[0].geom, sizeof(dContact));
    for (int i = 0; i < n; ++i) {
      dContact& c = found[i];
      c.surface.mode = dContactApprox1 | dContactSoftERP | dContactSoftCFM;
      c.surface.mu = mu;
      c.surface.soft_erp = erp_;
      c.surface.soft_cfm = cfm_;
      dJointAttach(dJointCreateContact(world_, contacts_, &c), ba, bb);
    }
    contact_points_ += n;
  }

  Scene scene_;
  std::vector<Plane> planes_;  // the geoms' data points here
  double h_;
  Stepper stepper_;
  double erp_, cfm_;
  int contacts_per_pair_;
  dWorldID world_ = nullptr;
  dThreadingImplementationID threading_ = nullptr;
  dSpaceID space_ = nullptr;
  dJointGroupID contacts_ = nullptr;
  std::vector<dBodyID> bodies_;   // null for a held box
  std::uint32_t rand_state_ = 0;  // ODE's generator as this simulation left it
  int contact_points_ = 0;
  double time_ = 0.0;  // summed steps, not ODE's: the world keeps no clock
  long steps_ = 0;
};

}  // namespace

void register_ode(EngineRegistry& registry) {
  (void)registry.add(
      {"ode",
       "ODE 0.16 (the paper's engine): native box contact, Coulomb friction pyramid with "
       "stiction, soft constraints (ERP/CFM), world step or quickstep (docs/physics.md)",
       {{"timestep", "s", 2e-3, 1e-5, 1e-2},
        {"stepper", "0: world step (Dantzig LCP; see docs/physics.md), 1: quickstep (iterative)", 1,
         0, 1, ParamType::kInteger},
        {"iterations",
         "quickstep's solver iterations (ODE's default 20 and Gazebo's 50 leave piles unbalanced)",
         200, 1, 10000, ParamType::kInteger},
        {"erp", "contact error reduction per step (0: none, 1: all)", 0.2, 0.0, 1.0},
        {"cfm", "contact constraint force mixing (softness; 0: rigid)", 1e-6, 0.0, 1.0},
        {"surface_layer", "m of contact depth left uncorrected (steadies resting contact)", 1e-4,
         0.0, 0.01},
        {"max_correcting_vel", "m/s: the fastest a contact pushes a penetration apart", 1.0, 0.0,
         1000.0},
        {"contacts_per_pair", "contact points kept per touching pair", 8, 1, kMaxContactsPerPair,
         ParamType::kInteger}},
       [](const Scene& scene, const ParamValues& config) -> Result<std::unique_ptr<Simulation>> {
         return std::unique_ptr<Simulation>(std::make_unique<OdeSimulation>(scene, config));
       },
       {}});
}

}  // namespace adom
