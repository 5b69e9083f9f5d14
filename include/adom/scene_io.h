// SPDX-License-Identifier: Apache-2.0
#pragma once
// Scene files: the protobuf JSON mapping of adom.v1.Scene. Parsed and validated here, once;
// the rest of the library trusts a Scene it is given.

#include <string>
#include <string_view>

#include "adom/limits.h"
#include "adom/result.h"
#include "adom/scene.h"

namespace adom {

struct SceneLimits {
  double overlap_tolerance = 1e-3;  // m; deeper overlaps (or sinking below z = 0) are errors
  double min_edge = 1e-3;           // m
  double max_edge = 100.0;          // m
  double max_density = 1e5;         // kg/m^3 (osmium is 22,590)
  double max_coordinate = 1e4;      // m from the origin
  size_t max_boxes = kMaxBoxes;
  size_t max_walls = kMaxWalls;
};

/// Why `scene` is not physically admissible, or an empty string. Checks every rule the files
/// obey: positive unique ids, finite numbers, sizes and densities in range, unit quaternions,
/// nothing below the ground, inside a wall or overlapping beyond the tolerance; walls of unit
/// normal and finite offset within max_coordinate, at most max_walls of them.
std::string invalid_scene_reason(const Scene& scene, const SceneLimits& limits = {});

/// Parses and validates scene JSON. Quaternions within 1e-3 of unit length are normalised.
Result<Scene> scene_from_json(std::string_view json, const SceneLimits& limits = {});
std::string scene_to_json(const Scene& scene);

Result<std::string> read_text_file(const std::string& path);
/// Writes `text` to `path`; the error says why it could not.
Result<bool> write_text_file(const std::string& path, std::string_view text);

Result<Scene> load_scene(const std::string& path, const SceneLimits& limits = {});

}  // namespace adom
