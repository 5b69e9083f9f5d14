// SPDX-License-Identifier: Apache-2.0
#pragma once
// Generated piles cached as scene files, because generating a 25-box pile with Simbody takes
// tens of seconds. One cache entry per engine, size and seed.

#include <filesystem>
#include <stdexcept>
#include <string>

#include "adom/generator.h"
#include "adom/scene_io.h"

namespace adom::bench {

inline Scene cached_pile(const std::string& dir, int objects, uint64_t seed,
                         const PhysicsParams& physics = {}) {
  std::filesystem::create_directories(dir);
  const std::string path = dir + "/pile-" + physics.engine + "-" + std::to_string(objects) + "-" +
                           std::to_string(seed) + ".json";
  if (auto s = load_scene(path)) return *s;
  PileSpec spec;
  spec.objects = objects;
  spec.seed = seed;
  auto made = generate_pile(spec, physics);
  if (!made) throw std::runtime_error(made.error());
  (void)write_text_file(path, scene_to_json(made->pile));
  return made->pile;
}

/// The cache folder: $ADOM_BENCH_PILES, or bench-piles in the working directory.
inline std::string pile_cache() {
  const char* dir = std::getenv("ADOM_BENCH_PILES");
  return dir ? dir : "bench-piles";
}

}  // namespace adom::bench
