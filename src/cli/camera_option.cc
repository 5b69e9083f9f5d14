// SPDX-License-Identifier: Apache-2.0
#include "cli/camera_option.h"

#include <cstdio>

#include "adom/io/rig_files.h"
#include "adom/rig_drivers.h"
#include "cli/bad_input.h"

namespace adom::cli {
namespace {

std::string number(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

// A calibration file's intrinsics and X_WC in the driver settings' words (given settings win).
void add_calibration(const std::string& path, DriverSettings& settings) {
  const io::CameraFile file = need(io::load_camera_file(path));
  const Intrinsics& k = file.camera.intrinsics;
  const Eigen::Vector3d p = file.camera.X_WC.translation();
  const Eigen::Quaterniond q(file.camera.X_WC.linear());
  settings.emplace("fx", number(k.fx));
  settings.emplace("fy", number(k.fy));
  settings.emplace("cx", number(k.cx));
  settings.emplace("cy", number(k.cy));
  if (!settings.count("eye"))
    settings.emplace("pose", number(p.x()) + "," + number(p.y()) + "," + number(p.z()) + "," +
                                 number(q.w()) + "," + number(q.x()) + "," + number(q.y()) + "," +
                                 number(q.z()));
}

}  // namespace

std::unique_ptr<Camera> open_camera(const CameraOption& option) {
  const RigDrivers drivers = builtin_rig_drivers();
  const CameraDriver* driver = drivers.cameras.find(option.name);
  if (!driver)
    throw BadInput{"--camera: no camera driver " + option.name + " (there are " +
                   drivers.cameras.names() + ")"};
  DriverSettings settings;
  for (const std::string& p : option.params) {
    const size_t eq = p.find('=');
    if (eq == 0 || eq == std::string::npos)
      throw BadInput{"--camera-param takes key=value, not '" + p + "'"};
    settings[p.substr(0, eq)] = p.substr(eq + 1);
  }
  if (!option.calibration.empty()) add_calibration(option.calibration, settings);
  return need(driver->open(settings));
}

}  // namespace adom::cli
