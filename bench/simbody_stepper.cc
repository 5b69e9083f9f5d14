// SPDX-License-Identifier: Apache-2.0
// The candidate issue 19 names for simbody: Simbody's velocity-level SemiExplicitEulerTimeStepper
// with unilateral point-plane contacts instead of penalty forces. This times it on boxes whose
// contacts need nothing but Simbody 3.7's PointPlaneContact (each box's corners against the ground,
// or against the top face of the box below in an aligned stack), the cheapest case such a model
// would have: a pile would add box-box point-face and edge-edge contacts. --scene-out writes the
// same boxes as a scene file, so `adom settle --engine E` times the engines on them
// (docs/physics.md, "Where simbody's time goes"). Compiled as C++17 like rigid_system.cc.

#include <Simbody.h>
#include <fcntl.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <iostream>

#include "adom/scene_io.h"

namespace {

// The boxes as an adom scene (0.30 x 0.25 x 0.20 m, the default density and friction), each
// dropped `gap` onto its support: apart on the ground, or an aligned stack with a small offset.
adom::Scene boxes_scene(int count, bool stack, double gap) {
  adom::Scene scene;
  for (int i = 0; i < count; ++i) {
    adom::Box box;
    box.id = i + 1;
    box.size = Eigen::Vector3d(0.3, 0.25, 0.2);
    const double h = box.size.z();
    box.position = stack ? Eigen::Vector3d(0.01 * i, 0.005 * i, h / 2 + i * h + gap * (i + 1))
                         : Eigen::Vector3d(0.5 * (i % 5), 0.5 * (i / 5), h / 2 + gap);
    scene.boxes.push_back(box);
  }
  return scene;
}

SimTK::Vec3 simtk(const Eigen::Vector3d& v) { return SimTK::Vec3(v.x(), v.y(), v.z()); }

// Debian's Simbody 3.7 stepper prints its contact sets on every step, through both std::cout and
// C stdio: standard output is sent to /dev/null while it steps. The printing is part of the cost.
class Silence {
 public:
  Silence() : saved_(dup(1)) {
    std::cout.flush();
    std::fflush(stdout);
    if (const int null = open("/dev/null", O_WRONLY); null >= 0) {
      dup2(null, 1);
      close(null);
    }
  }
  ~Silence() {
    std::cout.flush();
    std::fflush(stdout);
    dup2(saved_, 1);
    close(saved_);
  }

 private:
  int saved_;
};

}  // namespace

int main(int argc, char** argv) {
  using namespace SimTK;
  CLI::App app{"Simbody's SemiExplicitEulerTimeStepper on boxes with point-plane contacts"};
  int count = 5;
  bool stack = false;
  double step = 2e-3, seconds = 2.0, tolerance = 1e-3;
  std::string solver = "pgs", scene_out;
  app.add_option("--boxes", count)->check(CLI::Range(1, 100))->capture_default_str();
  app.add_flag("--stack", stack, "one aligned stack instead of boxes apart on the ground");
  app.add_option("--step", step, "fixed step, s")
      ->check(CLI::Range(1e-5, 1e-2))
      ->capture_default_str();
  app.add_option("--seconds", seconds, "simulated time")
      ->check(CLI::Range(0.01, 60.0))
      ->capture_default_str();
  app.add_option("--solver", solver, "impulse solver")
      ->check(CLI::IsMember({"pgs", "plus"}))
      ->capture_default_str();
  app.add_option("--tolerance", tolerance,
                 "constraint tolerance: a gap under it counts as contact (Simbody's default 1e-3)")
      ->check(CLI::Range(1e-9, 1e-1))
      ->capture_default_str();
  app.add_option("--scene-out", scene_out, "write the boxes as an adom scene file");
  CLI11_PARSE(app, argc, argv);
  const double gap = 0.005;
  const adom::Scene scene = boxes_scene(count, stack, gap);
  if (!scene_out.empty()) {
    if (auto written = adom::write_text_file(scene_out, adom::scene_to_json(scene)); !written) {
      std::fprintf(stderr, "adom_bench_simbody_stepper: %s\n", written.error().c_str());
      return 2;
    }
  }

  MultibodySystem system;
  SimbodyMatterSubsystem matter(system);
  GeneralForceSubsystem forces(system);
  Force::Gravity(forces, matter, -ZAxis, adom::kGravity);
  std::vector<MobilizedBody::Free> bodies;
  for (const adom::Box& box : scene.boxes) {
    const Vec3 half = simtk(box.half_size());
    bodies.emplace_back(matter.Ground(),
                        Body::Rigid(MassProperties(box.mass(), Vec3(0), UnitInertia::brick(half))));
  }
  int contacts = 0;
  for (int i = 0; i < count; ++i)
    for (int c = 0; c < 8; ++c) {
      const Vec3 half = simtk(scene.boxes[i].half_size());
      const Vec3 corner((c & 1 ? 1 : -1) * half[0], (c & 2 ? 1 : -1) * half[1],
                        (c & 4 ? 1 : -1) * half[2]);
      const bool on_box = stack && i > 0;
      MobilizedBody& below =
          on_box ? static_cast<MobilizedBody&>(bodies[i - 1]) : matter.updGround();
      const double top = on_box ? scene.boxes[i - 1].half_size().z() : 0.0;
      matter.adoptUnilateralContact(new PointPlaneContact(below, UnitVec3(ZAxis), top, bodies[i],
                                                          corner, 0.0, scene.friction,
                                                          scene.friction, 0.0));
      ++contacts;
    }
  State state = system.realizeTopology();
  for (int i = 0; i < count; ++i)
    bodies[i].setQToFitTranslation(state, simtk(scene.boxes[i].position));

  SemiExplicitEulerTimeStepper stepper(system);
  stepper.setImpulseSolverType(solver == "plus" ? SemiExplicitEulerTimeStepper::PLUS
                                                : SemiExplicitEulerTimeStepper::PGS);
  stepper.setConstraintTolerance(tolerance);
  stepper.setRestitutionModel(SemiExplicitEulerTimeStepper::NoRestitution);
  const auto start = std::chrono::steady_clock::now();
  {
    const Silence quiet;
    stepper.initialize(state);
    for (long k = 1; k * step <= seconds + 0.5 * step; ++k) stepper.stepTo(k * step);
  }
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  const State& end = stepper.getState();
  system.realize(end, Stage::Velocity);
  // Against where each box would rest: how far it sank (below, +) and slid (horizontally).
  double speed = 0.0, sink = -1e9, slide = 0.0;
  for (int i = 0; i < count; ++i) {
    speed = std::max(speed, bodies[i].getBodyOriginVelocity(end).norm());
    const Vec3 rest = simtk(scene.boxes[i].position) - Vec3(0, 0, gap * (stack ? i + 1 : 1));
    const Vec3 off = bodies[i].getBodyOriginLocation(end) - rest;
    sink = std::max(sink, -off[2]);
    slide = std::max(slide, Vec2(off[0], off[1]).norm());
  }
  std::printf(
      "%d boxes %s, %d point-plane contacts, %s, %g ms steps: %.2f s simulated in %.2f s = %.3f "
      "s per simulated s; at the end the fastest box %.2e m/s, the deepest sunk %.2f mm, the "
      "farthest slid %.2f mm\n",
      count, stack ? "stacked" : "apart", contacts, solver.c_str(), 1e3 * step, seconds, wall,
      wall / seconds, speed, 1e3 * sink, 1e3 * slide);
}
