// SPDX-License-Identifier: Apache-2.0
#include "adom/io/rig_files.h"

#include <cmath>
#include <cstdio>

#include "adom/io/proto.h"
#include "adom/scene_io.h"
#include "io/read_fields.h"

namespace adom::io {
namespace {

constexpr const char* kFaceNames[kFaceCount] = {"+x", "-x", "+y", "-y", "+z", "-z"};

Result<Intrinsics> read_intrinsics(const v1::Intrinsics& m) {
  if (!m.has_width() || !m.has_height()) return Error{"intrinsics: width and height are needed"};
  if (!m.has_fx() || !m.has_fy() || !m.has_cx() || !m.has_cy())
    return Error{"intrinsics: fx, fy, cx and cy are needed"};
  Intrinsics k{m.width(), m.height(), m.fx(), m.fy(), m.cx(), m.cy()};
  if (auto e = k.invalid_reason(); !e.empty()) return Error{"intrinsics: " + e};
  return k;
}

template <class Message, class Value>
Result<Value> load(const std::string& path) {
  auto text = read_text_file(path);
  if (!text) return text.failure();
  Message msg;
  if (auto parsed = parse_json(*text, msg); !parsed) return Error{path + ": " + parsed.error()};
  auto value = from_proto(msg);
  if (!value) return Error{path + ": " + value.error()};
  return value;
}

}  // namespace

std::string colour_text(const Rgb& c) {
  char text[8];
  std::snprintf(text, sizeof text, "#%02x%02x%02x", c[0], c[1], c[2]);
  return text;
}

Result<Rgb> colour_from_text(const std::string& text) {
  unsigned r, g, b;
  char end;
  if (text.size() != 7 || std::sscanf(text.c_str(), "#%2x%2x%2x%c", &r, &g, &b, &end) != 3)
    return Error{"a colour is written #rrggbb, not '" + text + "'"};
  return Rgb{static_cast<uint8_t>(r), static_cast<uint8_t>(g), static_cast<uint8_t>(b)};
}

Result<CameraFile> from_proto(const v1::CameraInfo& msg) {
  if (!msg.has_intrinsics()) return Error{"intrinsics are missing"};
  auto k = read_intrinsics(msg.intrinsics());
  if (!k) return k.failure();
  if (!msg.has_pose() || !msg.pose().has_position() || !msg.pose().has_orientation())
    return Error{"pose needs a position and an orientation"};
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  if (auto e = read_vec3(msg.pose().position(), "pose.position", p); !e.empty()) return Error{e};
  const v1::Quaternion& q = msg.pose().orientation();
  if (!q.has_w() || !q.has_x() || !q.has_y() || !q.has_z())
    return Error{"pose.orientation needs all of w, x, y, z"};
  const Eigen::Quaterniond r(q.w(), q.x(), q.y(), q.z());
  if (!p.allFinite() || !r.coeffs().allFinite() || std::abs(r.norm() - 1.0) > 1e-6)
    return Error{"the camera pose must be finite with a unit quaternion"};
  CameraFile out;
  out.camera.intrinsics = *k;
  out.camera.X_WC = Eigen::Isometry3d::Identity();
  out.camera.X_WC.linear() = r.toRotationMatrix();
  out.camera.X_WC.translation() = p;
  if (msg.has_depth_scale()) {
    if (!(std::isfinite(msg.depth_scale()) && msg.depth_scale() > 0))
      return Error{"depth_scale must be > 0 units per metre"};
    out.depth_scale = msg.depth_scale();
  }
  return out;
}

v1::CameraInfo to_proto(const CameraModel& camera, double depth_scale) {
  v1::CameraInfo m;
  const Intrinsics& k = camera.intrinsics;
  v1::Intrinsics* mk = m.mutable_intrinsics();
  mk->set_width(k.width), mk->set_height(k.height);
  mk->set_fx(k.fx), mk->set_fy(k.fy), mk->set_cx(k.cx), mk->set_cy(k.cy);
  *m.mutable_pose()->mutable_position() = to_proto(Eigen::Vector3d(camera.X_WC.translation()));
  const Eigen::Quaterniond q(camera.X_WC.linear());
  v1::Quaternion* mq = m.mutable_pose()->mutable_orientation();
  mq->set_w(q.w()), mq->set_x(q.x()), mq->set_y(q.y()), mq->set_z(q.z());
  m.set_depth_scale(depth_scale);
  return m;
}

Result<DimensionTable> from_proto(const v1::DimensionTable& msg) {
  DimensionTable table;
  if (msg.has_marker_fraction()) table.marker_fraction = msg.marker_fraction();
  for (int i = 0; i < msg.markers_size(); ++i) {
    const v1::MarkerCode& m = msg.markers(i);
    const std::string where = "markers[" + std::to_string(i) + "]: ";
    MarkerCode c;
    if (!m.has_id()) return Error{where + "id is missing"};
    c.id = m.id();
    auto colour = colour_from_text(m.colour());
    if (!colour) return Error{where + colour.error()};
    c.colour = *colour;
    if (!m.has_size()) return Error{where + "size is missing"};
    if (auto e = read_vec3(m.size(), "size", c.size); !e.empty()) return Error{where + e};
    if (!m.has_density()) return Error{where + "density is missing"};
    c.density = m.density();
    c.face = -1;
    for (int f = 0; f < kFaceCount; ++f)
      if (m.face() == kFaceNames[f]) c.face = f;
    if (c.face < 0) return Error{where + "face must be +x, -x, +y, -y, +z or -z"};
    table.codes.push_back(c);
  }
  if (auto e = table.invalid_reason(); !e.empty()) return Error{e};
  return table;
}

v1::DimensionTable to_proto(const DimensionTable& table) {
  v1::DimensionTable m;
  m.set_marker_fraction(table.marker_fraction);
  for (const MarkerCode& c : table.codes) {
    v1::MarkerCode* mc = m.add_markers();
    mc->set_id(c.id);
    mc->set_colour(colour_text(c.colour));
    *mc->mutable_size() = to_proto(c.size);
    mc->set_density(c.density);
    mc->set_face(kFaceNames[c.face]);
  }
  return m;
}

Result<CameraFile> load_camera_file(const std::string& path) {
  return load<v1::CameraInfo, CameraFile>(path);
}
Result<DimensionTable> load_dimension_table(const std::string& path) {
  return load<v1::DimensionTable, DimensionTable>(path);
}

}  // namespace adom::io
