// SPDX-License-Identifier: Apache-2.0
// An example camera driver plug-in: a "device" that always shows one marked box, rendered with
// adom's simulated camera. A real driver would open its sensor in `open` (a device path from the
// settings), register intrinsics and X_WC from its calibration, and fill Frames in `grab`.
//
// Build it like top_first.cc (headers only, -fPIC -shared) and start adom-server with
// --plugin-dir; then CreateSession with rig.driver {camera: "one_box", arm: "replay", table: ..}.

#include "adom/render.h"
#include "adom/rig_drivers.h"

namespace {

// The box the camera shows: 0.4 x 0.3 x 0.2 m, id 1, marked with palette colour 0 on +x.
adom::Scene one_box() {
  adom::Box b;
  b.id = 1;
  b.size = {0.4, 0.3, 0.2};
  b.position = {0, 0, 0.1};
  adom::Scene s;
  s.boxes.push_back(b);
  return s;
}

class OneBoxCamera final : public adom::Camera {
 public:
  explicit OneBoxCamera(adom::CameraModel model) : model_(model) {}
  adom::CameraModel model() const override { return model_; }
  adom::Result<adom::Frame> grab() override {
    adom::DimensionTable table;
    table.codes.push_back({1, adom::palette_colour(0), {0.4, 0.3, 0.2}, 2300.0, 0});
    return adom::render_frame(one_box(), model_, &table);
  }

 private:
  adom::CameraModel model_;
};

}  // namespace

ADOM_RIG_DRIVER_PLUGIN(drivers) {
  (void)drivers.cameras.add(
      {"one_box", "example: always shows one box marked on +x (settings: none)",
       [](const adom::DriverSettings& settings) -> adom::Result<std::unique_ptr<adom::Camera>> {
         if (!settings.empty()) return adom::Error{"the one_box camera takes no settings"};
         auto model = adom::scene_camera(one_box(), Eigen::Vector3d(1.5, 0.3, 0.6));
         if (!model) return model.failure();
         return std::unique_ptr<adom::Camera>(new OneBoxCamera(*model));
       }});
}
