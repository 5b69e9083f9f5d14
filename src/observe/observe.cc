// SPDX-License-Identifier: Apache-2.0
#include "adom/observe.h"

#include <algorithm>

namespace adom {
namespace {

// Contacts are looked for no farther than this (m), whatever the poses' uncertainty.
constexpr double kMaxContactReach = 0.1;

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
  for (const ObserverInfo& o : observer_registry().list())
    if (o.name == name) return o.knowledge;
  return Error{"knowledge must be one of " + observer_registry().names() + ", not '" + name + "'"};
}

const ObserverRegistry& observer_registry() {
  static const ObserverRegistry registry = [] {
    ObserverRegistry r;
    register_full_observer(r);
    register_partial_observer(r);
    register_perceived_observer(r);
    return r;
  }();
  return registry;
}

const ObservedBox* Observation::find(int id) const {
  auto it = std::find_if(boxes.begin(), boxes.end(),
                         [id](const ObservedBox& b) { return b.box.id == id; });
  return it == boxes.end() ? nullptr : &*it;
}

double Observation::friction_with(int other) const {
  const size_t wall =
      other < 0 && other != kUnseenId ? static_cast<size_t>(-other - 1) : walls.size();
  return wall < walls.size() ? walls[wall].friction.value_or(friction) : friction;
}

Scene Observation::as_scene() const {
  Scene s;
  s.friction = friction;
  s.walls = walls;
  for (const ObservedBox& b : boxes) s.boxes.push_back(b.box);
  return s;
}

void infer_contacts(Observation& observation, double tolerance) {
  double widest = 0.0;
  for (const ObservedBox& b : observation.boxes) widest = std::max(widest, b.pose_uncertainty);
  const double reach = std::min(kMaxContactReach, tolerance + 2.0 * widest);
  const std::vector<BoxContacts> contacts = find_contacts(observation.as_scene(), reach);
  for (size_t i = 0; i < observation.boxes.size(); ++i) {
    ObservedBox& box = observation.boxes[i];
    box.contacts.clear();
    for (Contact c : contacts[i].contacts) {
      const ObservedBox* other = c.other > 0 ? observation.find(c.other) : nullptr;
      const double allowed =
          tolerance + box.pose_uncertainty + (other ? other->pose_uncertainty : 0.0);
      if (-c.depth > allowed) continue;
      c.uncertain = -c.depth > tolerance;
      box.contacts.push_back(std::move(c));
    }
  }
}

std::string invalid_options_reason(const ObserveOptions& options) {
  if (options.min_visible_vertices < 0 || options.min_visible_vertices > 8)
    return "min_visible_vertices must be in [0, 8]";
  if (!(options.contact_tolerance >= 0.0) || options.contact_tolerance > 0.1)
    return "contact tolerance must be in [0, 0.1] m";
  if (!(options.depth_noise >= 0.0 && options.depth_noise <= 0.1))
    return "the depth noise must be in [0, 0.1] 1/m";
  if (auto e = options.unknown.invalid_reason(); !e.empty()) return e;
  if (auto e = options.hidden.invalid_reason(); !e.empty()) return e;
  if (options.more_viewpoints.size() > 63) return "at most 64 views";
  return "";
}

Result<Eigen::Vector3d> checked_viewpoint(const Scene& truth, const ObserveOptions& options) {
  if (auto e = invalid_options_reason(options); !e.empty()) return Error{e};
  const Eigen::Vector3d eye = options.viewpoint.value_or(default_viewpoint(truth));
  if (auto e = invalid_viewpoint_reason(truth, eye); !e.empty()) return Error{e};
  return eye;
}

Result<std::vector<Eigen::Vector3d>> checked_viewpoints(const Scene& truth,
                                                        const ObserveOptions& options) {
  auto first = checked_viewpoint(truth, options);
  if (!first) return first.failure();
  std::vector<Eigen::Vector3d> eyes{*first};
  for (const Eigen::Vector3d& eye : options.more_viewpoints) {
    if (auto e = invalid_viewpoint_reason(truth, eye); !e.empty())
      return Error{"view " + std::to_string(eyes.size() + 1) + ": " + e};
    eyes.push_back(eye);
  }
  return eyes;
}

Result<Observation> observe(const Scene& truth, const ObserveOptions& options) {
  const ObserverInfo* info = observer_registry().find(to_string(options.knowledge));
  if (!info) return Error{std::string("no observer for ") + to_string(options.knowledge)};
  return info->make(options)->observe(truth);
}

}  // namespace adom
