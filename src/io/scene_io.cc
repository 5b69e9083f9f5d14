// SPDX-License-Identifier: Apache-2.0
#include "adom/scene_io.h"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "adom/io/proto.h"
#include "adom/limits.h"
#include "geometry/box_collision.h"

namespace adom {
namespace {

bool finite(const Eigen::Vector3d& v) { return v.allFinite(); }

std::string invalid_box_reason(const Box& b, const SceneLimits& lim) {
  if (b.id <= 0) return "id must be > 0 (0 names the ground)";
  if (!finite(b.size) || !finite(b.position) || !std::isfinite(b.density) ||
      !b.orientation.coeffs().allFinite())
    return "has a NaN or infinite number";
  if (b.size.minCoeff() < lim.min_edge || b.size.maxCoeff() > lim.max_edge)
    return "size must be within [" + std::to_string(lim.min_edge) + ", " +
           std::to_string(lim.max_edge) + "] m on every edge";
  if (b.position.cwiseAbs().maxCoeff() > lim.max_coordinate)
    return "position is farther than " + std::to_string(lim.max_coordinate) + " m from the origin";
  if (std::abs(b.orientation.norm() - 1.0) > 1e-3) return "orientation must be a unit quaternion";
  if (!(b.density > 0.0) || b.density > lim.max_density)
    return "density must be in (0, " + std::to_string(lim.max_density) + "] kg/m^3";
  double lowest = INFINITY;
  for (const Eigen::Vector3d& c : b.corners()) lowest = std::min(lowest, c.z());
  if (lowest < -lim.overlap_tolerance) return "reaches below the ground (z = 0)";
  return {};
}

std::string where(const Box& b, size_t i) {
  return "objects[" + std::to_string(i) + "] (id " + std::to_string(b.id) + ")";
}

}  // namespace

std::string invalid_scene_reason(const Scene& scene, const SceneLimits& lim) {
  if (scene.boxes.size() > lim.max_boxes)
    return "too many objects: " + std::to_string(scene.boxes.size()) + " (at most " +
           std::to_string(lim.max_boxes) + " boxes a scene, docs/limits.md)";
  if (!std::isfinite(scene.friction) || scene.friction < 0.0 || scene.friction > 10.0)
    return "friction must be in [0, 10]";
  if (scene.walls.size() > lim.max_walls)
    return "too many walls: " + std::to_string(scene.walls.size()) + " > " +
           std::to_string(lim.max_walls);
  for (size_t k = 0; k < scene.walls.size(); ++k) {
    const Plane& p = scene.walls[k];
    if (!finite(p.normal) || !std::isfinite(p.offset) || std::abs(p.normal.norm() - 1.0) > 1e-3 ||
        std::abs(p.offset) > lim.max_coordinate)
      return "walls[" + std::to_string(k) +
             "]: normal must be a finite unit vector and offset finite, within " +
             std::to_string(lim.max_coordinate) + " m";
    if (p.friction && !(*p.friction >= 0.0 && *p.friction <= 10.0))
      return "walls[" + std::to_string(k) + "]: friction must be in [0, 10]";
  }
  std::set<int> ids;
  for (size_t i = 0; i < scene.boxes.size(); ++i) {
    const Box& b = scene.boxes[i];
    if (auto e = invalid_box_reason(b, lim); !e.empty()) return where(b, i) + ": " + e;
    if (!ids.insert(b.id).second) return where(b, i) + ": duplicate id";
    for (size_t k = 0; k < scene.walls.size(); ++k) {
      const Plane& p = scene.walls[k];  // solid where normal . x < offset
      double deepest = -INFINITY;
      for (const Eigen::Vector3d& c : b.corners())
        deepest = std::max(deepest, p.offset - p.normal.dot(c));
      if (deepest > lim.overlap_tolerance)
        return where(b, i) + ": reaches " + std::to_string(deepest) + " m into walls[" +
               std::to_string(k) + "]";
    }
  }
  for (size_t i = 0; i < scene.boxes.size(); ++i) {
    const Box& a = scene.boxes[i];
    const geometry::BoxGeom ga = geometry::geom_of(a);
    for (size_t j = i + 1; j < scene.boxes.size(); ++j) {
      const Box& b = scene.boxes[j];
      if (geometry::boxes_overlap(ga, geometry::geom_of(b), lim.overlap_tolerance))
        return where(a, i) + " and " + where(b, j) + " overlap by more than " +
               std::to_string(lim.overlap_tolerance) + " m";
    }
  }
  return {};
}

Result<Scene> scene_from_json(std::string_view json, const SceneLimits& limits) {
  v1::Scene msg;
  if (auto parsed = io::parse_json(json, msg); !parsed) return Error{parsed.error()};
  return io::validated_scene(msg, limits);
}

Result<Scene> io::validated_scene(const v1::Scene& msg, const SceneLimits& limits) {
  Result<Scene> scene = io::from_proto(msg);
  if (!scene) return scene;
  if (auto e = invalid_scene_reason(*scene, limits); !e.empty()) return Error{e};
  // Renormalise only what is visibly off unit length, so written scenes read back bit for bit.
  for (Box& b : scene->boxes)
    if (std::abs(b.orientation.squaredNorm() - 1.0) > 1e-14) b.orientation.normalize();
  return scene;
}

std::string scene_to_json(const Scene& scene) { return io::to_json(io::to_proto(scene)); }

Result<std::string> read_text_file(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    return Error{"cannot read " + path + ": it is a directory"};
  std::ifstream in(path, std::ios::binary);
  if (!in) return Error{"cannot read " + path + ": " + std::strerror(errno)};
  const auto too_large = [&] {
    return Error{"cannot read " + path + ": it is larger than " +
                 std::to_string(kMaxFileBytes >> 20) +
                 " MiB, the most adom reads of a file (docs/limits.md)"};
  };
  // A regular file says its size; a device or a pipe (/dev/zero) is read only up to the bound.
  if (const auto size = std::filesystem::file_size(path, ec); !ec && size > kMaxFileBytes)
    return too_large();
  std::string text;
  char chunk[1 << 16];
  while (in.read(chunk, sizeof chunk) || in.gcount() > 0) {
    if (static_cast<long>(text.size()) + in.gcount() > kMaxFileBytes) return too_large();
    text.append(chunk, static_cast<size_t>(in.gcount()));
  }
  if (in.bad()) return Error{"cannot read " + path};
  return text;
}

Result<bool> write_text_file(const std::string& path, std::string_view text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) return Error{"cannot write " + path + ": " + std::strerror(errno)};
  out << text;
  out.close();
  if (!out) return Error{"cannot write " + path};
  return true;
}

Result<Scene> load_scene(const std::string& path, const SceneLimits& limits) {
  Result<std::string> text = read_text_file(path);
  if (!text) return Error{text.error()};
  Result<Scene> scene = scene_from_json(*text, limits);
  if (!scene) return Error{path + ": " + scene.error()};
  return scene;
}

}  // namespace adom
