// SPDX-License-Identifier: Apache-2.0
// Partial knowledge's unknown space: a point is unknown when it lies behind the first surface
// the camera's ray towards it meets (a depth image of the truth), or outside the image, unless
// it is inside a box the camera recognised.
#include <algorithm>
#include <cmath>
#include <mutex>

#include "adom/unknown_space.h"
#include "observe/inside_boxes.h"

namespace adom {
namespace {

class ShadowSpace final : public UnknownSpace {
 public:
  ShadowSpace(const Frame& frame, const CameraModel& camera, std::vector<Box> known,
              const UnknownOptions& options)
      : depth_(frame.depth),
        width_(frame.width),
        height_(frame.height),
        camera_(camera),
        X_CW_(camera.X_WC.inverse()),
        known_(std::move(known)),
        resolution_(options.resolution.value_or(kDefaultShadowResolution)),
        region_(unknown_region(known_, options)),
        near_(known_, region_, resolution_, options.margin) {}

  bool unknown(const Eigen::Vector3d& p) const override {
    if (!near_.contains(p) || inside_any(known_, p, 0.5 * resolution_)) return false;
    const Eigen::Vector3d c = X_CW_ * p;
    if (c.z() <= 0.0) return true;  // behind the camera: never seen
    const Intrinsics& k = camera_.intrinsics;
    const double u = k.fx * c.x() / c.z() + k.cx, v = k.fy * c.y() / c.z() + k.cy;
    if (!(u >= 0 && v >= 0 && u <= width_ - 1 && v <= height_ - 1)) return true;
    // The nearest surface among the four pixels around the projection: near a silhouette a
    // point behind the nearer surface is taken as unseen (the cautious side).
    double nearest = INFINITY;
    const int u0 = static_cast<int>(u), v0 = static_cast<int>(v);
    for (int dv = 0; dv <= 1; ++dv)
      for (int du = 0; du <= 1; ++du) {
        const int uu = std::min(u0 + du, width_ - 1), vv = std::min(v0 + dv, height_ - 1);
        const float d = depth_[static_cast<size_t>(vv) * width_ + uu];
        if (d > 0) nearest = std::min(nearest, static_cast<double>(d));
      }
    return c.z() > nearest + 0.5 * resolution_;
  }
  double resolution() const override { return resolution_; }
  Eigen::AlignedBox3d region() const override { return region_; }
  const std::vector<Eigen::Vector3d>& unrecognised_surface() const override {
    std::call_once(surface_once_, [this] { surface_ = find_unrecognised_surface(); });
    return surface_;
  }

 private:
  // Every pixel's surface point, one a cell: the depth is exact, so a point a quarter cell
  // from a known box or the ground is theirs.
  std::vector<Eigen::Vector3d> find_unrecognised_surface() const {
    std::vector<Eigen::Vector3d> out;
    if (region_.isEmpty()) return out;
    std::vector<uint8_t> visited(near_.size(), 0);
    const double own = 0.25 * resolution_;
    for (int v = 0; v < height_; ++v)
      for (int u = 0; u < width_; ++u) {
        const float d = depth_[static_cast<size_t>(v) * width_ + u];
        if (!(d > 0.0f)) continue;
        const Eigen::Vector3d p = camera_.back_project(u, v, d);
        if (!near_.contains(p) || p.z() < own) continue;
        const size_t cell = near_.cell(p);
        if (visited[cell]) continue;
        visited[cell] = 1;
        if (!inside_any(known_, p, own)) out.push_back(p);
      }
    return out;
  }

  std::vector<float> depth_;
  int width_, height_;
  CameraModel camera_;
  Eigen::Isometry3d X_CW_;
  std::vector<Box> known_;
  double resolution_;
  Eigen::AlignedBox3d region_;
  Neighbourhood near_;
  mutable std::once_flag surface_once_;
  mutable std::vector<Eigen::Vector3d> surface_;
};

}  // namespace

Result<CameraModel> covering_camera(const Eigen::Vector3d& eye, const Eigen::AlignedBox3d& region,
                                    double resolution) {
  auto X_WC = look_at(eye, region.center());
  if (!X_WC) return X_WC.failure();
  const Eigen::Isometry3d X_CW = X_WC->inverse();
  // The region's corners in normalised image coordinates; corners beside or behind the camera
  // widen the view to +-56 deg.
  double far = 0.0, x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d c = X_CW * region.corner(static_cast<Eigen::AlignedBox3d::CornerType>(i));
    far = std::max(far, c.norm());
    const double z = std::max(c.z(), 1e-9);
    const double x = std::clamp(c.x() / z, -1.5, 1.5), y = std::clamp(c.y() / z, -1.5, 1.5);
    x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
  }
  // A pixel per cell at the far end of the region (finer near), at most 512 pixels a side.
  const double f = std::min(far / resolution, 512.0 / std::max(x1 - x0, y1 - y0));
  CameraModel camera;
  camera.X_WC = *X_WC;
  camera.intrinsics.fx = camera.intrinsics.fy = f;
  camera.intrinsics.cx = -f * x0;
  camera.intrinsics.cy = -f * y0;
  camera.intrinsics.width = std::max(2, static_cast<int>(std::ceil(f * (x1 - x0))) + 1);
  camera.intrinsics.height = std::max(2, static_cast<int>(std::ceil(f * (y1 - y0))) + 1);
  return camera;
}

std::shared_ptr<const UnknownSpace> shadow_space(const Frame& depth, const CameraModel& camera,
                                                 const std::vector<Box>& known,
                                                 const UnknownOptions& options) {
  return std::make_shared<ShadowSpace>(depth, camera, known, options);
}

}  // namespace adom
