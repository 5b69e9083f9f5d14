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

namespace {

// The patch of a contact found at a wider reach, found again at the gap its own pair has: the
// finder inflates the boxes by half its tolerance, so a patch found at the widest uncertainty in
// the pile reaches that far past the faces that touch.
Contact patch_at_own_gap(const Scene& scene, size_t box, const Contact& wide, double tolerance) {
  Scene pair;
  pair.walls = scene.walls;
  pair.boxes.push_back(scene.boxes[box]);
  if (wide.other > 0)
    for (const Box& b : scene.boxes)
      if (b.id == wide.other) pair.boxes.push_back(b);
  const double gap = std::max(tolerance, -wide.depth + 1e-6);
  const std::vector<BoxContacts> found = find_contacts(pair, gap);
  for (const Contact& c : found[0].contacts)
    if (c.other == wide.other) return c;
  return wide;  // not found again (cannot happen at a wider reach): keep what was found
}

}  // namespace

void infer_contacts(Observation& observation, double tolerance) {
  double widest = 0.0;
  for (const ObservedBox& b : observation.boxes) widest = std::max(widest, b.pose_uncertainty);
  const double reach = std::min(kMaxContactReach, tolerance + 2.0 * widest);
  const Scene scene = observation.as_scene();
  const std::vector<BoxContacts> sure = find_contacts(scene, tolerance);
  const std::vector<BoxContacts> maybe = reach > tolerance ? find_contacts(scene, reach) : sure;
  for (size_t i = 0; i < observation.boxes.size(); ++i) {
    ObservedBox& box = observation.boxes[i];
    box.contacts = sure[i].contacts;
    for (const Contact& c : maybe[i].contacts) {
      const auto same = [&](const Contact& s) { return s.other == c.other; };
      if (std::any_of(box.contacts.begin(), box.contacts.end(), same)) continue;
      const ObservedBox* other = c.other > 0 ? observation.find(c.other) : nullptr;
      const double allowed =
          tolerance + box.pose_uncertainty + (other ? other->pose_uncertainty : 0.0);
      if (-c.depth > allowed) continue;
      Contact possible = patch_at_own_gap(scene, i, c, tolerance);
      possible.uncertain = true;
      box.contacts.push_back(std::move(possible));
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
  if (auto e = options.perception.invalid_reason(); !e.empty()) return e;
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
