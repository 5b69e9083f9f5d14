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
                                       const std::optional<PictureArrow>& arrow,
                                       const std::string& caption) {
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
  // Labels of the most visible boxes first; one that would cover a placed label moves up or down
  // by a line or two (the first place free), so that no id lands on another's.
  std::vector<std::pair<int, Sum>> order(seen.begin(), seen.end());
  std::stable_sort(order.begin(), order.end(),
                   [](const auto& a, const auto& b) { return a.second.n > b.second.n; });
  std::vector<cv::Rect> placed;
  for (const auto& [id, s] : order) {
    if (s.n < 20) continue;
    const std::string text = std::to_string(id);
    int baseline = 0;
    const cv::Size size = cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, scale, 1, &baseline);
    cv::Point origin(static_cast<int>(s.u / s.n - size.width / 2.0),
                     static_cast<int>(s.v / s.n + size.height / 2.0));
    for (const int shift : {0, 1, -1, 2, -2}) {
      const cv::Point at = origin + cv::Point(0, shift * (size.height + 4));
      const cv::Rect box(at.x - 2, at.y - size.height - 2, size.width + 4, size.height + 4);
      if (std::none_of(placed.begin(), placed.end(),
                       [&](const cv::Rect& r) { return (r & box).area() > 0; })) {
        origin = at;
        break;
      }
    }
    placed.emplace_back(origin.x - 2, origin.y - size.height - 2, size.width + 4, size.height + 4);
    cv::putText(image, text, origin, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(0, 0, 0), 3,
                cv::LINE_AA);
    cv::putText(image, text, origin, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(255, 255, 255), 1,
                cv::LINE_AA);
  }
  if (!caption.empty()) {
    int baseline = 0;
    const cv::Size size = cv::getTextSize(caption, cv::FONT_HERSHEY_SIMPLEX, scale, 1, &baseline);
    const int strip = size.height + baseline + 12;
    cv::Mat band = image(cv::Rect(0, frame.height - strip, frame.width, strip));
    cv::addWeighted(band, 0.25, cv::Mat(band.size(), band.type(), cv::Scalar(250, 250, 250)), 0.75,
                    0, band);
    cv::putText(image, caption, cv::Point(8, frame.height - baseline - 6), cv::FONT_HERSHEY_SIMPLEX,
                scale, cv::Scalar(20, 20, 20), 1, cv::LINE_AA);
  }
  return {image.data, image.data + image.total() * 3};
}

CameraModel framing(const CameraModel& camera, const Scene& scene, double fill) {
  const Intrinsics& k = camera.intrinsics;
  // The extent in normalised image coordinates (x/z, y/z).
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(1e300), hi = -lo;
  // Each box and its shadow straight below it (so a floating box's shadow is in the picture).
  for (const Box& b : scene.boxes)
    for (const Eigen::Vector3d& corner : b.corners())
      for (const Eigen::Vector3d& c : {corner, Eigen::Vector3d(corner.x(), corner.y(), 0.0)}) {
        const Eigen::Vector3d q = camera.X_WC.inverse() * c;
        if (q.z() <= 1e-3) return camera;
        const Eigen::Vector2d n(q.x() / q.z(), q.y() / q.z());
        lo = lo.cwiseMin(n), hi = hi.cwiseMax(n);
      }
  if (scene.boxes.empty() || (hi - lo).minCoeff() <= 0) return camera;
  const double f = fill * std::min(k.width / (hi.x() - lo.x()), k.height / (hi.y() - lo.y()));
  CameraModel out = camera;
  out.intrinsics.fx = out.intrinsics.fy = f;
  out.intrinsics.cx = (k.width - 1) / 2.0 - f * (lo.x() + hi.x()) / 2;
  out.intrinsics.cy = (k.height - 1) / 2.0 - f * (lo.y() + hi.y()) / 2;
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
