// SPDX-License-Identifier: Apache-2.0
#pragma once
// Contacts of every box in a scene: what KBA consumes and what a perception stage must supply.

#include <Eigen/Core>
#include <vector>

#include "adom/scene.h"

namespace adom {

inline constexpr double kDefaultContactTolerance = 1e-3;  // m
/// `other` of a contact with a body the sensor did not see (a hidden support).
inline constexpr int kUnseenId = -1000000;

/// One contact patch between a box and another body. The points of a face-to-face patch share
/// its one normal.
struct Contact {
  int other = kGroundId;   // other box's id; 0 the ground; -1 - k wall k of the scene
  Eigen::Vector3d normal;  // unit, from this box towards the other body, world frame
  Eigen::Vector3d point;   // m, centroid of the patch's points
  double depth = 0.0;      // m, penetration along the normal (negative: a gap within tolerance)
  std::vector<Eigen::Vector3d> points;  // m, the patch's points
  // Perceived knowledge: the bodies are farther apart than the contact tolerance but within
  // their poses' uncertainty, so the contact may or may not be there.
  bool uncertain = false;
};

struct BoxContacts {
  int id = 0;
  std::vector<Contact> contacts;
};

/// Contacts of every box, in the scene's box order: bodies closer than `tolerance` (m) touch.
std::vector<BoxContacts> find_contacts(const Scene& scene,
                                       double tolerance = kDefaultContactTolerance);

/// Largest penetration (m) between any two bodies of the scene, 0 when none overlap.
double max_penetration(const Scene& scene);

}  // namespace adom
