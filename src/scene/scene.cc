// SPDX-License-Identifier: Apache-2.0
#include "adom/scene.h"

#include <algorithm>

namespace adom {

std::array<Eigen::Vector3d, 8> Box::corners() const {
  const Eigen::Matrix3d r = rotation();
  const Eigen::Vector3d h = half_size();
  std::array<Eigen::Vector3d, 8> out;
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3d s((k & 1) ? 1.0 : -1.0, (k & 2) ? 1.0 : -1.0, (k & 4) ? 1.0 : -1.0);
    out[k] = position + r * s.cwiseProduct(h);
  }
  return out;
}

const Box* Scene::find(int id) const {
  auto it = std::find_if(boxes.begin(), boxes.end(), [id](const Box& b) { return b.id == id; });
  return it == boxes.end() ? nullptr : &*it;
}

bool Scene::is_held(int id) const { return std::find(held.begin(), held.end(), id) != held.end(); }

double Scene::potential_energy() const {
  double u = 0.0;
  for (const Box& b : boxes) u += b.mass() * kGravity * b.position.z();
  return u;
}

std::vector<Plane> Scene::supports() const {
  std::vector<Plane> planes{Plane{Eigen::Vector3d::UnitZ(), 0.0}};
  planes.insert(planes.end(), walls.begin(), walls.end());
  return planes;
}

Eigen::AlignedBox3d Scene::bounds() const {
  Eigen::AlignedBox3d box;
  for (const Box& b : boxes)
    for (const Eigen::Vector3d& c : b.corners()) box.extend(c);
  return box;
}

Scene without_box(const Scene& scene, int id) {
  Scene out = scene;
  std::erase_if(out.boxes, [id](const Box& b) { return b.id == id; });
  std::erase(out.held, id);
  return out;
}

}  // namespace adom
