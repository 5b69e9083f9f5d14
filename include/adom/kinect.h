// SPDX-License-Identifier: Apache-2.0
#pragma once
// The Kinect v1 as adom reads it (docs/hardware.md, "Kinect"): its 11-bit disparity and the
// depth it stands for, and fakenect's dump folders, which libfreenect's fakenect replays through
// the same API as a device. A dump is INDEX.txt naming one file per line, each a one-line PGM
// (depth, "d-TIME-TICKS-*.pgm": 640x480 little-endian uint16 disparity) or PPM (colour,
// "r-TIME-TICKS-*.ppm": 640x480 RGB) header followed by the raw bytes; TIME is seconds (fakenect
// sleeps to keep the recorded gaps), TICKS the device's 60 MHz frame clock.

#include <cstdint>
#include <string>

#include "adom/camera.h"
#include "adom/result.h"
#include "adom/rig_drivers.h"

namespace adom {

inline constexpr int kKinectWidth = 640, kKinectHeight = 480;
inline constexpr uint16_t kKinectNoDisparity = 2047;  // libfreenect's "no return"
inline constexpr double kKinectClockHz = 60e6;        // the frame timestamps' clock

/// Depth (m) of an 11-bit disparity, 1 / (a + b raw) with Nicolas Burrus's calibration of the
/// Kinect v1 (a = 3.3309495161, b = -0.0030711016); 0 for "no return" and for values past the
/// sensor's range (0.4-10 m).
float kinect_depth(uint16_t disparity);
/// The disparity whose depth is nearest `depth` (m); kKinectNoDisparity for 0 or out of range.
uint16_t kinect_disparity(float depth);
/// The largest gap between `depth` and kinect_depth(kinect_disparity(depth)): half the distance
/// between the two disparity levels around it, about 1.5e-3 z^2 (3.5 mm at 1.5 m).
double kinect_depth_error(double depth);

/// The kinect driver's settings that place it as `camera`: fx, fy, cx, cy and
/// pose=x,y,z,qw,qx,qy,qz, each to full double precision (the driver reads back the same model).
DriverSettings kinect_placement(const CameraModel& camera);

/// Writes `frame` (640x480) as the next depth and colour pair of a fakenect dump in `folder`
/// (created if need be), appending to its INDEX.txt; `index` numbers the pair (TIME = timestamp,
/// TICKS = timestamp at 60 MHz).
Result<bool> write_fakenect_frame(const std::string& folder, const Frame& frame, int index);

/// Checks a dump whole before fakenect reads it (fakenect ends the process on a missing
/// INDEX.txt and reads past a short file): every listed file exists, is 640x480 and holds its
/// bytes, and there is at least one depth and one colour frame. Returns the number of pairs.
Result<int> check_fakenect_dump(const std::string& folder);

}  // namespace adom
