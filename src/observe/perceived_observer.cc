// SPDX-License-Identifier: Apache-2.0
// Perceived knowledge: the simulated camera at the viewpoint renders the truth with its colour
// markers, perception recovers the boxes it can see (docs/hardware.md), and their contacts are
// inferred from those boxes alone.
#include <algorithm>
#include <cmath>

#include "adom/observe.h"
#include "adom/render.h"

namespace adom {
namespace {

class PerceivedObserver final : public Observer {
 public:
  explicit PerceivedObserver(ObserveOptions options) : options_(std::move(options)) {}
  Result<Observation> observe(const Scene& truth) const override {
    auto eye = checked_viewpoint(truth, options_);
    if (!eye) return eye.failure();
    auto camera = scene_camera(truth, *eye, options_.intrinsics);
    if (!camera) return camera.failure();
    auto table = marker_table_for(truth, *eye);
    if (!table) return table.failure();
    RenderOptions render;
    render.depth_noise = options_.depth_noise;
    render.noise_seed = options_.noise_seed;
    // This camera has no range limit: a pile spread wider than a Kinect's 10 m must not become
    // an empty frame (which perception rightly refuses from a real sensor).
    render.max_range = INFINITY;
    const Frame frame = render_frame(truth, *camera, &*table, render);
    auto perception = perceive(frame, *camera, *table, options_.perception);
    if (!perception) return perception.failure();
    return perceived_observation(*perception, {&frame, *camera}, truth.walls, truth.friction,
                                 options_.perception, options_.unknown, options_.hidden);
  }

 private:
  ObserveOptions options_;
};

}  // namespace

Observation perceived_observation(const Perception& perception, const View& view,
                                  const std::vector<Plane>& walls, double friction,
                                  const PerceptionOptions& perception_options,
                                  const UnknownOptions& unknown, const HiddenOptions& hidden) {
  Observation obs;
  obs.knowledge = Knowledge::kPerceived;
  obs.viewpoint = view.camera.position();
  obs.walls = walls;
  obs.friction = friction;
  std::vector<Box> known;
  for (const PerceivedBox& b : perception.boxes) {
    ObservedBox& ob = obs.boxes.emplace_back();
    ob.box = b.box;
    ob.visible_vertices = 0;
    const double seen = perception_options.uncertainty_pixels / std::max(1, b.pixels);
    ob.pose_uncertainty = perception_options.uncertainty_pixels > 0
                              ? 3.0 * b.plane_rms + b.box.half_size().norm() * std::min(1.0, seen)
                              : 0.0;
    known.push_back(b.box);
  }
  infer_contacts(obs, perception_options.contact_tolerance);
  obs.unknown = occupancy_space({view}, known, unknown);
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
