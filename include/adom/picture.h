// SPDX-License-Identifier: Apache-2.0
#pragma once
// Pictures of piles for people (adom render): an illustration frame with each box's id written
// at its centre and, optionally, an arrow along a removal direction from one box.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "adom/camera.h"
#include "adom/scene.h"

namespace adom {

struct PictureArrow {
  int box = 0;                // drawn from this box's centre
  Eigen::Vector3d direction;  // unit, world
  double length = 0.5;        // m
};

/// The frame's colours (RGB) with the arrow and the ids drawn over them, each id at the centre of
/// the pixels where `ids` (render_ids) shows its box; hidden boxes get no label. A caption, when
/// not empty, goes on a pale strip along the bottom edge.
std::vector<uint8_t> annotated_picture(const Frame& frame, const std::vector<int>& ids,
                                       const CameraModel& camera, const Scene& scene,
                                       const std::optional<PictureArrow>& arrow,
                                       const std::string& caption = "");

/// Tints `rgb` (the picture of `camera`, RGB) where unknown cells (centres, edge `resolution`)
/// lie along a pixel's ray, seen through the boxes: violet, more opaque (up to 60%) the more
/// cells the ray crosses.
void draw_unknown(std::vector<uint8_t>& rgb, const CameraModel& camera,
                  const std::vector<Eigen::Vector3d>& cells, double resolution);

/// The depth frame for a person (RGB): near blue through green and yellow to far red (OpenCV's
/// turbo map) over the pile's depth range, the 2nd to 98th percentile of the returns of `pile`'s
/// pixels (a perception's labels: >= 0 on a box; every return when null), nearer and farther
/// clamped; no return black; a colour bar down the right edge with its ends in metres.
std::vector<uint8_t> depth_picture(const Frame& frame, const std::vector<int16_t>* pile = nullptr);

/// `camera` with its focal lengths scaled and its principal point moved so that the scene's boxes
/// and their shadows straight below fill about `fill` of the image, centred in it (no empty band
/// on one side).
CameraModel framing(const CameraModel& camera, const Scene& scene, double fill = 0.8);

}  // namespace adom
