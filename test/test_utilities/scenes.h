// SPDX-License-Identifier: Apache-2.0
#pragma once
// Hand-built scenes for tests: every pose below is computed by hand, so tests can compare the
// library with independent expectations.

#include <Eigen/Geometry>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "adom/physics.h"
#include "adom/scene.h"

namespace adom::testing {

inline constexpr double kPi = 3.14159265358979323846;

inline double deg(double d) { return d * kPi / 180.0; }

/// Every registered engine's name, for suites run over every engine.
inline std::vector<std::string> engine_names() {
  std::vector<std::string> names;
  for (const PhysicsEngine& e : engine_registry().list()) names.push_back(e.name);
  return names;
}

/// The engine tests of whole tasks run on: the fastest of the three, defaults otherwise.
inline PhysicsParams mujoco_physics() {
  PhysicsParams p;
  p.engine = "mujoco";
  return p;
}

/// A concrete box resting with its faces aligned to the world axes (z the bottom at `bottom`).
inline Box aligned_box(int id, Eigen::Vector3d size, double x, double y, double bottom,
                       double density = 2300.0) {
  Box b;
  b.id = id;
  b.size = size;
  b.position = {x, y, bottom + 0.5 * size.z()};
  b.density = density;
  return b;
}

/// Rotation about the world y axis by `angle` (rad).
inline Eigen::Quaterniond about_y(double angle) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitY()));
}

/// Angle (rad) between two directions.
inline double angle_between(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

/// The paper's Fig. 2: a plank leaning from the ground onto the top edge of a cube support, the
/// support (id 1, 0.4 m cube at the origin) and the plank (id 2, 1.2 x 0.3 x 0.05 m at
/// `tilt` rad). The plank's centroid lies below the support's.
struct LeaningPlank {
  Scene scene;
  double tilt;
  Eigen::Vector3d plank_up;  // unit normal of the plank's upper face
};

inline LeaningPlank leaning_plank(double tilt = deg(30)) {
  const double edge = 0.4, length = 1.2, thickness = 0.05;
  const Eigen::Vector3d along(std::cos(tilt), 0, std::sin(tilt));
  const Eigen::Vector3d up(-std::sin(tilt), 0, std::cos(tilt));
  // The plank's underside runs from the ground through the support's top edge (x = -edge/2).
  const Eigen::Vector3d foot(-0.5 * edge - edge / std::tan(tilt), 0, 0);
  LeaningPlank p{{}, tilt, up};
  p.scene.boxes.push_back(aligned_box(1, Eigen::Vector3d::Constant(edge), 0, 0, 0));
  Box plank;
  plank.id = 2;
  plank.size = {length, 0.3, thickness};
  plank.orientation = about_y(-tilt);
  plank.position = foot + 0.5 * length * along + 0.5 * thickness * up;
  p.scene.boxes.push_back(plank);
  return p;
}

}  // namespace adom::testing

namespace adom::testing {

/// A support (0.4 m cube) carrying a box (0.3 x 0.3 x 0.2 m), and a lone box (0.3 m cube) 1 m
/// away on the ground, with the given ids.
inline Scene support_and_lone_box(int support = 1, int carried = 2, int lone = 3) {
  Scene s;
  s.boxes.push_back(aligned_box(support, {0.4, 0.4, 0.4}, 0, 0, 0));
  s.boxes.push_back(aligned_box(carried, {0.3, 0.3, 0.2}, 0, 0, 0.4));
  s.boxes.push_back(aligned_box(lone, {0.3, 0.3, 0.3}, 1.0, 0, 0));
  return s;
}

/// Simbody parameters from the edges of their declared ranges (found by the server fuzzer) on
/// which removing box 2 of support_and_lone_box() diverges within a second of wall time: 1 cm
/// fixed steps on contacts 1000 times stiffer than the default, held for up to an hour. Each
/// value is in range; together Simbody's integrator ends on a NaN inertia.
inline const std::map<std::string, double> kDivergingSimbodyPhysics = {
    {"rest_speed", 9.999999999999998},
    {"rest_spin", 99.99999999999999},
    {"rest_hold", 59.99999999999999},
    {"rest_drift", 0.9999999999999999},
    {"max_time", 3599.9999999999995},
    {"check_interval", 0.9999999999999999},
    {"certify_time", 59.99999999999999},
    {"certify_drift", 0.9999999999999999},
    {"stiffness", 9999999999.999998},
    {"dissipation", 99.99999999999999},
    {"tangential_stiffness", 1e-300},
    {"slip_speed", 1e-06},
    {"accuracy", 1e-06},
    {"integrator", 0},
    {"fixed_step", 0.009999999999999998},
    {"max_step", 0.09999999999999999}};

/// The paper's Fig. 2, built by hand: a support (1, 0.4 m cube on the ground), a box (2, 0.4 m
/// cube) resting on it, and a plank (3, 1.45 x 0.3 x 0.05 m) leaning at 35 deg from the ground
/// onto the box's top edge at x = -0.2, z = 0.8. The box's centroid (z 0.6) is higher than the
/// plank's (about 0.44), and the box holds the plank up.
inline Scene fig2_scene() {
  const double tilt = deg(35), edge_z = 0.8, length = 1.45, thickness = 0.05;
  const Eigen::Vector3d along(std::cos(tilt), 0, std::sin(tilt));
  const Eigen::Vector3d up(-std::sin(tilt), 0, std::cos(tilt));
  const Eigen::Vector3d foot(-0.2 - edge_z / std::tan(tilt), 0, 0);
  Scene s;
  s.boxes.push_back(aligned_box(1, Eigen::Vector3d::Constant(0.4), 0, 0, 0));
  s.boxes.push_back(aligned_box(2, Eigen::Vector3d::Constant(0.4), 0, 0, 0.4));
  Box plank;
  plank.id = 3;
  plank.size = {length, 0.3, thickness};
  plank.orientation = about_y(-tilt);
  plank.position = foot + 0.5 * length * along + 0.5 * thickness * up;
  s.boxes.push_back(plank);
  return s;
}

/// The paper's Fig. 5b, built by hand: a support (1, 0.4 m cube on the ground) and a board (2,
/// 0.05 x 0.3 x 0.4 m) standing on its lower inner edge at 25 deg from the vertical, its upper
/// inner edge leaning on the support's +x face at height 0.4 cos 25 = 0.3625 m. The support's
/// contact with the board is sideways, so KBA ranks it free; without it the board tips about its
/// lower edge and falls (ground friction 0.6 holds it: a frictionless wall needs tan 25 / 2).
inline Scene fig5b_scene() {
  const double tilt = deg(25), thickness = 0.05, length = 0.4;
  Scene s;
  s.boxes.push_back(aligned_box(1, Eigen::Vector3d::Constant(0.4), 0, 0, 0));
  Box board;
  board.id = 2;
  board.size = {thickness, 0.3, length};
  board.orientation = about_y(-tilt);  // its long axis (local z) leans towards -x
  board.position = {0.2 + 0.5 * thickness * std::cos(tilt) + 0.5 * length * std::sin(tilt), 0,
                    0.5 * thickness * std::sin(tilt) + 0.5 * length * std::cos(tilt)};
  s.boxes.push_back(board);
  return s;
}

/// A plank held out by a counterweight, which a one-handed robot cannot take apart gently: a
/// support (1, 0.4 m cube on the ground, top at z 0.4 over x in [-0.2, 0.2]); a plank (2, 1.0 x
/// 0.3 x 0.1 m, 69 kg) on it over x in [-0.2, 0.8], its centroid at x 0.3 beyond the support's
/// edge; a counterweight (3, 0.2 x 0.3 x 0.4 m, 55.2 kg) on the plank's end over x in [-0.2, 0].
/// Plank and counterweight together have their centroid at x (69 * 0.3 - 55.2 * 0.1) / 124.2 =
/// 0.122, 7.8 cm inside the edge. Lifting the counterweight tips the plank off; lifting the plank
/// drops the counterweight 0.1 m onto the support (m g h = 54.2 J); lifting the support drops
/// both. Holding the plank while the counterweight is lifted, then lifting it, moves nothing.
inline Scene counterweighted_plank() {
  Scene s;
  s.boxes.push_back(aligned_box(1, Eigen::Vector3d::Constant(0.4), 0, 0, 0));
  s.boxes.push_back(aligned_box(2, {1.0, 0.3, 0.1}, 0.3, 0, 0.4));
  s.boxes.push_back(aligned_box(3, {0.2, 0.3, 0.4}, -0.1, 0, 0.5));
  return s;
}

/// A 0.4 m cube (1) in front of the camera at (5, 0, 1) and a 0.2 m cube (2) behind it,
/// touching its back face, hidden from that camera.
inline Scene hidden_behind() {
  Scene s;
  s.boxes.push_back(aligned_box(1, Eigen::Vector3d::Constant(0.4), 0, 0, 0));
  s.boxes.push_back(aligned_box(2, Eigen::Vector3d::Constant(0.2), -0.3, 0, 0));
  return s;
}
inline const Eigen::Vector3d kHiddenBehindCamera(5, 0, 1);

/// The paper's Fig. 10b / 11 situation, built by hand. A tall box (1, 0.3 x 0.3 x 0.8 m) stands on
/// a small block (4, 0.25 x 0.25 x 0.15 m) and carries a plank (2, 1.75 x 0.3 x 0.05 m along y)
/// leaning at 35 deg from the ground onto its top edge at y = 0.15, z = 0.95; a long low box (3,
/// 0.25 x 1.0 x 0.35 m) lies on the ground in front. From kFig10bCamera the camera sees 1, 2 and
/// 3; box 3 hides the block 4. Box 1's centroid (z 0.55) is the highest, above the plank's
/// (about 0.52).
inline Scene fig10b_scene() {
  const double tilt = deg(35), length = 1.75, thickness = 0.05, edge_y = 0.15, edge_z = 0.95;
  const Eigen::Vector3d down_slope(0, std::cos(tilt), -std::sin(tilt));
  const Eigen::Vector3d up(0, std::sin(tilt), std::cos(tilt));
  const Eigen::Vector3d foot(0, edge_y + edge_z / std::tan(tilt), 0);
  Scene s;
  s.boxes.push_back(aligned_box(1, {0.3, 0.3, 0.8}, 0, 0, 0.15));
  Box plank;
  plank.id = 2;
  plank.size = {0.3, length, thickness};
  plank.orientation = Eigen::AngleAxisd(-tilt, Eigen::Vector3d::UnitX());
  plank.position = foot - 0.5 * length * down_slope + 0.5 * thickness * up;
  s.boxes.push_back(plank);
  s.boxes.push_back(aligned_box(3, {0.25, 1.0, 0.35}, 0.445, 0, 0));
  s.boxes.push_back(aligned_box(4, {0.25, 0.25, 0.15}, 0, 0, 0));
  return s;
}
inline const Eigen::Vector3d kFig10bCamera(3, 1.5, 1.5);

/// A box (0.3 x 0.3 x 0.2 m) on a fixed incline through the origin at `angle` rad, 2 m up the
/// slope, its bottom face on the plane; the slope rises along x turned by `azimuth` about z.
struct Incline {
  Scene scene;
  Eigen::Vector3d downhill;
};

inline Incline incline(double angle, double azimuth = 0.0) {
  const Eigen::AngleAxisd turn(azimuth, Eigen::Vector3d::UnitZ());
  const Eigen::Vector3d up = turn * Eigen::Vector3d(-std::sin(angle), 0, std::cos(angle));
  const Eigen::Vector3d along = turn * Eigen::Vector3d(std::cos(angle), 0, std::sin(angle));
  Incline inc{{}, -along};
  inc.scene.walls.push_back(Plane{up, 0.0});
  Box b;
  b.id = 1;
  b.size = {0.3, 0.3, 0.2};
  b.orientation = Eigen::Quaterniond(turn) * about_y(-angle);
  b.position = 2.0 * along + 0.1 * up;
  inc.scene.boxes.push_back(b);
  return inc;
}

/// Not computed by hand: two boxes of a MuJoCo generation (seed 2013, pile 425, t = 0.516 s),
/// poses to the last bit, touching edge to edge with 0.1 mm overlap. MuJoCo 2.2.2's box-box
/// collider returns a phantom contact 0.57 m deep for them (upstream mujoco#3476), which threw
/// them apart at 27 m/s before physics/mujoco_box_box_guard.h.
inline Scene phantom_prone_pair() {
  Scene s;
  Box a;
  a.id = 5;
  a.size = {0.41490503187189093, 0.38931350027378892, 0.31042203891322384};
  a.position = {0.19730754030131709, 0.15873211128693321, 0.70813387301695929};
  a.orientation = Eigen::Quaterniond(-0.76659167182786681, -0.39238897403426115,
                                     -0.50815754666785307, 0.012000396035327212);
  Box b;
  b.id = 11;
  b.size = {0.46137209436814986, 0.34151485900781014, 0.52322640000648656};
  b.position = {-0.070172410137031432, -0.23556971077938876, 0.54423233053952502};
  b.orientation = Eigen::Quaterniond(-0.30923240911393346, 0.63640817201264266, -0.6355973930815203,
                                     0.30882990408491046);
  s.boxes = {a, b};
  return s;
}

}  // namespace adom::testing
