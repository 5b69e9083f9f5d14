// SPDX-License-Identifier: Apache-2.0
#pragma once
// A pinhole depth camera: what a frame is and how its pixels map to rays. Frame conventions
// (docs/hardware.md): the camera frame C is OpenCV's, x right, y down, z along the optical axis;
// X_WC maps camera-frame points to world points; pixel (u, v) is column u, row v, and its centre
// is at integer (u, v), so the ray through it is ((u - cx) / fx, (v - cy) / fy, 1) in C. Depth is
// the z coordinate in C (not the range along the ray), in m, 0 where nothing was measured, as
// Kinect-style sensors and the TUM RGB-D format report it.

#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "adom/result.h"
#include "adom/stop.h"

namespace adom {

/// The defaults are the TUM RGB-D benchmark's nominal Kinect: 640x480, 62.7 x 49.1 deg.
struct Intrinsics {
  int width = 640, height = 480;  // pixels
  double fx = 525.0, fy = 525.0;  // focal lengths, pixels
  double cx = 319.5, cy = 239.5;  // principal point, pixels
  std::string invalid_reason() const;
};

struct CameraModel {
  Intrinsics intrinsics;
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();

  Eigen::Vector3d position() const { return X_WC.translation(); }
  /// The ray through pixel (u, v) in the camera frame, scaled to z = 1.
  Eigen::Vector3d ray(double u, double v) const;
  /// The world point seen at pixel (u, v) with depth `depth`.
  Eigen::Vector3d back_project(double u, double v, double depth) const;
};

/// The camera at `eye` looking at `target`, image rows pointing down the world's z as far as
/// the view allows. Fails when eye and target coincide or the view is straight up or down.
Result<Eigen::Isometry3d> look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target);

/// A registered colour and depth image pair.
struct Frame {
  int width = 0, height = 0;
  std::vector<uint8_t> rgb;  // width * height * 3, row-major, R G B
  std::vector<float> depth;  // width * height, m along the optical axis; 0: no return
  double timestamp = 0.0;    // s

  /// Why this frame cannot be used with `intrinsics`, empty when it can.
  std::string invalid_reason(const Intrinsics& intrinsics) const;
};

/// A camera driver: simulated, recorded frames, or a real sensor (docs/hardware.md).
class Camera {
 public:
  virtual ~Camera() = default;
  virtual CameraModel model() const = 0;
  /// The next frame; an Error (kUnavailable when the device is gone) when there is none.
  virtual Result<Frame> grab() = 0;

  /// The condition the next grabs poll while they wait or decode (a driver that returns at once
  /// may ignore it); a stopped grab fails with kUnavailable.
  void stop_when(StopCondition stop) { stop_ = std::move(stop); }

 protected:
  const StopCondition& stop_condition() const { return stop_; }

 private:
  StopCondition stop_;
};

}  // namespace adom
