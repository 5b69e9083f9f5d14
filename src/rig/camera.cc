// SPDX-License-Identifier: Apache-2.0
#include "adom/camera.h"

#include <cmath>

#include "adom/observation.h"
#include "adom/render.h"

namespace adom {

std::string Intrinsics::invalid_reason() const {
  if (width < 1 || height < 1 || width > 8192 || height > 8192)
    return "the image size must be 1-8192 pixels each way, not " + std::to_string(width) + "x" +
           std::to_string(height);
  if (!(std::isfinite(fx) && std::isfinite(fy) && fx > 0 && fy > 0))
    return "the focal lengths fx, fy must be finite and > 0 pixels";
  if (!(std::isfinite(cx) && std::isfinite(cy))) return "the principal point cx, cy must be finite";
  return "";
}

Eigen::Vector3d CameraModel::ray(double u, double v) const {
  return {(u - intrinsics.cx) / intrinsics.fx, (v - intrinsics.cy) / intrinsics.fy, 1.0};
}

Eigen::Vector3d CameraModel::back_project(double u, double v, double depth) const {
  return X_WC * (depth * ray(u, v));
}

Result<Eigen::Isometry3d> look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target) {
  if (!eye.allFinite() || !target.allFinite()) return Error{"the camera pose must be finite"};
  const Eigen::Vector3d z = target - eye;
  if (z.norm() < 1e-9) return Error{"the camera cannot look at its own position"};
  const Eigen::Vector3d forward = z.normalized();
  // Image x (right) is horizontal; image y (down) then has a negative world z component.
  const Eigen::Vector3d right = forward.cross(Eigen::Vector3d::UnitZ());
  if (right.norm() < 1e-9) return Error{"the camera cannot look straight up or down"};
  const Eigen::Vector3d x = right.normalized();
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  X_WC.linear().col(0) = x;
  X_WC.linear().col(1) = forward.cross(x);
  X_WC.linear().col(2) = forward;
  X_WC.translation() = eye;
  return X_WC;
}

std::string Frame::invalid_reason(const Intrinsics& intrinsics) const {
  if (width != intrinsics.width || height != intrinsics.height)
    return "the frame is " + std::to_string(width) + "x" + std::to_string(height) +
           " but the camera's intrinsics are " + std::to_string(intrinsics.width) + "x" +
           std::to_string(intrinsics.height);
  const size_t pixels = static_cast<size_t>(width) * static_cast<size_t>(height);
  if (rgb.size() != 3 * pixels) return "the colour image does not hold 3 bytes per pixel";
  if (depth.size() != pixels) return "the depth image does not hold one value per pixel";
  bool any = false;
  for (float d : depth) {
    if (!std::isfinite(d) || d < 0) return "the depth image holds a negative or non-finite value";
    any = any || d > 0;
  }
  if (!any) return "the depth image is empty (no pixel has a depth)";
  return "";
}

Result<CameraModel> scene_camera(const Scene& scene, const std::optional<Eigen::Vector3d>& eye,
                                 const Intrinsics& intrinsics) {
  if (auto e = intrinsics.invalid_reason(); !e.empty()) return Error{e};
  const Eigen::Vector3d target =
      scene.boxes.empty() ? Eigen::Vector3d::Zero() : Eigen::Vector3d(scene.bounds().center());
  const Eigen::Vector3d at = eye.value_or(default_viewpoint(scene));
  if (auto e = invalid_viewpoint_reason(scene, at); !e.empty()) return Error{e};
  auto pose = look_at(at, target);
  if (!pose) return pose.failure();
  return CameraModel{intrinsics, *pose};
}

}  // namespace adom
