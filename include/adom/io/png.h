// SPDX-License-Identifier: Apache-2.0
#pragma once
// PNG files for frames: 8-bit RGB colour and 16-bit grey depth (the TUM RGB-D layout stores
// depth as uint16 at 5000 per metre). libpng is private to src/io/png.cc.

#include <cstdint>
#include <string>
#include <vector>

#include "adom/result.h"
#include "adom/stop.h"

namespace adom::io {

inline constexpr double kTumDepthScale = 5000.0;  // uint16 units per metre

template <class T>
struct Image {
  int width = 0, height = 0, channels = 0;
  std::vector<T> data;  // row-major, channels interleaved
};

Result<std::string> encode_png(const Image<uint8_t>& image);                    // 1 or 3 channels
Result<std::string> encode_png(const Image<uint16_t>& image);                   // 1 channel
Result<bool> write_png(const std::string& path, const Image<uint8_t>& image);   // 1 or 3 channels
Result<bool> write_png(const std::string& path, const Image<uint16_t>& image);  // 1 channel
/// What a decoder accepts, checked on the header before anything is allocated for the pixels.
struct DecodeLimits {
  int width = 0, height = 0;       // the size the image must have (a camera's intrinsics); 0: any
  long max_pixels = 8192L * 8192;  // and at most this many pixels
  StopCondition stop;              // polled every few rows; a stopped decode fails (kUnavailable)
};

/// Reads an 8-bit RGB or RGBA PNG (alpha dropped) as 3 channels; fails on anything else.
Result<Image<uint8_t>> read_rgb_png(const std::string& path, const DecodeLimits& limits = {});
/// Reads a 16-bit single-channel PNG; fails on anything else.
Result<Image<uint16_t>> read_depth_png(const std::string& path, const DecodeLimits& limits = {});

/// Depth in m to TUM units (rounded; beyond 13.1 m, or no return, becomes 0) and back.
std::vector<uint16_t> depth_to_tum(const std::vector<float>& metres);
std::vector<float> depth_from_tum(const std::vector<uint16_t>& units);

}  // namespace adom::io
