// SPDX-License-Identifier: Apache-2.0
#include "adom/contacts.h"

#include <algorithm>

#include "geometry/box_collision.h"

namespace adom {
namespace {

Contact patch_of(const geometry::PairContact& pc, int other, double sign) {
  Contact c;
  c.other = other;
  c.normal = sign * pc.normal;
  c.depth = pc.depth;
  c.point = Eigen::Vector3d::Zero();
  for (const auto& p : pc.points) {
    c.points.push_back(p.position);
    c.point += p.position;
  }
  c.point /= static_cast<double>(pc.points.size());
  return c;
}

// Plane k of Scene::supports() is the ground for k = 0 and wall k - 1 after it.
int plane_id(size_t k) { return k == 0 ? kGroundId : -static_cast<int>(k); }

}  // namespace

std::vector<BoxContacts> find_contacts(const Scene& scene, double tolerance) {
  const double inflate = 0.5 * tolerance;
  const std::vector<Plane> planes = scene.supports();
  std::vector<BoxContacts> out(scene.boxes.size());
  geometry::PairContact pc;
  for (size_t a = 0; a < scene.boxes.size(); ++a) {
    out[a].id = scene.boxes[a].id;
    const geometry::BoxGeom ga = geometry::geom_of(scene.boxes[a]);
    for (size_t k = 0; k < planes.size(); ++k)
      if (geometry::box_plane_contact(ga, planes[k].normal, planes[k].offset, pc, tolerance))
        out[a].contacts.push_back(patch_of(pc, plane_id(k), 1.0));
    for (size_t b = a + 1; b < scene.boxes.size(); ++b) {
      if (!geometry::box_box_contact(ga, geometry::geom_of(scene.boxes[b]), pc, inflate)) continue;
      out[a].contacts.push_back(patch_of(pc, scene.boxes[b].id, 1.0));
      out[b].contacts.push_back(patch_of(pc, scene.boxes[a].id, -1.0));
    }
  }
  return out;
}

double max_penetration(const Scene& scene) {
  double deepest = 0.0;
  for (const BoxContacts& bc : find_contacts(scene, 0.0))
    for (const Contact& c : bc.contacts) deepest = std::max(deepest, c.depth);
  return deepest;
}

}  // namespace adom
