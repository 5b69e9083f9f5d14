// SPDX-License-Identifier: Apache-2.0
#include "adom/picture.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace adom {
namespace {

std::optional<cv::Point2d> project(const CameraModel& camera, const Eigen::Vector3d& world) {
  const Eigen::Vector3d q = camera.X_WC.inverse() * world;
  if (q.z() <= 1e-3) return std::nullopt;
  return cv::Point2d(camera.intrinsics.fx * q.x() / q.z() + camera.intrinsics.cx,
                     camera.intrinsics.fy * q.y() / q.z() + camera.intrinsics.cy);
}

}  // namespace

std::vector<uint8_t> annotated_picture(const Frame& frame, const std::vector<int>& ids,
                                       const CameraModel& camera, const Scene& scene,
                                       const std::optional<PictureArrow>& arrow) {
  cv::Mat image(frame.height, frame.width, CV_8UC3);
  std::copy(frame.rgb.begin(), frame.rgb.end(), image.data);
  if (arrow) {
    if (const Box* b = scene.find(arrow->box)) {
      const auto from = project(camera, b->position);
      const auto to = project(camera, b->position + arrow->length * arrow->direction.normalized());
      if (from && to)
        cv::arrowedLine(image, cv::Point(cvRound(from->x), cvRound(from->y)),
                        cv::Point(cvRound(to->x), cvRound(to->y)), cv::Scalar(255, 220, 0),
                        std::max(2, frame.width / 320), cv::LINE_AA, 0, 0.2);
    }
  }
  struct Sum {
    double u = 0, v = 0;
    int n = 0;
  };
  std::map<int, Sum> seen;
  for (int v = 0; v < frame.height; ++v)
    for (int u = 0; u < frame.width; ++u)
      if (const int id = ids[static_cast<size_t>(v) * frame.width + u]; id > 0) {
        Sum& s = seen[id];
        s.u += u, s.v += v, ++s.n;
      }
  const double scale = std::max(0.4, frame.width / 1280.0);
  for (const auto& [id, s] : seen) {
    if (s.n < 20) continue;
    const std::string text = std::to_string(id);
    int baseline = 0;
    const cv::Size size = cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, scale, 1, &baseline);
    const cv::Point origin(static_cast<int>(s.u / s.n - size.width / 2.0),
                           static_cast<int>(s.v / s.n + size.height / 2.0));
    cv::putText(image, text, origin, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(0, 0, 0), 3,
                cv::LINE_AA);
    cv::putText(image, text, origin, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(255, 255, 255), 1,
                cv::LINE_AA);
  }
  return {image.data, image.data + image.total() * 3};
}

CameraModel framing(const CameraModel& camera, const Scene& scene, double fill) {
  const Intrinsics& k = camera.intrinsics;
  double reach = 0;  // the largest offset from the principal point, as a fraction of half the image
  for (const Box& b : scene.boxes)
    for (const Eigen::Vector3d& c : b.corners()) {
      const Eigen::Vector3d q = camera.X_WC.inverse() * c;
      if (q.z() <= 1e-3) return camera;
      reach = std::max({reach, std::abs(k.fx * q.x() / q.z()) / (0.5 * k.width),
                        std::abs(k.fy * q.y() / q.z()) / (0.5 * k.height)});
    }
  CameraModel out = camera;
  if (reach > 0) out.intrinsics.fx *= fill / reach, out.intrinsics.fy *= fill / reach;
  return out;
}

void draw_unknown(std::vector<uint8_t>& rgb, const CameraModel& camera,
                  const std::vector<Eigen::Vector3d>& cells, double resolution) {
  const int w = camera.intrinsics.width, h = camera.intrinsics.height;
  std::vector<uint16_t> count(static_cast<size_t>(w) * h, 0);
  const Eigen::Isometry3d X_CW = camera.X_WC.inverse();
  for (const Eigen::Vector3d& p : cells) {
    const Eigen::Vector3d c = X_CW * p;
    if (c.z() <= 1e-6) continue;
    const double u = camera.intrinsics.fx * c.x() / c.z() + camera.intrinsics.cx;
    const double v = camera.intrinsics.fy * c.y() / c.z() + camera.intrinsics.cy;
    const double half = 0.5 * camera.intrinsics.fx * resolution / c.z();
    for (int y = std::max(0, static_cast<int>(v - half));
         y <= std::min(h - 1, static_cast<int>(v + half)); ++y)
      for (int x = std::max(0, static_cast<int>(u - half));
           x <= std::min(w - 1, static_cast<int>(u + half)); ++x) {
        uint16_t& n = count[static_cast<size_t>(y) * w + x];
        if (n < 1000) ++n;
      }
  }
  constexpr double kViolet[3] = {140, 40, 220};
  for (size_t i = 0; i < count.size(); ++i) {
    if (count[i] == 0) continue;
    const double alpha = 0.6 * (1.0 - std::pow(0.97, count[i]));
    for (int k = 0; k < 3; ++k)
      rgb[3 * i + k] =
          static_cast<uint8_t>(std::lround((1 - alpha) * rgb[3 * i + k] + alpha * kViolet[k]));
  }
}

}  // namespace adom
