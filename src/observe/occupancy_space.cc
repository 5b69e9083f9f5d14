// SPDX-License-Identifier: Apache-2.0
// Perceived knowledge's unknown space: an OctoMap occupancy octree of the depth frames. Every
// kept pixel's ray, clipped to the region, frees the cells it crosses and occupies the cell its
// point falls in; cells no ray reached are unknown, and so are occupied cells that neither a
// perceived box nor the ground explains (a surface of a box perception did not find).
#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <mutex>

#include "adom/unknown_space.h"
#include "observe/inside_boxes.h"

namespace adom {
namespace {

octomap::point3d to_octomap(const Eigen::Vector3d& p) {
  return {static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())};
}

// The part [t0, t1] of the segment a + t (b - a), t in [0, 1], inside `box`; false if none.
bool clip(const Eigen::AlignedBox3d& box, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
          double& t0, double& t1) {
  t0 = 0.0, t1 = 1.0;
  const Eigen::Vector3d d = b - a;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(d[k]) < 1e-12) {
      if (a[k] < box.min()[k] || a[k] > box.max()[k]) return false;
      continue;
    }
    double lo = (box.min()[k] - a[k]) / d[k], hi = (box.max()[k] - a[k]) / d[k];
    if (lo > hi) std::swap(lo, hi);
    t0 = std::max(t0, lo), t1 = std::min(t1, hi);
    if (t0 > t1) return false;
  }
  return true;
}

class OccupancySpace final : public UnknownSpace {
 public:
  OccupancySpace(const std::vector<View>& views, std::vector<Box> known,
                 const UnknownOptions& options)
      : tree_(options.resolution.value_or(kDefaultOccupancyResolution)),
        known_(std::move(known)),
        resolution_(tree_.getResolution()),
        region_(unknown_region(known_, options)),
        near_(known_, region_, resolution_, options.margin) {
    if (region_.isEmpty()) return;
    // Inserted: a cell more all round, so that every cell a query can fall in is in the map
    // (the map's grid and the neighbourhood's are not aligned).
    Eigen::AlignedBox3d grown = region_;
    grown.min() -= Eigen::Vector3d::Constant(resolution_);
    grown.max() += Eigen::Vector3d::Constant(resolution_);
    const Neighbourhood inserted(known_, grown, resolution_, options.margin + resolution_);
    for (const View& view : views)
      if (!insert(view, options, grown, inserted)) return;
    tree_.updateInnerOccupancy();
    complete_ = true;
  }
  /// False when the options' stop came before every view was in the map.
  bool complete() const { return complete_ || region_.isEmpty(); }

  bool unknown(const Eigen::Vector3d& p) const override {
    if (!near_.contains(p) || inside_any(known_, p, 0.5 * resolution_)) return false;
    octomap::OcTreeKey key;
    if (!tree_.coordToKeyChecked(to_octomap(p), key)) return true;
    const octomap::OcTreeNode* node = tree_.search(key);
    if (!node) return true;
    if (!tree_.isNodeOccupied(node)) return false;
    // An occupied cell is a seen surface. The surface in it lies within half a cell diagonal of
    // its centre: if a known box or the ground is that close, the cell is theirs.
    const octomap::point3d c = tree_.keyToCoord(key);
    const Eigen::Vector3d centre(c.x(), c.y(), c.z());
    return centre.z() > resolution_ && !inside_any(known_, centre, resolution_);
  }
  double resolution() const override { return resolution_; }
  Eigen::AlignedBox3d region() const override { return region_; }
  // The occupied cells that unknown() calls unknown: seen, and no known box explains them.
  const std::vector<Eigen::Vector3d>& unrecognised_surface() const override {
    std::call_once(surface_once_, [this] {
      for (auto it = tree_.begin_leafs(), end = tree_.end_leafs(); it != end; ++it) {
        if (!tree_.isNodeOccupied(*it)) continue;
        const Eigen::Vector3d c(it.getX(), it.getY(), it.getZ());
        if (it.getSize() <= 1.5 * resolution_ && unknown(c)) surface_.push_back(c);
      }
    });
    return surface_;
  }

 private:
  // False if `options.stop` came first (the map is then incomplete).
  bool insert(const View& view, const UnknownOptions& options, const Eigen::AlignedBox3d& region,
              const Neighbourhood& inserted) {
    const int stride = options.stride;
    const Frame& frame = *view.frame;
    const Eigen::Vector3d eye = view.camera.position();
    // What this view saw of each cell of the region, on a dense grid (hashing every cell of
    // every ray costs several times more): 0 nothing, 1 a ray crossed it, 2 a ray ended in it.
    octomap::OcTreeKey lo, hi;
    if (!tree_.coordToKeyChecked(to_octomap(region.min()), lo) ||
        !tree_.coordToKeyChecked(to_octomap(region.max()), hi))
      return true;
    const int nx = hi[0] - lo[0] + 1, ny = hi[1] - lo[1] + 1, nz = hi[2] - lo[2] + 1;
    std::vector<uint8_t> seen(static_cast<size_t>(nx) * ny * nz, 0);
    auto cell = [&](const octomap::OcTreeKey& k) -> uint8_t* {
      const int i = k[0] - lo[0], j = k[1] - lo[1], l = k[2] - lo[2];
      if (i < 0 || j < 0 || l < 0 || i >= nx || j >= ny || l >= nz) return nullptr;
      return &seen[(static_cast<size_t>(l) * ny + j) * nx + i];
    };
    // Ray bundling: of the rays that leave the region (or end) in the same cell, only the first
    // is cast; the others would cross nearly the same cells.
    std::vector<uint8_t> cast(seen.size(), 0);
    octomap::KeyRay ray;
    for (int v = 0; v < frame.height; v += stride) {
      if (options.stop.should_stop()) return false;
      for (int u = 0; u < frame.width; u += stride) {
        const float depth = frame.depth[static_cast<size_t>(v) * frame.width + u];
        if (!(depth > 0.0f)) continue;  // no return: nothing known along the ray
        const Eigen::Vector3d end = view.camera.back_project(u, v, depth);
        double t0, t1;
        if (!clip(region, eye, end, t0, t1)) continue;
        const Eigen::Vector3d a = eye + t0 * (end - eye), b = eye + t1 * (end - eye);
        octomap::OcTreeKey exit;
        if (!tree_.coordToKeyChecked(to_octomap(b), exit)) continue;
        uint8_t* last = cell(exit);
        if (!last) continue;
        if (t1 >= 1.0) *last = 2;
        uint8_t& done = cast[static_cast<size_t>(last - seen.data())];
        if (done) continue;
        done = 1;
        if (tree_.computeRayKeys(to_octomap(a), to_octomap(b), ray))
          for (const octomap::OcTreeKey& k : ray)
            if (uint8_t* c = cell(k); c && *c == 0) *c = 1;
      }
    }
    // One update per cell and view (ray bundling): a cell some ray ends in is occupied.
    // Inserting a cell costs OctoMap ~0.3 us, ten times a ray step: only cells that can be asked
    // about are inserted.
    for (int l = 0; l < nz; ++l)
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
          const uint8_t c = seen[(static_cast<size_t>(l) * ny + j) * nx + i];
          if (c == 0) continue;
          const octomap::OcTreeKey key(static_cast<octomap::key_type>(lo[0] + i),
                                       static_cast<octomap::key_type>(lo[1] + j),
                                       static_cast<octomap::key_type>(lo[2] + l));
          // Cells outside the known boxes' neighbourhood are never asked about.
          const octomap::point3d centre = tree_.keyToCoord(key);
          if (!inserted.contains({centre.x(), centre.y(), centre.z()})) continue;
          tree_.updateNode(key, c == 2, true);
        }
    return true;
  }

  octomap::OcTree tree_;
  bool complete_ = false;
  std::vector<Box> known_;
  double resolution_;
  Eigen::AlignedBox3d region_;
  Neighbourhood near_;
  mutable std::once_flag surface_once_;
  mutable std::vector<Eigen::Vector3d> surface_;
};

}  // namespace

std::shared_ptr<const UnknownSpace> occupancy_space(const std::vector<View>& views,
                                                    const std::vector<Box>& known,
                                                    const UnknownOptions& options) {
  auto space = std::make_shared<OccupancySpace>(views, known, options);
  if (!space->complete()) return nullptr;
  return space;
}

}  // namespace adom
