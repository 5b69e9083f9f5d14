// SPDX-License-Identifier: Apache-2.0
#pragma once
// Narrow-phase contact between boxes and between a box and a fixed plane. Box-box comes from
// FCL's port of ODE's dBoxBox (up to 8 points per pair, one normal per pair).

#include <Eigen/Core>
#include <vector>

#include "adom/scene.h"

namespace adom::geometry {

/// A box placed in the world: half edge lengths (m), rotation box -> world, centroid (m).
struct BoxGeom {
  Eigen::Vector3d half;
  Eigen::Matrix3d rotation;
  Eigen::Vector3d center;
};

inline BoxGeom geom_of(const Box& b) { return {b.half_size(), b.rotation(), b.position}; }

struct ContactPoint {
  Eigen::Vector3d position;  // m, world
  double depth;              // m, >= 0 when penetrating
};

/// The contact between two bodies: one normal for the whole patch.
struct PairContact {
  Eigen::Vector3d normal;  // unit, from the first body towards the second
  double depth = 0.0;      // m, penetration along the normal (negative: a gap)
  std::vector<ContactPoint> points;
};

/// Box-box contact; false when they do not touch. `inflate` grows both boxes' half sizes (m) so
/// that boxes within a gap of 2*inflate are reported, with depth reduced back by 2*inflate.
bool box_box_contact(const BoxGeom& a, const BoxGeom& b, PairContact& out, double inflate = 0.0);

/// Corners of `box` within `inflate` of the solid half-space {p : n . p < offset}; the normal
/// points from the box into the solid (-n).
bool box_plane_contact(const BoxGeom& box, const Eigen::Vector3d& n, double offset,
                       PairContact& out, double inflate = 0.0);

/// True when the two boxes' interiors overlap by more than `tolerance` (m) along the
/// separating direction of least penetration.
bool boxes_overlap(const BoxGeom& a, const BoxGeom& b, double tolerance);

}  // namespace adom::geometry
