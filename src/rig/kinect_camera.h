// SPDX-License-Identifier: Apache-2.0
#pragma once
// The Kinect v1 camera driver on libfreenect (docs/hardware.md, "Kinect"). Settings: index or
// serial (which device), depth (registered: libfreenect's depth in mm registered to the colour
// camera; disparity: the 11-bit disparity converted by adom::kinect_depth, the one mode fakenect
// replays), fx/fy/cx/cy (default the nominal 525/525/319.5/239.5), the pose (pose=x,y,z,qw,qx,qy,qz
// or eye=x,y,z with target=x,y,z), timeout (s a grab waits for a frame, default 2).

#include <memory>

#include "adom/camera.h"
#include "adom/rig_drivers.h"

namespace adom {

Result<std::unique_ptr<Camera>> open_kinect_camera(const DriverSettings& settings);

}  // namespace adom
