// SPDX-License-Identifier: Apache-2.0
#pragma once
// Id labels on pictures (adom render, adom perceive's segmentation): each at the centre of its
// own pixels, the most visible first, moved a line up or down where it would cover a label
// already placed, white with a dark outline.

#include <algorithm>
#include <map>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

namespace adom::labels {

struct PixelSum {
  double u = 0, v = 0;
  int n = 0;
  void add(int x, int y) { u += x, v += y, ++n; }
};

/// Writes every id of `seen` with at least `min_pixels` pixels onto `image`.
inline void place(cv::Mat& image, const std::map<int, PixelSum>& seen, double scale,
                  int min_pixels = 20) {
  std::vector<std::pair<int, PixelSum>> order(seen.begin(), seen.end());
  std::stable_sort(order.begin(), order.end(),
                   [](const auto& a, const auto& b) { return a.second.n > b.second.n; });
  std::vector<cv::Rect> placed;
  for (const auto& [id, s] : order) {
    if (s.n < min_pixels) continue;
    const std::string text = std::to_string(id);
    int baseline = 0;
    const cv::Size size = cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, scale, 1, &baseline);
    cv::Point origin(static_cast<int>(s.u / s.n - size.width / 2.0),
                     static_cast<int>(s.v / s.n + size.height / 2.0));
    const auto box_at = [&](cv::Point at) {
      return cv::Rect(at.x - 2, at.y - size.height - 2, size.width + 4, size.height + 4);
    };
    for (const int shift : {0, 1, -1, 2, -2}) {
      const cv::Point at = origin + cv::Point(0, shift * (size.height + 4));
      if (std::none_of(placed.begin(), placed.end(),
                       [&](const cv::Rect& r) { return (r & box_at(at)).area() > 0; })) {
        origin = at;
        break;
      }
    }
    placed.push_back(box_at(origin));
    cv::putText(image, text, origin, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(0, 0, 0), 3,
                cv::LINE_AA);
    cv::putText(image, text, origin, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(255, 255, 255), 1,
                cv::LINE_AA);
  }
}

/// A caption on a pale strip along the bottom edge.
/// The caption as a pale strip added below the image (which grows by it), so that it covers
/// nothing drawn in the frame.
inline void caption_below(cv::Mat& image, const std::string& text, double scale) {
  int baseline = 0;
  const cv::Size size = cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, scale, 1, &baseline);
  cv::Mat strip(size.height + baseline + 12, image.cols, image.type(), cv::Scalar(235, 235, 235));
  cv::putText(strip, text, cv::Point(8, strip.rows - baseline - 6), cv::FONT_HERSHEY_SIMPLEX, scale,
              cv::Scalar(20, 20, 20), 1, cv::LINE_AA);
  cv::vconcat(image, strip, image);
}

inline void caption(cv::Mat& image, const std::string& text, double scale) {
  int baseline = 0;
  const cv::Size size = cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, scale, 1, &baseline);
  const int strip = std::min(image.rows, size.height + baseline + 12);
  cv::Mat band = image(cv::Rect(0, image.rows - strip, image.cols, strip));
  cv::addWeighted(band, 0.25, cv::Mat(band.size(), band.type(), cv::Scalar(250, 250, 250)), 0.75, 0,
                  band);
  cv::putText(image, text, cv::Point(8, image.rows - baseline - 6), cv::FONT_HERSHEY_SIMPLEX, scale,
              cv::Scalar(20, 20, 20), 1, cv::LINE_AA);
}

}  // namespace adom::labels
