// SPDX-License-Identifier: Apache-2.0
#include <algorithm>
#include <set>

#include "adom/observation.h"

namespace adom {

const char* to_string(Knowledge k) { return k == Knowledge::kFull ? "full" : "partial"; }

Result<Knowledge> knowledge_from_string(const std::string& name) {
  if (name == "full") return Knowledge::kFull;
  if (name == "partial") return Knowledge::kPartial;
  return Error{"knowledge must be full or partial, not '" + name + "'"};
}

const ObservedBox* Observation::find(int id) const {
  auto it = std::find_if(boxes.begin(), boxes.end(),
                         [id](const ObservedBox& b) { return b.box.id == id; });
  return it == boxes.end() ? nullptr : &*it;
}

Scene Observation::as_scene() const {
  Scene s;
  s.friction = friction;
  s.walls = walls;
  for (const ObservedBox& b : boxes) s.boxes.push_back(b.box);
  return s;
}

Result<Observation> observe(const Scene& truth, const ObserveOptions& options) {
  if (options.min_visible_vertices < 0 || options.min_visible_vertices > 8)
    return Error{"min_visible_vertices must be in [0, 8]"};
  if (!(options.contact_tolerance >= 0.0) || options.contact_tolerance > 0.1)
    return Error{"contact tolerance must be in [0, 0.1] m"};
  Observation obs;
  obs.knowledge = options.knowledge;
  obs.friction = truth.friction;
  obs.walls = truth.walls;
  obs.viewpoint = options.viewpoint.value_or(default_viewpoint(truth));
  const bool partial = options.knowledge == Knowledge::kPartial;
  if (partial) {
    if (!obs.viewpoint.allFinite() || obs.viewpoint.z() <= 0.0)
      return Error{"the viewpoint must be finite and above the ground (z > 0)"};
    for (const Box& b : truth.boxes) {
      const Eigen::Vector3d local = b.rotation().transpose() * (obs.viewpoint - b.position);
      if ((local.cwiseAbs() - b.half_size()).maxCoeff() < 0.0)
        return Error{"the viewpoint is inside box " + std::to_string(b.id)};
    }
  }

  const std::vector<BoxContacts> contacts = find_contacts(truth, options.contact_tolerance);
  std::set<int> seen;
  for (size_t i = 0; i < truth.boxes.size(); ++i) {
    const int visible = partial ? visible_vertices(truth, i, obs.viewpoint) : 8;
    if (visible < options.min_visible_vertices) continue;
    seen.insert(truth.boxes[i].id);
    obs.boxes.push_back({truth.boxes[i], visible, contacts[i].contacts});
  }
  if (options.hidden_contacts_known) return obs;
  // Camera only: a contact is known when both bodies are; the ground and walls always are.
  for (ObservedBox& b : obs.boxes)
    std::erase_if(b.contacts,
                  [&](const Contact& c) { return c.other > 0 && !seen.count(c.other); });
  return obs;
}

}  // namespace adom
