// SPDX-License-Identifier: Apache-2.0
#pragma once
// The space a sensor has not seen: behind the surfaces a camera saw, inside boxes it did not
// recognise, outside its field of view. Part of every Observation (none in full knowledge), so
// that a selector can tell "empty" from "not seen". docs/unknown-space.md.

#include <Eigen/Geometry>
#include <memory>
#include <optional>
#include <vector>

#include "adom/camera.h"
#include "adom/result.h"
#include "adom/scene.h"
#include "adom/stop.h"

namespace adom {

/// Resolution bounds: finer than 5 mm costs more cells than a 25-box pile is worth; coarser
/// than 10 cm cannot tell one box's side from the next.
inline constexpr double kMinUnknownResolution = 0.005, kMaxUnknownResolution = 0.1;  // m
// Partial knowledge's cells are 2 cm; perceived knowledge's OctoMap is built at 3 cm, where
// inserting a 640x480 frame takes ~75 ms instead of ~280 ms (docs/unknown-space.md).
inline constexpr double kDefaultShadowResolution = 0.02;     // m
inline constexpr double kDefaultOccupancyResolution = 0.03;  // m

class UnknownSpace {
 public:
  virtual ~UnknownSpace() = default;
  /// Whether `p` lies near an observed box (in its axis-aligned bounds grown by the margin),
  /// above the ground, and no sensor has seen it (free, or inside a known box).
  virtual bool unknown(const Eigen::Vector3d& p) const = 0;
  /// Cell edge, m.
  virtual double resolution() const = 0;
  /// Bounds of the space the unknown space is clipped to (the observed boxes grown by the
  /// margin, from the ground up).
  virtual Eigen::AlignedBox3d region() const = 0;
  /// The surfaces a sensor saw that no known box and not the ground explains, at most one point
  /// a cell, in the region: the seen sides of bodies it did not recognise. Computed on the first
  /// call.
  virtual const std::vector<Eigen::Vector3d>& unrecognised_surface() const = 0;

  /// The unknown cells' centres, on the grid of `resolution()` cells filling `region()`.
  std::vector<Eigen::Vector3d> cells() const;
  /// Their volume, m^3.
  double volume() const;
};

/// Which face of a box: 2 * axis + (0 for the + side, 1 for the - side), axes of the box frame.
Eigen::Vector3d face_normal(const Box& box, int face);

/// The unknown volume (m^3) of the slab of thickness `depth` just outside face `face`: how much
/// room an unseen body has to rest against that face.
double unknown_beside(const UnknownSpace& unknown, const Box& box, int face, double depth);
/// The unknown ones of the points that volume is sampled at.
std::vector<Eigen::Vector3d> unknown_points_beside(const UnknownSpace& unknown, const Box& box,
                                                   int face, double depth);

/// Several views of one pile: unknown only where every view is unknown (their resolution and
/// region are the first's).
std::shared_ptr<const UnknownSpace> seen_by_none(
    std::vector<std::shared_ptr<const UnknownSpace>> views);

struct UnknownOptions {
  std::optional<double> resolution;  // m; empty: the knowledge mode's default (above)
  double margin = 0.3;  // m: the unknown space is clipped to this far around observed boxes
  // Perceived: every stride-th pixel of a frame's rows and columns is a ray (then bundled: one
  // per cell the rays leave the region by).
  int stride = 1;
  // Polled per row of a frame's rays: building a map of many frames gives up when the call does
  // (the observation then fails as stopped).
  StopCondition stop;
  std::string invalid_reason() const;
};

/// The region of UnknownOptions around `known` boxes (the ground and up, never below it).
Eigen::AlignedBox3d unknown_region(const std::vector<Box>& known, const UnknownOptions& options);
/// Why a region this size cannot be mapped in cells of `resolution` within `max_cells`
/// (limits.h), or "": checked before any cell is allocated.
std::string unknown_region_too_large(const Eigen::AlignedBox3d& region, double resolution,
                                     long max_cells);

/// A camera at `eye` whose image covers `region`, with a pixel per cell of `resolution` at the
/// region's far end (at most 512 pixels a side).
Result<CameraModel> covering_camera(const Eigen::Vector3d& eye, const Eigen::AlignedBox3d& region,
                                    double resolution);

/// Partial knowledge: the shadows of everything the camera sees (the observed boxes and the
/// boxes it sees but does not recognise) from a depth image `depth` of camera `camera`; the
/// `known` boxes' insides are known.
std::shared_ptr<const UnknownSpace> shadow_space(const Frame& depth, const CameraModel& camera,
                                                 const std::vector<Box>& known,
                                                 const UnknownOptions& options);

/// Perceived knowledge: an OctoMap occupancy map of the frames' points (one or more views), rays
/// inserted from each camera's origin; unknown = no map node, or an occupied node no known
/// box (or the ground) explains. Each view's rays are clipped to the region and bundled (a cell
/// is updated once per view however many rays cross it).
struct View {
  const Frame* frame;
  CameraModel camera;
};
/// Null when `options.stop` came before every view was in the map.
std::shared_ptr<const UnknownSpace> occupancy_space(const std::vector<View>& views,
                                                    const std::vector<Box>& known,
                                                    const UnknownOptions& options);

}  // namespace adom
