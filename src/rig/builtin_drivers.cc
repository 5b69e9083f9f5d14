// SPDX-License-Identifier: Apache-2.0
#include "adom/pile.h"
#include "adom/rig_drivers.h"
#include "rig/kinect_camera.h"

namespace adom {

Result<bool> add_driver_setting(const std::string& text, DriverSettings& settings) {
  const size_t eq = text.find('=');
  if (eq == 0 || eq == std::string::npos) return Error{"takes key=value, not '" + text + "'"};
  settings[text.substr(0, eq)] = text.substr(eq + 1);
  return true;
}

// The server's recorded frames go through RecordedRig, which confines them to --recordings-dir;
// a built-in camera takes no file path from a client (the kinect's settings are values, and a
// fakenect replay is the server's FAKENECT_PATH).
RigDrivers builtin_rig_drivers() {
  RigDrivers d;
  (void)d.arms.add(
      {"replay", "an arm for recorded frames: every removal succeeds",
       [](const DriverSettings&) -> Result<std::unique_ptr<Arm>> { return replay_arm(); }});
  (void)d.cameras.add(
      {"kinect",
       "Kinect v1 on libfreenect (settings: pose=x,y,z,qw,qx,qy,qz or eye=,target=; index or "
       "serial; depth=registered|disparity; fx, fy, cx, cy; timeout)",
       open_kinect_camera});
  return d;
}

}  // namespace adom
