// SPDX-License-Identifier: Apache-2.0
// Perceived knowledge: the simulated camera at the viewpoint renders the truth with its colour
// markers, perception recovers the boxes it can see (docs/hardware.md), and their contacts are
// inferred from those boxes alone.
#include <algorithm>
#include <cmath>

#include "adom/limits.h"
#include "adom/observe.h"
#include "adom/render.h"

namespace adom {
namespace {

class PerceivedObserver final : public Observer {
 public:
  explicit PerceivedObserver(ObserveOptions options) : options_(std::move(options)) {}
  Result<Observation> observe(const Scene& truth) const override {
    auto eyes = checked_viewpoints(truth, options_);
    if (!eyes) return eyes.failure();
    RenderOptions render;
    render.depth_noise = options_.depth_noise;
    // This camera has no range limit: a pile spread wider than a Kinect's 10 m must not become
    // an empty frame (which perception rightly refuses from a real sensor).
    render.max_range = INFINITY;
    std::vector<Frame> frames;
    std::vector<CameraModel> cameras;
    std::vector<Perception> perceptions;
    frames.reserve(eyes->size());
    for (size_t k = 0; k < eyes->size(); ++k) {
      auto camera = scene_camera(truth, (*eyes)[k], options_.intrinsics);
      if (!camera) return camera.failure();
      // Each box's colour code is the same in every view; its marker is on the face most turned
      // to this view's camera, as if every face carried one (a recogniser that knows a box
      // from any side).
      auto table = marker_table_for(truth, (*eyes)[k]);
      if (!table) return table.failure();
      render.noise_seed = options_.noise_seed + k;
      frames.push_back(render_frame(truth, *camera, &*table, render));
      auto perception = perceive(frames.back(), *camera, *table, options_.perception);
      if (!perception) return perception.failure();
      cameras.push_back(*camera);
      perceptions.push_back(std::move(perception).value());
    }
    std::vector<View> views;
    for (size_t k = 0; k < frames.size(); ++k) views.push_back({&frames[k], cameras[k]});
    return perceived_observation(fuse_perceptions(perceptions), views, truth.walls, truth.friction,
                                 options_.perception, options_.unknown, options_.hidden);
  }

 private:
  ObserveOptions options_;
};

}  // namespace

Perception fuse_perceptions(const std::vector<Perception>& perceptions) {
  if (perceptions.size() == 1) return perceptions.front();
  Perception out;
  for (const Perception& p : perceptions)
    for (const PerceivedBox& b : p.boxes) {
      auto same = std::find_if(out.boxes.begin(), out.boxes.end(),
                               [&](const PerceivedBox& o) { return o.box.id == b.box.id; });
      if (same == out.boxes.end())
        out.boxes.push_back(b);
      else if (b.pixels > same->pixels)
        *same = b;
    }
  std::sort(out.boxes.begin(), out.boxes.end(),
            [](const PerceivedBox& a, const PerceivedBox& b) { return a.box.id < b.box.id; });
  for (int id : perceptions.front().unseen)
    if (std::none_of(out.boxes.begin(), out.boxes.end(),
                     [&](const PerceivedBox& b) { return b.box.id == id; }))
      out.unseen.push_back(id);
  return out;
}

Result<Observation> perceived_observation(const Perception& perception,
                                          const std::vector<View>& views,
                                          const std::vector<Plane>& walls, double friction,
                                          const PerceptionOptions& perception_options,
                                          const UnknownOptions& unknown,
                                          const HiddenOptions& hidden) {
  Observation obs;
  obs.knowledge = Knowledge::kPerceived;
  obs.viewpoint = views.front().camera.position();
  for (size_t k = 1; k < views.size(); ++k)
    obs.more_viewpoints.push_back(views[k].camera.position());
  obs.walls = walls;
  obs.friction = friction;
  for (const PerceivedBox& b : perception.boxes) {
    ObservedBox& ob = obs.boxes.emplace_back();
    ob.box = b.box;
    ob.visible_vertices = 0;
    const double seen = perception_options.uncertainty_pixels / std::max(1, b.pixels);
    ob.pose_uncertainty = perception_options.uncertainty_pixels > 0
                              ? 3.0 * b.plane_rms + b.box.half_size().norm() * std::min(1.0, seen)
                              : 0.0;
  }
  if (perception_options.refine_poses) {
    std::vector<Box> boxes = obs.as_scene().boxes;
    std::vector<double> uncertainty;
    for (const ObservedBox& ob : obs.boxes) uncertainty.push_back(ob.pose_uncertainty);
    refine_poses(boxes, uncertainty, walls, perception_options.refine);
    for (size_t i = 0; i < boxes.size(); ++i) obs.boxes[i].box = boxes[i];
  }
  infer_contacts(obs, perception_options.contact_tolerance);
  const std::vector<Box> known = obs.as_scene().boxes;
  if (auto e = unknown_region_too_large(unknown_region(known, unknown),
                                        unknown.resolution.value_or(kDefaultOccupancyResolution),
                                        kMaxOccupancyCells);
      !e.empty())
    return Error{e, ErrorCode::kResourceExhausted};
  obs.unknown = occupancy_space(views, known, unknown);
  if (!obs.unknown) return Error{"the observation was stopped", ErrorCode::kUnavailable};
  infer_hidden(obs, hidden);
  return obs;
}

void register_perceived_observer(ObserverRegistry& registry) {
  (void)registry.add(
      {"perceived", "one RGB-D frame from the viewpoint: boxes found by their colour markers",
       Knowledge::kPerceived,
       [](const ObserveOptions& o) { return std::make_unique<PerceivedObserver>(o); }});
}

}  // namespace adom
