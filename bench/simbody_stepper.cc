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
#include <fstream>
#include <iostream>

namespace {

using namespace SimTK;

struct Setup {
  int boxes = 5;
  Vec3 half{0.15, 0.125, 0.1};
  double density = 2300, friction = 0.6, gap = 0.005;
  bool stack = false;
  Vec3 position(int i) const {  // apart on the ground, or stacked with a small offset
    if (stack) return Vec3(0.01 * i, 0.005 * i, half[2] + i * 2 * half[2] + gap * (i + 1));
    return Vec3(0.5 * (i % 5), 0.5 * (i / 5), half[2] + gap);
  }
};

bool write_scene(const Setup& s, const std::string& path) {
  std::ofstream out(path);
  if (!out) return false;
  out << "{\"friction\": " << s.friction << ", \"objects\": [";
  for (int i = 0; i < s.boxes; ++i) {
    const Vec3 p = s.position(i);
    out << (i ? ", " : "") << "{\"id\": " << i + 1 << ", \"density\": " << s.density
        << ", \"size\": {\"x\": " << 2 * s.half[0] << ", \"y\": " << 2 * s.half[1]
        << ", \"z\": " << 2 * s.half[2] << "}, \"pose\": {\"position\": {\"x\": " << p[0]
        << ", \"y\": " << p[1] << ", \"z\": " << p[2]
        << "}, \"orientation\": {\"w\": 1, \"x\": 0, \"y\": 0, \"z\": 0}}}";
  }
  out << "]}\n";
  return static_cast<bool>(out);
}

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
  CLI::App app{"Simbody's SemiExplicitEulerTimeStepper on boxes with point-plane contacts"};
  Setup s;
  double step = 2e-3, seconds = 2.0, tolerance = 1e-3;
  std::string solver = "pgs", scene_out;
  app.add_option("--boxes", s.boxes)->check(CLI::Range(1, 100))->capture_default_str();
  app.add_flag("--stack", s.stack, "one aligned stack instead of boxes apart on the ground");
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
  if (!scene_out.empty() && !write_scene(s, scene_out)) {
    std::fprintf(stderr, "adom_bench_simbody_stepper: could not write %s\n", scene_out.c_str());
    return 2;
  }

  MultibodySystem system;
  SimbodyMatterSubsystem matter(system);
  GeneralForceSubsystem forces(system);
  Force::Gravity(forces, matter, -ZAxis, 9.81);
  const double mass = s.density * 8 * s.half[0] * s.half[1] * s.half[2];
  const Body::Rigid body(MassProperties(mass, Vec3(0), UnitInertia::brick(s.half)));
  std::vector<MobilizedBody::Free> boxes;
  for (int i = 0; i < s.boxes; ++i) boxes.emplace_back(matter.Ground(), body);
  int contacts = 0;
  for (int i = 0; i < s.boxes; ++i)
    for (int c = 0; c < 8; ++c) {
      const Vec3 corner((c & 1 ? 1 : -1) * s.half[0], (c & 2 ? 1 : -1) * s.half[1],
                        (c & 4 ? 1 : -1) * s.half[2]);
      const bool on_box = s.stack && i > 0;
      MobilizedBody& below =
          on_box ? static_cast<MobilizedBody&>(boxes[i - 1]) : matter.updGround();
      matter.adoptUnilateralContact(
          new PointPlaneContact(below, UnitVec3(ZAxis), on_box ? s.half[2] : 0.0, boxes[i], corner,
                                0.0, s.friction, s.friction, 0.0));
      ++contacts;
    }
  State state = system.realizeTopology();
  for (int i = 0; i < s.boxes; ++i) boxes[i].setQToFitTranslation(state, s.position(i));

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
  for (int i = 0; i < s.boxes; ++i) {
    speed = std::max(speed, boxes[i].getBodyOriginVelocity(end).norm());
    const Vec3 rest = s.position(i) - Vec3(0, 0, s.gap * (s.stack ? i + 1 : 1));
    const Vec3 off = boxes[i].getBodyOriginLocation(end) - rest;
    sink = std::max(sink, -off[2]);
    slide = std::max(slide, Vec2(off[0], off[1]).norm());
  }
  std::printf(
      "%d boxes %s, %d point-plane contacts, %s, %g ms steps: %.2f s simulated in %.2f s = %.3f "
      "s per simulated s; at the end the fastest box %.2e m/s, the deepest sunk %.2f mm, the "
      "farthest slid %.2f mm\n",
      s.boxes, s.stack ? "stacked" : "apart", contacts, solver.c_str(), 1e3 * step, seconds, wall,
      wall / seconds, speed, 1e3 * sink, 1e3 * slide);
}
