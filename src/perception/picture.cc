// SPDX-License-Identifier: Apache-2.0
#include "adom/picture.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "labels.h"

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
  std::map<int, labels::PixelSum> seen;
  for (int v = 0; v < frame.height; ++v)
    for (int u = 0; u < frame.width; ++u)
      if (const int id = ids[static_cast<size_t>(v) * frame.width + u]; id > 0) seen[id].add(u, v);
  const double scale = std::max(0.4, frame.width / 1280.0);
  labels::place(image, seen, scale);
  if (!caption.empty()) labels::caption(image, caption, scale);
  return {image.data, image.data + image.total() * 3};
}

std::vector<uint8_t> depth_picture(const Frame& frame, const std::vector<int16_t>* pile) {
  // The scale spans the pile's depths, not the floor's to the horizon's: the 2nd to 98th
  // percentile of the pile's returns (of every return where no pile is given), so that a pile
  // is many shades and one stray pixel does not stretch it.
  std::vector<float> depths;
  for (size_t i = 0; i < frame.depth.size(); ++i)
    if (frame.depth[i] > 0 && (!pile || (i < pile->size() && (*pile)[i] >= 0)))
      depths.push_back(frame.depth[i]);
  if (depths.empty())
    for (const float z : frame.depth)
      if (z > 0) depths.push_back(z);
  float near = 0.0f, far = 1.0f;
  if (!depths.empty()) {
    const auto at = [&](double q) {
      auto it = depths.begin() + static_cast<long>(q * static_cast<double>(depths.size() - 1));
      std::nth_element(depths.begin(), it, depths.end());
      return *it;
    };
    near = at(0.02), far = at(0.98);
  }
  const float span = std::max(far - near, 1e-3f);
  cv::Mat grey(frame.height, frame.width, CV_8UC1, cv::Scalar(0));
  for (size_t i = 0; i < frame.depth.size(); ++i)
    if (frame.depth[i] > 0)
      grey.data[i] = static_cast<uint8_t>(
          std::lround(255.0 * std::clamp((frame.depth[i] - near) / span, 0.0f, 1.0f)));
  // The colour bar: a strip down the right edge, near (top) to far (bottom), its ends in metres.
  const int bar = std::max(8, frame.width / 40), top = frame.height / 10,
            bottom = frame.height - frame.height / 10;
  const int left = frame.width - bar - std::max(4, frame.width / 100);
  for (int v = top; v < bottom; ++v)
    for (int u = left; u < left + bar; ++u)
      grey.at<uint8_t>(v, u) =
          static_cast<uint8_t>(255 * (v - top) / std::max(1, bottom - top - 1));
  cv::Mat colour;
  cv::applyColorMap(grey, colour, cv::COLORMAP_TURBO);  // BGR
  cv::cvtColor(colour, colour, cv::COLOR_BGR2RGB);
  for (size_t i = 0; i < frame.depth.size(); ++i) {
    const int u = static_cast<int>(i % frame.width), v = static_cast<int>(i / frame.width);
    const bool in_bar = u >= left && u < left + bar && v >= top && v < bottom;
    if (!(frame.depth[i] > 0) && !in_bar)
      colour.data[3 * i] = colour.data[3 * i + 1] = colour.data[3 * i + 2] = 0;
  }
  const double text = std::max(0.35, frame.width / 1600.0);
  const auto label = [&](float metres, int v) {
    char buf[24];
    std::snprintf(buf, sizeof buf, "%.2f m", metres);
    int base = 0;
    const cv::Size size = cv::getTextSize(buf, cv::FONT_HERSHEY_SIMPLEX, text, 1, &base);
    const cv::Point at(left - size.width - 4, v + size.height / 2);
    cv::putText(colour, buf, at, cv::FONT_HERSHEY_SIMPLEX, text, cv::Scalar(0, 0, 0), 3,
                cv::LINE_AA);
    cv::putText(colour, buf, at, cv::FONT_HERSHEY_SIMPLEX, text, cv::Scalar(255, 255, 255), 1,
                cv::LINE_AA);
  };
  label(near, top);
  label(far, bottom - 1);
  return {colour.data, colour.data + colour.total() * 3};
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
