// SPDX-License-Identifier: Apache-2.0
#pragma once
// The ground truth: a pile of rectangular cuboids. Units SI (m, kg), world frame z up, gravity
// (0, 0, -9.81), the ground is the plane z = 0.

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <optional>
#include <vector>

namespace adom {

inline constexpr double kGravity = 9.81;  // m/s^2, along -z
inline constexpr double kDefaultFriction = 0.6;
inline constexpr int kGroundId = 0;  // `other` id of a contact with the ground

/// A box of uniform density. `position` is its centroid and `orientation` maps box-frame vectors
/// to world-frame ones; `size` holds the full edge lengths along the box frame's axes.
struct Box {
  int id = 0;
  Eigen::Vector3d size = Eigen::Vector3d::Ones();      // m
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // m, world
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  double density = 2300.0;  // kg/m^3

  double volume() const { return size.prod(); }       // m^3
  double mass() const { return density * volume(); }  // kg
  Eigen::Matrix3d rotation() const { return orientation.toRotationMatrix(); }
  Eigen::Vector3d half_size() const { return 0.5 * size; }
  std::array<Eigen::Vector3d, 8> corners() const;  // world frame
};

/// A fixed half-space {p : normal . p < offset} (a wall of a drop region, an incline).
struct Plane {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // unit, out of the solid
  double offset = 0.0;                                // m
  std::optional<double> friction;                     // the scene's friction when empty
};

struct Scene {
  std::vector<Box> boxes;
  std::vector<Plane> walls;  // fixed supports besides the ground
  double friction = kDefaultFriction;
  std::optional<uint64_t> seed;  // generator seed, when the pile was generated
  /// Boxes a second hand holds where they are: every engine fixes them in the world (they touch
  /// the others, but nothing moves them). Set only for a held removal's simulations
  /// (removal.h); never read from or written to a scene file.
  std::vector<int> held;

  bool is_held(int id) const;

  const Box* find(int id) const;
  /// Potential energy sum m g z over all boxes, J.
  double potential_energy() const;
  /// The fixed supports: the ground (index 0) followed by the walls.
  std::vector<Plane> supports() const;
  /// Axis-aligned bounds of all box corners, m.
  Eigen::AlignedBox3d bounds() const;
};

/// `scene` without the box `id` (unchanged when there is no such box); no longer held either.
Scene without_box(const Scene& scene, int id);

}  // namespace adom
