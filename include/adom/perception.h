// SPDX-License-Identifier: Apache-2.0
#pragma once
// Boxes from one registered colour + depth frame (the paper's Section V-B): segment each code
// colour, back-project its pixels, fit a plane by SVD, take the rectangle's in-plane principal
// axes, and place the box behind its marker with the dimension table's size. Boxes whose
// marker is not seen are not perceived.

#include <cstdint>
#include <vector>

#include "adom/camera.h"
#include "adom/markers.h"
#include "adom/pose_refinement.h"
#include "adom/result.h"
#include "adom/scene.h"

namespace adom {

/// PerceptionOptions::uncertainty_pixels unless told otherwise (docs/unknown-space.md).
inline constexpr double kDefaultUncertaintyPixels = 30.0;

struct PerceptionOptions {
  int hue_tolerance = 2;  // OpenCV hue units (2 deg each); palette hues are 6 apart
  int min_saturation = 128;
  int min_value = 40;    // darker pixels' hue is too coarse to trust
  int min_pixels = 30;   // a marker seen by fewer pixels is not seen
  double inflate = 1.0;  // perceived sizes are the table's times this (the paper's > 1 option)
  double contact_tolerance = 0.01;  // m: perceived poses are off by millimetres to centimetres
  // A box seen by n marker pixels may lie up to (3 plane rms + half diagonal * min(1,
  // uncertainty_pixels / n)) from where it is perceived; contacts within that are kept as
  // uncertain (docs/unknown-space.md). 0: poses are taken as exact.
  double uncertainty_pixels = kDefaultUncertaintyPixels;
  // Perceived poses pushed out of each other and lowered onto what lies just below them before
  // contacts are inferred (pose_refinement.h).
  bool refine_poses = false;
  RefineOptions refine;
  std::string invalid_reason() const;
};

struct PerceivedBox {
  Box box;               // pose estimated, size and density from the table (inflated)
  int pixels = 0;        // marker pixels used
  double plane_rms = 0;  // m, the points' distance from their fitted plane
};

struct Perception {
  std::vector<PerceivedBox> boxes;
  std::vector<int> unseen;     // table ids whose marker was not seen
  std::vector<int16_t> label;  // per pixel: index into the table's codes, -1 for none
};

/// Fails with a sentence on a frame that does not fit the camera (size, buffers, no depth) or an
/// invalid table or options.
Result<Perception> perceive(const Frame& frame, const CameraModel& camera,
                            const DimensionTable& table, const PerceptionOptions& options = {});

/// The frame dimmed, with each perceived marker's pixels in its code colour and its id written
/// beside it: what the segmentation saw; below the frame a strip lists the boxes not seen. RGB,
/// the frame's width, its height plus the strip's (size / (3 width) rows).
std::vector<uint8_t> segmentation_overlay(const Frame& frame, const CameraModel& camera,
                                          const DimensionTable& table,
                                          const Perception& perception);

/// Orientation error between a box and an estimate of its pose, deg: the smallest rotation
/// taking one to the other, over the box's symmetries (edges equal within 1 mm are
/// interchangeable), since a box looks the same under them.
double box_orientation_error(const Box& truth, const Eigen::Quaterniond& estimate);

}  // namespace adom
