// SPDX-License-Identifier: Apache-2.0
#include <algorithm>
#include <set>

#include "adom/observation.h"
#include "adom/render.h"

namespace adom {
namespace {

Result<Observation> perceive_truth(const Scene& truth, const ObserveOptions& options,
                                   const Observation& obs) {
  auto camera = scene_camera(truth, obs.viewpoint, options.intrinsics);
  if (!camera) return camera.failure();
  auto table = marker_table_for(truth, obs.viewpoint);
  if (!table) return table.failure();
  RenderOptions render;
  render.depth_noise = options.depth_noise;
  render.noise_seed = options.noise_seed;
  const Frame frame = render_frame(truth, *camera, &*table, render);
  auto perception = perceive(frame, *camera, *table, options.perception);
  if (!perception) return perception.failure();
  return perceived_observation(*perception, *camera, truth.walls, truth.friction,
                               options.perception.contact_tolerance);
}

}  // namespace

const char* to_string(Knowledge k) {
  switch (k) {
    case Knowledge::kFull:
      return "full";
    case Knowledge::kPartial:
      return "partial";
    case Knowledge::kPerceived:
      return "perceived";
  }
  return "?";
}

Result<Knowledge> knowledge_from_string(const std::string& name) {
  if (name == "full") return Knowledge::kFull;
  if (name == "partial") return Knowledge::kPartial;
  if (name == "perceived") return Knowledge::kPerceived;
  return Error{"knowledge must be full, partial or perceived, not '" + name + "'"};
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

void infer_contacts(Observation& observation, double tolerance) {
  const std::vector<BoxContacts> contacts = find_contacts(observation.as_scene(), tolerance);
  for (size_t i = 0; i < observation.boxes.size(); ++i)
    observation.boxes[i].contacts = contacts[i].contacts;
}

Observation perceived_observation(const Perception& perception, const CameraModel& camera,
                                  const std::vector<Plane>& walls, double friction,
                                  double contact_tolerance) {
  Observation obs;
  obs.knowledge = Knowledge::kPerceived;
  obs.viewpoint = camera.position();
  obs.walls = walls;
  obs.friction = friction;
  for (const PerceivedBox& b : perception.boxes) obs.boxes.push_back({b.box, 0, {}});
  infer_contacts(obs, contact_tolerance);
  return obs;
}

Result<Observation> observe(const Scene& truth, const ObserveOptions& options) {
  if (options.min_visible_vertices < 0 || options.min_visible_vertices > 8)
    return Error{"min_visible_vertices must be in [0, 8]"};
  if (!(options.contact_tolerance >= 0.0) || options.contact_tolerance > 0.1)
    return Error{"contact tolerance must be in [0, 0.1] m"};
  if (!(options.depth_noise >= 0.0 && options.depth_noise <= 0.1))
    return Error{"the depth noise must be in [0, 0.1] 1/m"};
  Observation obs;
  obs.knowledge = options.knowledge;
  obs.friction = truth.friction;
  obs.walls = truth.walls;
  obs.viewpoint = options.viewpoint.value_or(default_viewpoint(truth));
  if (options.knowledge != Knowledge::kFull)
    if (auto e = invalid_viewpoint_reason(truth, obs.viewpoint); !e.empty()) return Error{e};
  if (options.knowledge == Knowledge::kPerceived) return perceive_truth(truth, options, obs);

  const bool partial = options.knowledge == Knowledge::kPartial;
  for (size_t i = 0; i < truth.boxes.size(); ++i) {
    const int visible = partial ? visible_vertices(truth, i, obs.viewpoint) : 8;
    if (visible >= options.min_visible_vertices) obs.boxes.push_back({truth.boxes[i], visible, {}});
  }
  if (!options.hidden_contacts_known) {
    infer_contacts(obs, options.contact_tolerance);
    return obs;
  }
  // A contact sensor (or the simulator) supplies an observed box's contacts with hidden boxes too.
  const std::vector<BoxContacts> contacts = find_contacts(truth, options.contact_tolerance);
  for (ObservedBox& b : obs.boxes)
    for (size_t i = 0; i < truth.boxes.size(); ++i)
      if (truth.boxes[i].id == b.box.id) b.contacts = contacts[i].contacts;
  return obs;
}

}  // namespace adom
