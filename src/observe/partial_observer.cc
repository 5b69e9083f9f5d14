// SPDX-License-Identifier: Apache-2.0
// Partial knowledge (the paper's): one viewpoint; a box is observed when at least
// min_visible_vertices of its vertices are visible. Its contacts with hidden boxes are unknown
// (camera only), unless hidden_contacts_known (a contact sensor, or the paper's other reading).
#include <algorithm>
#include <cmath>

#include "adom/limits.h"
#include "adom/observe.h"
#include "adom/render.h"

namespace adom {
namespace {

class PartialObserver final : public Observer {
 public:
  explicit PartialObserver(ObserveOptions options) : options_(std::move(options)) {}
  Result<Observation> observe(const Scene& truth) const override {
    auto eyes = checked_viewpoints(truth, options_);
    if (!eyes) return eyes.failure();
    Observation obs;
    obs.knowledge = Knowledge::kPartial;
    obs.friction = truth.friction;
    obs.walls = truth.walls;
    obs.viewpoint = eyes->front();
    obs.more_viewpoints.assign(eyes->begin() + 1, eyes->end());
    for (size_t i = 0; i < truth.boxes.size(); ++i) {
      // Seen in several views, a box is the one box with the most vertices seen in one.
      int visible = 0;
      for (const Eigen::Vector3d& eye : *eyes)
        visible = std::max(visible, visible_vertices(truth, i, eye));
      if (visible >= options_.min_visible_vertices) {
        ObservedBox& seen = obs.boxes.emplace_back();
        seen.box = truth.boxes[i];
        seen.visible_vertices = visible;
      }
    }
    if (options_.hidden_contacts_known) {
      const std::vector<BoxContacts> contacts = find_contacts(truth, options_.contact_tolerance);
      for (ObservedBox& b : obs.boxes)
        for (size_t i = 0; i < truth.boxes.size(); ++i)
          if (truth.boxes[i].id == b.box.id) b.contacts = contacts[i].contacts;
    } else {
      infer_contacts(obs, options_.contact_tolerance);
    }
    if (auto added = add_unknown_space(truth, *eyes, obs); !added) return added.failure();
    infer_hidden(obs, options_.hidden);
    return obs;
  }

 private:
  // The shadows of everything each camera sees, from a depth image of the truth just fine
  // enough for the unknown space's cells; unknown is what no view saw.
  Result<bool> add_unknown_space(const Scene& truth, const std::vector<Eigen::Vector3d>& eyes,
                                 Observation& obs) const {
    std::vector<Box> known;
    for (const ObservedBox& b : obs.boxes) known.push_back(b.box);
    const Eigen::AlignedBox3d region = unknown_region(known, options_.unknown);
    if (region.isEmpty()) return true;
    const double resolution = options_.unknown.resolution.value_or(kDefaultShadowResolution);
    if (auto e = unknown_region_too_large(region, resolution, kMaxUnknownCells); !e.empty())
      return Error{e, ErrorCode::kResourceExhausted};
    std::vector<std::shared_ptr<const UnknownSpace>> views;
    for (const Eigen::Vector3d& eye : eyes) {
      auto camera = covering_camera(eye, region, resolution);
      if (!camera) return camera.failure();
      RenderOptions render;
      render.max_range = INFINITY;
      const Frame depth = render_frame(truth, *camera, nullptr, render);
      views.push_back(shadow_space(depth, *camera, known, options_.unknown));
    }
    obs.unknown = seen_by_none(std::move(views));
    return true;
  }

  ObserveOptions options_;
};

}  // namespace

void register_partial_observer(ObserverRegistry& registry) {
  (void)registry.add(
      {"partial", "one viewpoint: boxes with >= min_visible_vertices visible vertices",
       Knowledge::kPartial,
       [](const ObserveOptions& o) { return std::make_unique<PartialObserver>(o); }});
}

}  // namespace adom
