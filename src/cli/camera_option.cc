// SPDX-License-Identifier: Apache-2.0
#include "cli/camera_option.h"

#include "adom/io/rig_files.h"
#include "adom/kinect.h"
#include "adom/quote.h"
#include "adom/rig_drivers.h"
#include "cli/bad_input.h"

namespace adom::cli {

std::unique_ptr<Camera> open_camera(const CameraOption& option) {
  const RigDrivers drivers = builtin_rig_drivers();
  const CameraDriver* driver = drivers.cameras.find(option.name);
  if (!driver)
    throw BadInput{"--camera: no camera driver " + adom::quoted(option.name) +
                   " (this program has: " + drivers.cameras.names() + ")"};
  DriverSettings settings;
  for (const std::string& p : option.params)
    if (auto added = add_driver_setting(p, settings); !added)
      throw BadInput{"--camera-param " + added.error()};
  // The calibration file's intrinsics and pose, where the given settings do not say otherwise.
  if (!option.calibration.empty())
    for (auto& [key, value] :
         kinect_placement(need(io::load_camera_file(option.calibration)).camera))
      if (key != "pose" || !settings.count("eye")) settings.emplace(key, value);
  return need(driver->open(settings));
}

}  // namespace adom::cli
