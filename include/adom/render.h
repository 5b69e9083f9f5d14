// SPDX-License-Identifier: Apache-2.0
#pragma once
// A ray-cast depth camera over the truth: every pixel's depth is the exact ray-box (or ground, or
// wall) distance, plus optional noise that grows with range as a Kinect's does.

#include <cstdint>
#include <optional>

#include "adom/camera.h"
#include "adom/markers.h"
#include "adom/scene.h"

namespace adom {

inline constexpr double kKinectDepthNoise = 1.425e-3;  // 1/m: sigma = k z^2 (Khoshelham 2012)

struct RenderOptions {
  double depth_noise = 0.0;  // k in sigma = k z^2, 1/m; 0 renders exact depth
  uint64_t noise_seed = 1;
  double max_range = 10.0;  // m along the optical axis; farther surfaces give no return
  // Illustration colours for people (adom render): a distinct pastel per box, `highlight` in
  // red; otherwise the sensor's view, neutral boxes carrying their marker rectangles.
  bool illustration = false;
  std::optional<int> highlight;
};

/// Renders `scene` as the camera sees it. `markers` may be null (no rectangles drawn).
/// The pale colour `adom render` gives the box at `index` (a palette hue, lightened).
Rgb illustration_colour(int index);

Frame render_frame(const Scene& scene, const CameraModel& camera, const DimensionTable* markers,
                   const RenderOptions& options = {});

/// Which box each pixel sees (its id; 0 for the ground, a wall or nothing): the truth behind a
/// frame, for pictures and tests.
std::vector<int> render_ids(const Scene& scene, const CameraModel& camera, double max_range = 10.0);

/// The camera the partial and perceived modes use: at `eye` (default_viewpoint when empty),
/// looking at the centre of the scene's bounds, with the given intrinsics.
Result<CameraModel> scene_camera(const Scene& scene, const std::optional<Eigen::Vector3d>& eye,
                                 const Intrinsics& intrinsics = {});

}  // namespace adom
