// SPDX-License-Identifier: Apache-2.0
#pragma once
// The paper's colour coding (Section V-B): each box carries, on one face, a rectangle of a colour
// no other box has. The dimension table says, per colour, which box it is and what the camera
// cannot measure: its size, its density and which face the rectangle is on.

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "adom/limits.h"
#include "adom/result.h"
#include "adom/scene.h"

namespace adom {

using Rgb = std::array<uint8_t, 3>;

/// Box-frame faces: +x, -x, +y, -y, +z, -z.
inline constexpr int kFaceCount = 6;
inline int face_axis(int face) { return face / 2; }
inline double face_sign(int face) { return face % 2 == 0 ? 1.0 : -1.0; }

struct MarkerCode {
  int id = 0;  // the box's id
  Rgb colour{};
  Eigen::Vector3d size = Eigen::Vector3d::Ones();  // m, box frame
  double density = 2300.0;                         // kg/m^3
  int face = 4;                                    // which face carries the marker
};

struct DimensionTable {
  std::vector<MarkerCode> codes;
  /// The rectangle's edges as a fraction of its face's edges (centred on the face).
  double marker_fraction = 0.8;

  const MarkerCode* find(int id) const;
  /// Why the table cannot be used, empty when it can: ids unique and > 0, sizes in
  /// [1 mm, 100 m], densities > 0, faces in [0, 6), colours distinct palette colours.
  std::string invalid_reason() const;
};

/// The palette's number of colours, and colour k of it: fully saturated hues 12 deg apart, in an
/// order that puts consecutive codes far apart on the hue circle.
inline constexpr int kPaletteSize = kMaxPerceivedBoxes;
Rgb palette_colour(int k);
/// The palette index of `colour`, or -1 when it is not a palette colour.
int palette_index(const Rgb& colour);

/// A table for `scene` as an operator would mark it for a camera at `eye`: box k gets palette
/// colour k on the face that looks most towards the eye. Fails for more than kPaletteSize boxes.
Result<DimensionTable> marker_table_for(const Scene& scene, const Eigen::Vector3d& eye);

}  // namespace adom
