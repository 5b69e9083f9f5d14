// SPDX-License-Identifier: Apache-2.0
// OpenCV is private to this target, as Simbody is to physics: only plain structs leave it.
#include <Eigen/Eigenvalues>
#include <array>
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "adom/perception.h"
#include "labels.h"

namespace adom {
namespace {

// The palette colour's hue in OpenCV's 8-bit scale (0-179, 2 deg per unit).
int opencv_hue(const Rgb& colour) {
  cv::Mat px(1, 1, CV_8UC3, cv::Scalar(colour[0], colour[1], colour[2]));
  cv::Mat hsv;
  cv::cvtColor(px, hsv, cv::COLOR_RGB2HSV);
  return hsv.at<cv::Vec3b>(0, 0)[0];
}

struct Points {
  std::vector<Eigen::Vector3d> world;
  std::vector<Eigen::Vector3d> ray;  // world direction of the pixel's ray
  std::vector<double> weight;        // the pixel's footprint on the marker plane, up to a constant
};

// Weighted mean and principal axes (columns, largest spread first) of the points.
void principal_axes(const Points& p, Eigen::Vector3d& mean, Eigen::Matrix3d& axes,
                    Eigen::Vector3d& spread) {
  double total = 0;
  mean.setZero();
  for (size_t i = 0; i < p.world.size(); ++i)
    mean += p.weight[i] * p.world[i], total += p.weight[i];
  mean /= total;
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (size_t i = 0; i < p.world.size(); ++i) {
    const Eigen::Vector3d d = p.world[i] - mean;
    scatter += p.weight[i] * d * d.transpose();
  }
  // The SVD of the centred points is the eigen-decomposition of their scatter matrix.
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(scatter / total);
  axes = eig.eigenvectors().rowwise().reverse();
  spread = eig.eigenvalues().reverse();
}

// The marker rectangle in its plane: the minimum-area rectangle around the pixels' rays cut with
// the fitted plane (so depth noise moves them along the plane no more than a pixel's footprint),
// its edges matched to the table's marker edges. A partly hidden marker looks shorter along some
// edge; the matching takes the reading in which one visible edge has its true length.
struct Rectangle {
  Eigen::Vector3d centre, long_axis;
};

Rectangle marker_rectangle(const Points& in_plane_points, const Eigen::Vector3d& mean,
                           const Eigen::Vector3d& normal, const Eigen::Vector3d& major,
                           double long_edge, double short_edge) {
  const Eigen::Vector3d e1 = major, e2 = normal.cross(major);
  std::vector<cv::Point2f> in_plane;
  in_plane.reserve(in_plane_points.world.size());
  for (const Eigen::Vector3d& p : in_plane_points.world) {
    const Eigen::Vector3d q = p - mean;
    in_plane.emplace_back(static_cast<float>(q.dot(e1)), static_cast<float>(q.dot(e2)));
  }
  const cv::RotatedRect r = cv::minAreaRect(in_plane);
  const double angle = r.angle * M_PI / 180.0;
  const Eigen::Vector3d along_width = std::cos(angle) * e1 + std::sin(angle) * e2;
  const double w = r.size.width, h = r.size.height;
  // Reading A: the width is the long edge; reading B: the height is.
  const double a = std::min(std::abs(w - long_edge), std::abs(h - short_edge)) +
                   std::max(0.0, w - long_edge) + std::max(0.0, h - short_edge);
  const double b = std::min(std::abs(h - long_edge), std::abs(w - short_edge)) +
                   std::max(0.0, h - long_edge) + std::max(0.0, w - short_edge);
  return {mean + r.center.x * e1 + r.center.y * e2,
          a <= b ? along_width : normal.cross(along_width)};
}

// The marker's plane n.x = c (n unit, towards the camera) from inverse depth. Along a pixel's ray
// d from the eye, a plane point is eye + z d with 1/z = d.m, m = n'/c' for the plane
// n'.(x - eye) = c': linear in m. Depth noise whose spread grows as z^2 (the Kinect's) spreads
// 1/z alike at every pixel, so the least-squares fit of 1/z is the plane the frame supports
// best; a fit of the 3-D points instead leans along the rays, where that noise spreads them, and
// under heavy noise turns the marker edge-on, so that its rays meet it metres away.
bool inverse_depth_plane(const Points& points, const Eigen::Vector3d& eye, Eigen::Vector3d& normal,
                         double& offset) {
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < points.world.size(); ++i) {
    const Eigen::Vector3d& d = points.ray[i];
    const double z = (points.world[i] - eye).dot(d) / d.squaredNorm();
    if (!(z > 0)) continue;
    A += d * d.transpose();
    b += d / z;
  }
  const Eigen::Vector3d m = A.ldlt().solve(b);
  if (!m.allFinite() || m.norm() < 1e-12) return false;
  normal = -m.normalized();  // m points away from the eye
  offset = normal.dot(eye) - 1.0 / m.norm();
  return true;
}

PerceivedBox box_behind(const MarkerCode& code, double marker_fraction, const Points& points,
                        const CameraModel& camera, double inflate) {
  const Eigen::Vector3d eye = camera.position();
  Eigen::Vector3d mean, spread, normal;
  Eigen::Matrix3d axes;
  double offset = 0;
  if (!inverse_depth_plane(points, eye, normal, offset)) {  // collinear pixels: the points' fit
    principal_axes(points, mean, axes, spread);
    normal = axes.col(2);
    if (normal.dot(eye - mean) < 0) normal = -normal;
    offset = normal.dot(mean);
  }
  // Each pixel's ray cut with the plane (so depth noise moves it along the plane no more than a
  // pixel's footprint); a ray that grazes the plane keeps its measured point, projected.
  Points in_plane = points;
  for (size_t i = 0; i < points.world.size(); ++i) {
    const Eigen::Vector3d& d = points.ray[i];
    const double along = normal.dot(d);
    in_plane.world[i] =
        std::abs(along) > 0.1 * d.norm()
            ? Eigen::Vector3d(eye + (offset - normal.dot(eye)) / along * d)
            : Eigen::Vector3d(points.world[i] - (normal.dot(points.world[i]) - offset) * normal);
  }
  principal_axes(in_plane, mean, axes, spread);

  // The marker face's normal is box axis a (times the face's sign); the rectangle's long edge
  // lies along the box's longer edge of that face.
  const int a = face_axis(code.face), b = (a + 1) % 3, c = (a + 2) % 3;
  const int long_axis = code.size[b] >= code.size[c] ? b : c;
  const Rectangle rect =
      marker_rectangle(in_plane, mean, normal, axes.col(0), marker_fraction * code.size[long_axis],
                       marker_fraction * code.size[long_axis == b ? c : b]);
  const double s = face_sign(code.face);
  Eigen::Matrix3d R;
  R.col(a) = s * normal;
  if (long_axis == b) {
    R.col(b) = rect.long_axis;
    R.col(c) = R.col(a).cross(R.col(b));
  } else {
    R.col(c) = rect.long_axis;
    R.col(b) = R.col(c).cross(R.col(a));
  }
  PerceivedBox out;
  out.box.id = code.id;
  out.box.size = code.size * inflate;
  out.box.density = code.density;
  out.box.orientation = Eigen::Quaterniond(R).normalized();
  out.box.position = rect.centre - normal * (0.5 * code.size[a]);
  out.pixels = static_cast<int>(points.world.size());
  double sq = 0;
  for (const Eigen::Vector3d& p : points.world) sq += std::pow(normal.dot(p) - offset, 2);
  out.plane_rms = std::sqrt(sq / static_cast<double>(points.world.size()));
  return out;
}

}  // namespace

std::string PerceptionOptions::invalid_reason() const {
  if (hue_tolerance < 0 || hue_tolerance > 2) return "the hue tolerance must be 0-2 (2 deg units)";
  if (min_saturation < 0 || min_saturation > 255 || min_value < 0 || min_value > 255)
    return "the saturation and value thresholds must be 0-255";
  if (min_pixels < 3) return "a marker needs at least 3 pixels to fit a plane";
  if (!(inflate >= 1.0 && inflate <= 2.0)) return "the inflation factor must be in [1, 2]";
  if (!(uncertainty_pixels >= 0.0 && uncertainty_pixels <= 1e6))
    return "uncertainty_pixels must be in [0, 1e6]";
  if (!(contact_tolerance >= 0.0 && contact_tolerance <= 0.1))
    return "the perceived contact tolerance must be in [0, 0.1] m";
  return refine.invalid_reason();
}

Result<Perception> perceive(const Frame& frame, const CameraModel& camera,
                            const DimensionTable& table, const PerceptionOptions& options) {
  if (auto e = camera.intrinsics.invalid_reason(); !e.empty()) return Error{"intrinsics: " + e};
  if (!camera.X_WC.matrix().allFinite()) return Error{"the camera pose must be finite"};
  if (auto e = frame.invalid_reason(camera.intrinsics); !e.empty()) return Error{e};
  if (auto e = table.invalid_reason(); !e.empty()) return Error{"dimension table: " + e};
  if (auto e = options.invalid_reason(); !e.empty()) return Error{"perception: " + e};

  std::array<int16_t, 180> code_of_hue;
  code_of_hue.fill(-1);
  for (size_t k = 0; k < table.codes.size(); ++k) {
    const int h = opencv_hue(table.codes[k].colour);
    for (int d = -options.hue_tolerance; d <= options.hue_tolerance; ++d)
      code_of_hue[(h + d + 180) % 180] = static_cast<int16_t>(k);
  }
  const cv::Mat rgb(frame.height, frame.width, CV_8UC3, const_cast<uint8_t*>(frame.rgb.data()));
  cv::Mat hsv;
  cv::cvtColor(rgb, hsv, cv::COLOR_RGB2HSV);

  Perception out;
  out.label.assign(frame.depth.size(), -1);
  std::vector<Points> points(table.codes.size());
  const double fxy = camera.intrinsics.fx * camera.intrinsics.fy;
  for (int v = 0; v < frame.height; ++v) {
    const cv::Vec3b* row = hsv.ptr<cv::Vec3b>(v);
    for (int u = 0; u < frame.width; ++u) {
      const size_t i = static_cast<size_t>(v) * frame.width + u;
      const float z = frame.depth[i];
      if (z <= 0 || row[u][1] < options.min_saturation || row[u][2] < options.min_value) continue;
      const int16_t k = code_of_hue[row[u][0]];
      if (k < 0) continue;
      out.label[i] = k;
      const Eigen::Vector3d ray = camera.ray(u, v);
      points[k].world.push_back(camera.X_WC * (z * ray));
      points[k].ray.push_back(camera.X_WC.linear() * ray);
      // Footprint z^2 cos(alpha) / (fx fy cos(beta)); cos(beta) is nearly the same over one
      // marker, so only the first factors are kept: they undo perspective's bias to near parts.
      points[k].weight.push_back(z * z / (ray.norm() * fxy));
    }
  }
  std::vector<bool> seen(table.codes.size());
  for (size_t k = 0; k < table.codes.size(); ++k) {
    seen[k] = static_cast<int>(points[k].world.size()) >= options.min_pixels;
    if (seen[k])
      out.boxes.push_back(
          box_behind(table.codes[k], table.marker_fraction, points[k], camera, options.inflate));
    else
      out.unseen.push_back(table.codes[k].id);
  }
  for (int16_t& l : out.label)
    if (l >= 0 && !seen[l]) l = -1;
  return out;
}

std::vector<uint8_t> segmentation_overlay(const Frame& frame, const CameraModel& camera,
                                          const DimensionTable& table,
                                          const Perception& perception) {
  cv::Mat out(frame.height, frame.width, CV_8UC3);
  for (size_t i = 0; i < perception.label.size(); ++i) {
    const int16_t k = perception.label[i];
    for (int c = 0; c < 3; ++c)
      out.data[3 * i + c] = k >= 0 ? table.codes[k].colour[c] : frame.rgb[3 * i + c] / 3;
  }
  // Each id at the centre of its own marker's pixels (not at the perceived box's centre, which
  // can fall on another marker); the boxes of the table not seen are listed below the frame.
  std::map<int, labels::PixelSum> seen;
  for (int v = 0; v < frame.height; ++v)
    for (int u = 0; u < frame.width; ++u)
      if (const int16_t k = perception.label[static_cast<size_t>(v) * frame.width + u]; k >= 0)
        seen[table.codes[k].id].add(u, v);
  const double scale = std::max(0.4, frame.width / 1280.0);
  labels::place(out, seen, scale, 1);
  std::string unseen;
  for (const int id : perception.unseen)
    unseen += (unseen.empty() ? "" : ", ") + std::to_string(id);
  labels::caption_below(out, unseen.empty() ? "every box seen" : "not seen: " + unseen, scale);
  return {out.data, out.data + out.total() * 3};
}

}  // namespace adom
