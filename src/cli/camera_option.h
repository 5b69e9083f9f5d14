// SPDX-License-Identifier: Apache-2.0
#pragma once
// `--camera NAME [--camera-param key=value]... [--calibration camera.json]`: a camera driver
// (builtin_rig_drivers(): kinect) opened for `adom record` and `adom perceive`.

#include <memory>
#include <string>
#include <vector>

#include "adom/camera.h"

namespace adom::cli {

struct CameraOption {
  std::string name;                 // empty: not given
  std::vector<std::string> params;  // key=value
  std::string calibration;          // camera.json: its intrinsics and pose as settings
};

/// Opens the driver; throws BadInput naming the drivers there are, a malformed parameter or the
/// driver's own refusal.
std::unique_ptr<Camera> open_camera(const CameraOption& option);

}  // namespace adom::cli
