// SPDX-License-Identifier: Apache-2.0
#include "adom/render.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "adom/random.h"

namespace adom {
namespace {

constexpr double kNear = 1e-3;  // m: nothing closer to the camera is drawn
constexpr Rgb kBoxGrey{200, 200, 200};
constexpr Rgb kGroundGrey{110, 110, 110};
constexpr Rgb kWallGrey{150, 150, 150};
// Illustrations: the highlight's stripes take colours no pale palette box can (every channel of
// those is >= 140), the ground a 0.5 m checker, what nothing covers a pale sky.
constexpr Rgb kHighlightRed{235, 25, 25}, kHighlightDark{40, 20, 20};
constexpr Rgb kGroundLight{150, 146, 138}, kGroundDark{128, 124, 116};
constexpr Rgb kSky{236, 240, 245};
constexpr double kShadow = 0.55;  // the ground's brightness under a box

struct Hit {
  double depth = std::numeric_limits<double>::infinity();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // world
  Rgb colour{};
  int id = 0;  // the box seen, 0 for none
};

// One box in the camera's terms: the ray through pixel (u, v) is o + t (a u + b v + c) in the box
// frame, and t is the pixel's depth.
struct BoxInCamera {
  const Box* box;
  Eigen::Vector3d o, a, b, c, h;
  int u0, u1, v0, v1;  // the pixels its projection can cover
};

BoxInCamera prepare(const Box& box, const CameraModel& cam) {
  const Intrinsics& k = cam.intrinsics;
  const Eigen::Matrix3d R_BC = box.rotation().transpose() * cam.X_WC.linear();
  BoxInCamera p{&box,
                box.rotation().transpose() * (cam.position() - box.position),
                R_BC.col(0) / k.fx,
                R_BC.col(1) / k.fy,
                R_BC.col(2) - R_BC.col(0) * (k.cx / k.fx) - R_BC.col(1) * (k.cy / k.fy),
                box.half_size(),
                0,
                k.width - 1,
                0,
                k.height - 1};
  const Eigen::Isometry3d X_CW = cam.X_WC.inverse();
  double umin = 1e300, umax = -1e300, vmin = 1e300, vmax = -1e300;
  for (const Eigen::Vector3d& corner : box.corners()) {
    const Eigen::Vector3d q = X_CW * corner;
    if (q.z() <= kNear) return p;  // straddles the image plane: test every pixel
    umin = std::min(umin, k.fx * q.x() / q.z() + k.cx),
    umax = std::max(umax, k.fx * q.x() / q.z() + k.cx);
    vmin = std::min(vmin, k.fy * q.y() / q.z() + k.cy),
    vmax = std::max(vmax, k.fy * q.y() / q.z() + k.cy);
  }
  p.u0 = static_cast<int>(std::clamp(std::floor(umin), 0.0, k.width - 1.0));
  p.u1 = static_cast<int>(std::clamp(std::ceil(umax), -1.0, k.width - 1.0));
  p.v0 = static_cast<int>(std::clamp(std::floor(vmin), 0.0, k.height - 1.0));
  p.v1 = static_cast<int>(std::clamp(std::ceil(vmax), -1.0, k.height - 1.0));
  if (umax < 0 || vmax < 0) p.u1 = -1;
  return p;
}

// Slab test; on a hit nearer than `best`, returns true with the entry depth and face.
bool intersect(const BoxInCamera& p, double u, double v, double best, double& depth, int& face,
               Eigen::Vector3d& point) {
  const Eigen::Vector3d d = p.a * u + p.b * v + p.c;
  double t0 = kNear, t1 = best;
  int axis = -1;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(d[k]) < 1e-300) {
      if (std::abs(p.o[k]) > p.h[k]) return false;
      continue;
    }
    const double inv = 1.0 / d[k];
    double ta = (-p.h[k] - p.o[k]) * inv, tb = (p.h[k] - p.o[k]) * inv;
    if (ta > tb) std::swap(ta, tb);
    if (ta > t0) t0 = ta, axis = k;
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  if (axis < 0) return false;  // the camera is inside the box
  depth = t0;
  point = p.o + t0 * d;
  face = 2 * axis + (point[axis] < 0 ? 1 : 0);
  return true;
}

Rgb box_colour(const BoxInCamera& p, size_t index, int face, const Eigen::Vector3d& point,
               const DimensionTable* markers, const RenderOptions& options) {
  if (options.illustration && options.highlight == p.box->id)  // diagonal stripes, 4 cm
    return std::fmod(std::abs(point.sum()), 0.08) < 0.04 ? kHighlightRed : kHighlightDark;
  if (options.illustration) return illustration_colour(index);
  const MarkerCode* code = markers ? markers->find(p.box->id) : nullptr;
  if (!code || code->face != face) return kBoxGrey;
  const int axis = face_axis(face);
  for (int k = 0; k < 3; ++k)
    if (k != axis && std::abs(point[k]) > markers->marker_fraction * p.h[k]) return kBoxGrey;
  return code->colour;
}

// Zero-mean, unit-variance and nearly Gaussian (Irwin-Hall of four uniforms) from exact
// arithmetic only, so noisy frames are the same on every machine.
double gaussian(Rng& rng) {
  const double s = rng.uniform() + rng.uniform() + rng.uniform() + rng.uniform() - 2.0;
  return s * 1.7320508075688772;  // sqrt(3): the sum's variance is 1/3
}

// Where each box's straight-down shadow falls: the convex hull of its corners on the ground.
struct Footprint {
  std::vector<Eigen::Vector2d> hull;  // counter-clockwise
  Eigen::Vector2d lo, hi;
  bool covers(const Eigen::Vector2d& q) const {
    if ((q.array() < lo.array()).any() || (q.array() > hi.array()).any()) return false;
    for (size_t i = 0; i < hull.size(); ++i) {
      const Eigen::Vector2d a = hull[i], b = hull[(i + 1) % hull.size()];
      if ((b - a).x() * (q - a).y() - (b - a).y() * (q - a).x() < 0) return false;
    }
    return true;
  }
};

Footprint footprint(const Box& box) {
  std::vector<Eigen::Vector2d> p;
  for (const Eigen::Vector3d& c : box.corners()) p.push_back(c.head<2>());
  std::sort(p.begin(), p.end(), [](const auto& a, const auto& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  const auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a,
                        const Eigen::Vector2d& b) {
    return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
  };
  Footprint f;  // Andrew's monotone chain
  for (int pass = 0; pass < 2; ++pass) {
    const size_t start = f.hull.size();
    for (const Eigen::Vector2d& q : p) {
      while (f.hull.size() >= start + 2 && cross(f.hull[f.hull.size() - 2], f.hull.back(), q) <= 0)
        f.hull.pop_back();
      f.hull.push_back(q);
    }
    f.hull.pop_back();
    std::reverse(p.begin(), p.end());
  }
  f.lo = f.hi = p.front();
  for (const Eigen::Vector2d& q : p) f.lo = f.lo.cwiseMin(q), f.hi = f.hi.cwiseMax(q);
  return f;
}

// The illustration's ground at `q`: the checker, darker where a box is straight above.
Rgb ground_colour(const Eigen::Vector3d& q, const std::vector<Footprint>& shadows) {
  const bool light =
      (static_cast<long>(std::floor(q.x() / 0.5)) + static_cast<long>(std::floor(q.y() / 0.5))) %
          2 ==
      0;
  Rgb c = light ? kGroundLight : kGroundDark;
  for (const Footprint& f : shadows)
    if (f.covers(q.head<2>())) {
      for (uint8_t& channel : c) channel = static_cast<uint8_t>(channel * kShadow);
      break;
    }
  return c;
}

// The nearest surface along every pixel's ray.
std::vector<Hit> cast(const Scene& scene, const CameraModel& camera, const DimensionTable* markers,
                      const RenderOptions& options) {
  const Intrinsics& k = camera.intrinsics;
  const int w = k.width, h = k.height;
  std::vector<Hit> hits(static_cast<size_t>(w) * h);

  // The ground and the walls: every pixel may see them.
  const Eigen::Vector3d eye = camera.position();
  const std::vector<Plane> planes = scene.supports();
  std::vector<Footprint> shadows;
  if (options.illustration)
    for (const Box& b : scene.boxes) shadows.push_back(footprint(b));
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const Eigen::Vector3d d = camera.X_WC.linear() * camera.ray(u, v);
      Hit& hit = hits[static_cast<size_t>(v) * w + u];
      for (size_t i = 0; i < planes.size(); ++i) {
        const double nd = planes[i].normal.dot(d);
        if (nd >= 0) continue;
        const double t = (planes[i].offset - planes[i].normal.dot(eye)) / nd;
        if (t > kNear && t < hit.depth)
          hit = {t, planes[i].normal,
                 i > 0                  ? kWallGrey
                 : options.illustration ? ground_colour(eye + t * d, shadows)
                                        : kGroundGrey,
                 0};
      }
    }
  for (size_t i = 0; i < scene.boxes.size(); ++i) {
    const BoxInCamera p = prepare(scene.boxes[i], camera);
    const Eigen::Matrix3d R = scene.boxes[i].rotation();
    for (int v = p.v0; v <= p.v1; ++v)
      for (int u = p.u0; u <= p.u1; ++u) {
        Hit& hit = hits[static_cast<size_t>(v) * w + u];
        double depth;
        int face;
        Eigen::Vector3d point;
        if (!intersect(p, u, v, hit.depth, depth, face, point)) continue;
        hit = {depth, face_sign(face) * R.col(face_axis(face)),
               box_colour(p, i, face, point, markers, options), scene.boxes[i].id};
      }
  }
  return hits;
}

}  // namespace

// Pale, so that the highlighted box's saturated red stands out.
Rgb illustration_colour(int index) {
  const Rgb c = palette_colour(index % kPaletteSize);
  Rgb out;
  for (int k = 0; k < 3; ++k) out[k] = static_cast<uint8_t>(c[k] * 2 / 5 + 140);
  return out;
}

std::vector<int> render_ids(const Scene& scene, const CameraModel& camera, double max_range) {
  RenderOptions options;
  options.illustration = true;
  const std::vector<Hit> hits = cast(scene, camera, nullptr, options);
  std::vector<int> ids(hits.size());
  for (size_t i = 0; i < hits.size(); ++i) ids[i] = hits[i].depth <= max_range ? hits[i].id : 0;
  return ids;
}

Frame render_frame(const Scene& scene, const CameraModel& camera, const DimensionTable* markers,
                   const RenderOptions& options) {
  const int w = camera.intrinsics.width, h = camera.intrinsics.height;
  const std::vector<Hit> hits = cast(scene, camera, markers, options);
  Frame frame;
  frame.width = w, frame.height = h;
  frame.rgb.resize(hits.size() * 3);
  frame.depth.assign(hits.size(), 0.0f);
  Rng rng(options.noise_seed);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const size_t i = static_cast<size_t>(v) * w + u;
      const Hit& hit = hits[i];
      // Nothing hit, or out of range: no return (black; the sky in an illustration).
      if (!std::isfinite(hit.depth) || hit.depth > options.max_range) {
        if (options.illustration) std::copy(kSky.begin(), kSky.end(), &frame.rgb[3 * i]);
        continue;
      }
      // A headlight: faces turned towards the camera are brighter.
      const Eigen::Vector3d d = (camera.X_WC.linear() * camera.ray(u, v)).normalized();
      const double shade = 0.35 + 0.65 * std::max(0.0, -hit.normal.dot(d));
      for (int c = 0; c < 3; ++c)
        frame.rgb[3 * i + c] = static_cast<uint8_t>(std::lround(hit.colour[c] * shade));
      double z = hit.depth;
      if (options.depth_noise > 0) z += options.depth_noise * z * z * gaussian(rng);
      frame.depth[i] = static_cast<float>(std::max(z, 0.0));
    }
  return frame;
}

}  // namespace adom
