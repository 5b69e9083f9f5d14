// SPDX-License-Identifier: Apache-2.0
#pragma once
// A scene as glTF 2.0 (tinygltf, private to src/io/gltf.cc), so that any glTF viewer can show a
// pile: one unit-cube mesh, one node per box named by its id (translation, rotation, scale = the
// box's size; extras {"id": N}), a ground square, under a root node that turns adom's z-up
// world into glTF's y-up. Walls are not drawn. docs/export.md has the conventions.

#include <string>

#include "adom/result.h"
#include "adom/scene.h"

namespace adom::io {

enum class GltfLayout { kBinary, kText };  // .glb, or .gltf with the buffer as a data URI

/// The scene's glTF bytes.
Result<std::string> scene_to_gltf(const Scene& scene, GltfLayout layout = GltfLayout::kBinary);
/// Writes them to `path`: binary for a ".glb" name, text for ".gltf"; other names are refused.
Result<bool> write_gltf(const std::string& path, const Scene& scene);

}  // namespace adom::io
