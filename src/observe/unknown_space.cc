// SPDX-License-Identifier: Apache-2.0
// What every UnknownSpace shares: its cells on a grid over the region, and the unknown room
// beside a box's face, both from the one point query.
#include "adom/unknown_space.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <mutex>

#include "observe/inside_boxes.h"

namespace adom {

std::vector<Eigen::Vector3d> UnknownSpace::cells() const {
  const double r = resolution();
  const Eigen::AlignedBox3d box = region();
  const Eigen::Vector3d extent = box.sizes() / r;
  const int nx = static_cast<int>(std::ceil(extent.x()));
  const int ny = static_cast<int>(std::ceil(extent.y()));
  const int nz = static_cast<int>(std::ceil(extent.z()));
  std::vector<Eigen::Vector3d> out;
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j)
      for (int k = 0; k < nz; ++k) {
        const Eigen::Vector3d c = box.min() + r * Eigen::Vector3d(i + 0.5, j + 0.5, k + 0.5);
        if (unknown(c)) out.push_back(c);
      }
  return out;
}

double UnknownSpace::volume() const { return cells().size() * std::pow(resolution(), 3); }

Eigen::Vector3d face_normal(const Box& box, int face) {
  const double sign = face % 2 == 0 ? 1.0 : -1.0;
  return sign * box.rotation().col(face / 2);
}

namespace {

// The sample points of unknown_beside: a grid over the face (cells no finer than the map's, at
// most 8 per edge) and through the slab (at most 4 layers), enough to tell a sliver from room
// for a box. Calls `visit` with each point; returns how many there are.
template <typename Visit>
int sample_beside(const UnknownSpace& unknown, const Box& box, int face, double depth,
                  Visit visit) {
  const int axis = face / 2, a = (axis + 1) % 3, b = (axis + 2) % 3;
  const Eigen::Matrix3d R = box.rotation();
  const Eigen::Vector3d h = box.half_size(), n = face_normal(box, face);
  const double r = unknown.resolution();
  auto count = [&](double length) {
    return std::clamp(static_cast<int>(std::ceil(length / r)), 1, 8);
  };
  const int na = count(2 * h[a]), nb = count(2 * h[b]), nd = std::clamp(count(depth), 1, 4);
  for (int i = 0; i < na; ++i)
    for (int j = 0; j < nb; ++j)
      for (int k = 0; k < nd; ++k) {
        const double sa = -h[a] + 2 * h[a] * (i + 0.5) / na;
        const double sb = -h[b] + 2 * h[b] * (j + 0.5) / nb;
        const Eigen::Vector3d on_face = box.position + h[axis] * n + sa * R.col(a) + sb * R.col(b);
        visit(on_face + depth * (k + 0.5) / nd * n);
      }
  return na * nb * nd;
}

class SeenByNone final : public UnknownSpace {
 public:
  explicit SeenByNone(std::vector<std::shared_ptr<const UnknownSpace>> views)
      : views_(std::move(views)) {}
  bool unknown(const Eigen::Vector3d& p) const override {
    return std::all_of(views_.begin(), views_.end(), [&](const auto& v) { return v->unknown(p); });
  }
  double resolution() const override { return views_.front()->resolution(); }
  Eigen::AlignedBox3d region() const override { return views_.front()->region(); }
  // What any view saw and did not recognise.
  const std::vector<Eigen::Vector3d>& unrecognised_surface() const override {
    std::call_once(surface_once_, [this] {
      for (const auto& v : views_) {
        const std::vector<Eigen::Vector3d>& s = v->unrecognised_surface();
        surface_.insert(surface_.end(), s.begin(), s.end());
      }
    });
    return surface_;
  }

 private:
  std::vector<std::shared_ptr<const UnknownSpace>> views_;
  mutable std::once_flag surface_once_;
  mutable std::vector<Eigen::Vector3d> surface_;
};

}  // namespace

double unknown_beside(const UnknownSpace& unknown, const Box& box, int face, double depth) {
  int hits = 0;
  const int samples = sample_beside(unknown, box, face, depth,
                                    [&](const Eigen::Vector3d& p) { hits += unknown.unknown(p); });
  const int axis = face / 2;
  const Eigen::Vector3d h = box.half_size();
  return 4 * h[(axis + 1) % 3] * h[(axis + 2) % 3] * depth * hits / samples;
}

std::vector<Eigen::Vector3d> unknown_points_beside(const UnknownSpace& unknown, const Box& box,
                                                   int face, double depth) {
  std::vector<Eigen::Vector3d> out;
  sample_beside(unknown, box, face, depth, [&](const Eigen::Vector3d& p) {
    if (unknown.unknown(p)) out.push_back(p);
  });
  return out;
}

std::shared_ptr<const UnknownSpace> seen_by_none(
    std::vector<std::shared_ptr<const UnknownSpace>> views) {
  if (views.size() == 1) return views.front();
  return std::make_shared<SeenByNone>(std::move(views));
}

std::string UnknownOptions::invalid_reason() const {
  if (resolution && !(*resolution >= kMinUnknownResolution && *resolution <= kMaxUnknownResolution))
    return "the unknown-space resolution must be in [0.005, 0.1] m";
  if (!(margin >= 0.0 && margin <= 5.0)) return "the unknown-space margin must be in [0, 5] m";
  if (stride < 1 || stride > 64) return "the unknown-space pixel stride must be in [1, 64]";
  return "";
}

Eigen::AlignedBox3d unknown_region(const std::vector<Box>& known, const UnknownOptions& options) {
  Eigen::AlignedBox3d box;
  for (const Box& b : known)
    for (const Eigen::Vector3d& c : b.corners()) box.extend(c);
  if (box.isEmpty()) return box;
  box.min() -= Eigen::Vector3d::Constant(options.margin);
  box.max() += Eigen::Vector3d::Constant(options.margin);
  box.min().z() = 0.0;
  return box;
}

std::string unknown_region_too_large(const Eigen::AlignedBox3d& region, double resolution,
                                     long max_cells) {
  if (region.isEmpty()) return "";
  const Eigen::Vector3d n = (region.sizes() / resolution).array().ceil();
  const double cells = n.x() * n.y() * n.z();
  if (cells <= static_cast<double>(max_cells)) return "";
  char why[320];
  std::snprintf(why, sizeof why,
                "the unknown space around the observed boxes (%.3g x %.3g x %.3g m) would need "
                "%.3g cells of %g m, more than the %ld adom maps (docs/limits.md): ask for a "
                "coarser unknown_resolution",
                region.sizes().x(), region.sizes().y(), region.sizes().z(), cells, resolution,
                max_cells);
  return why;
}

bool inside_any(const std::vector<Box>& boxes, const Eigen::Vector3d& p, double inflate) {
  return std::any_of(boxes.begin(), boxes.end(), [&](const Box& b) {
    // Outside the sphere around the grown box: outside it (no rotation to build).
    const double reach = b.half_size().norm() + std::sqrt(3.0) * std::max(inflate, 0.0);
    if ((p - b.position).squaredNorm() > reach * reach) return false;
    const Eigen::Vector3d local = b.rotation().transpose() * (p - b.position);
    return (local.cwiseAbs() - b.half_size()).maxCoeff() < inflate;
  });
}

Neighbourhood::Neighbourhood(const std::vector<Box>& boxes, const Eigen::AlignedBox3d& region,
                             double resolution, double margin)
    : region_(region), resolution_(resolution) {
  if (region.isEmpty()) return;
  const Eigen::Vector3d n = (region.sizes() / resolution).array().ceil();
  nx_ = static_cast<int>(n.x()), ny_ = static_cast<int>(n.y()), nz_ = static_cast<int>(n.z());
  near_.assign(static_cast<size_t>(nx_) * ny_ * nz_, 0);
  for (const Box& b : boxes) {
    // The box's axis-aligned bounds grown by the margin: a row of cells is one fill.
    const Eigen::Vector3d reach = b.rotation().cwiseAbs() * b.half_size();
    const Eigen::Vector3d grow = Eigen::Vector3d::Constant(margin);
    const Eigen::Vector3d lo = (b.position - reach - grow - region.min()) / resolution;
    const Eigen::Vector3d hi = (b.position + reach + grow - region.min()) / resolution;
    auto first = [](double x) { return std::max(0, static_cast<int>(std::floor(x))); };
    auto last = [](double x, int n) { return std::min(n, static_cast<int>(std::ceil(x))); };
    const int i0 = first(lo.x()), i1 = last(hi.x(), nx_);
    if (i0 >= i1) continue;
    for (int k = first(lo.z()); k < last(hi.z(), nz_); ++k)
      for (int j = first(lo.y()); j < last(hi.y(), ny_); ++j) {
        uint8_t* row = &near_[(static_cast<size_t>(k) * ny_ + j) * nx_];
        std::fill(row + i0, row + i1, uint8_t{1});
      }
  }
}

size_t Neighbourhood::cell(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d g = (p - region_.min()) / resolution_;
  const int i = std::min(nx_ - 1, static_cast<int>(g.x()));
  const int j = std::min(ny_ - 1, static_cast<int>(g.y()));
  const int k = std::min(nz_ - 1, static_cast<int>(g.z()));
  return (static_cast<size_t>(k) * ny_ + j) * nx_ + i;
}

bool Neighbourhood::contains(const Eigen::Vector3d& p) const {
  return region_.contains(p) && near_[cell(p)] != 0;
}

}  // namespace adom
