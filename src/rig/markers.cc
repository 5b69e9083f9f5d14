// SPDX-License-Identifier: Apache-2.0
#include "adom/markers.h"

#include <algorithm>
#include <cmath>
#include <set>

namespace adom {

const MarkerCode* DimensionTable::find(int id) const {
  auto it =
      std::find_if(codes.begin(), codes.end(), [id](const MarkerCode& c) { return c.id == id; });
  return it == codes.end() ? nullptr : &*it;
}

std::string DimensionTable::invalid_reason() const {
  if (!(marker_fraction > 0.05 && marker_fraction <= 1.0))
    return "the marker fraction must be in (0.05, 1]";
  std::set<int> ids, colours;
  for (const MarkerCode& c : codes) {
    const std::string who = "marker of box " + std::to_string(c.id);
    if (c.id <= 0) return "a marker's box id must be > 0, not " + std::to_string(c.id);
    if (!ids.insert(c.id).second) return "box " + std::to_string(c.id) + " has two markers";
    if (!(c.size.allFinite() && c.size.minCoeff() >= 1e-3 && c.size.maxCoeff() <= 100.0))
      return who + ": sizes must be in [0.001, 100] m";
    if (!(std::isfinite(c.density) && c.density > 0)) return who + ": density must be > 0";
    if (c.face < 0 || c.face >= kFaceCount) return who + ": face must be 0-5 (+x -x +y -y +z -z)";
    const int k = palette_index(c.colour);
    if (k < 0)
      return who + ": colour (" + std::to_string(c.colour[0]) + ", " + std::to_string(c.colour[1]) +
             ", " + std::to_string(c.colour[2]) + ") is not a palette colour";
    if (!colours.insert(k).second) return who + ": its colour is another marker's";
  }
  return "";
}

Rgb palette_colour(int k) {
  // Hue 12 deg x (7k mod 30): 7 is prime to 30, so the map is a permutation, and consecutive
  // codes are 84 deg apart. Full saturation and value; multiples of 12 deg give exact bytes.
  const int hue = 12 * ((7 * (k % kPaletteSize)) % kPaletteSize);
  const int sector = hue / 60;
  const int rising = (hue % 60) * 255 / 60, falling = 255 - rising;
  switch (sector) {
    case 0:
      return {255, static_cast<uint8_t>(rising), 0};
    case 1:
      return {static_cast<uint8_t>(falling), 255, 0};
    case 2:
      return {0, 255, static_cast<uint8_t>(rising)};
    case 3:
      return {0, static_cast<uint8_t>(falling), 255};
    case 4:
      return {static_cast<uint8_t>(rising), 0, 255};
    default:
      return {255, 0, static_cast<uint8_t>(falling)};
  }
}

int palette_index(const Rgb& colour) {
  for (int k = 0; k < kPaletteSize; ++k)
    if (palette_colour(k) == colour) return k;
  return -1;
}

Result<DimensionTable> marker_table_for(const Scene& scene, const Eigen::Vector3d& eye) {
  if (scene.boxes.size() > static_cast<size_t>(kPaletteSize))
    return Error{"perceived knowledge tells at most " + std::to_string(kMaxPerceivedBoxes) +
                 " boxes apart (one marker colour each, docs/limits.md); the scene has " +
                 std::to_string(scene.boxes.size())};
  DimensionTable table;
  for (size_t i = 0; i < scene.boxes.size(); ++i) {
    const Box& b = scene.boxes[i];
    const Eigen::Matrix3d R = b.rotation();
    int best = 0;
    double best_cos = -2.0;
    for (int f = 0; f < kFaceCount; ++f) {
      const Eigen::Vector3d n = face_sign(f) * R.col(face_axis(f));
      const Eigen::Vector3d centre = b.position + n * b.half_size()[face_axis(f)];
      const double c = n.dot((eye - centre).normalized());
      if (c > best_cos) best_cos = c, best = f;
    }
    table.codes.push_back({b.id, palette_colour(static_cast<int>(i)), b.size, b.density, best});
  }
  return table;
}

}  // namespace adom
