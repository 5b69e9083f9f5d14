// SPDX-License-Identifier: Apache-2.0
#include "adom/io/png.h"

#include <png.h>

#include <cmath>
#include <csetjmp>
#include <cstdio>
#include <memory>

namespace adom::io {
namespace {

using File = std::unique_ptr<FILE, int (*)(FILE*)>;

File open_file(const std::string& path, const char* mode) {
  return File(std::fopen(path.c_str(), mode), &std::fclose);
}

// libpng reports errors by longjmp to the last setjmp: no local C++ object may be changed between
// a jump point and the libpng calls after it, so the encoder's output lives on the heap and the
// reader sets a second jump point once its buffers have their size.
void append_bytes(png_structp png, png_bytep data, png_size_t length) {
  static_cast<std::string*>(png_get_io_ptr(png))->append(reinterpret_cast<char*>(data), length);
}
void flush_nothing(png_structp) {}

template <class T>
Result<std::string> encode(const Image<T>& image, int bit_depth) {
  const int colour = image.channels == 3 ? PNG_COLOR_TYPE_RGB : PNG_COLOR_TYPE_GRAY;
  if ((image.channels != 1 && image.channels != 3) || image.width < 1 || image.height < 1 ||
      image.data.size() != static_cast<size_t>(image.width) * image.height * image.channels)
    return Error{"cannot encode a PNG: the image's size and buffer do not agree"};
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!info) {
    png_destroy_write_struct(&png, nullptr);
    return Error{"libpng could not start", ErrorCode::kInternal};
  }
  const auto bytes = std::make_unique<std::string>();
  std::vector<png_bytep> rows(image.height);
  for (int y = 0; y < image.height; ++y)
    rows[y] = reinterpret_cast<png_bytep>(const_cast<T*>(image.data.data()) +
                                          static_cast<size_t>(y) * image.width * image.channels);
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return Error{"encoding a PNG failed", ErrorCode::kInternal};
  }
  png_set_write_fn(png, bytes.get(), &append_bytes, &flush_nothing);
  png_set_IHDR(png, info, image.width, image.height, bit_depth, colour, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  if (bit_depth == 16) png_set_swap(png);  // PNG is big-endian; our buffers are host order
  png_write_image(png, rows.data());
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return std::move(*bytes);
}

Result<bool> write_file(const std::string& path, Result<std::string> bytes) {
  if (!bytes) return Error{"cannot write " + path + ": " + bytes.error(), bytes.code()};
  File file = open_file(path, "wb");
  if (!file) return Error{"cannot write " + path, ErrorCode::kNotFound};
  if (std::fwrite(bytes->data(), 1, bytes->size(), file.get()) != bytes->size())
    return Error{"writing " + path + " failed", ErrorCode::kInternal};
  return true;
}

// Why an image of this header cannot be decoded under `limits`, or "".
std::string refused_size(png_uint_32 width, png_uint_32 height, const DecodeLimits& limits) {
  const std::string size = std::to_string(width) + " x " + std::to_string(height);
  if (limits.width > 0 && (width != static_cast<png_uint_32>(limits.width) ||
                           height != static_cast<png_uint_32>(limits.height)))
    return " is " + size + " pixels, but the camera's intrinsics say " +
           std::to_string(limits.width) + " x " + std::to_string(limits.height);
  if (static_cast<double>(width) * height > static_cast<double>(limits.max_pixels))
    return " is " + size + " pixels, more than the " + std::to_string(limits.max_pixels) +
           " a frame may have";
  return {};
}

template <class T>
Result<Image<T>> read(const std::string& path, int bit_depth, const DecodeLimits& limits) {
  File file = open_file(path, "rb");
  if (!file) return Error{"cannot open " + path, ErrorCode::kNotFound};
  unsigned char signature[8];
  if (std::fread(signature, 1, 8, file.get()) != 8 || png_sig_cmp(signature, 0, 8))
    return Error{path + " is not a PNG file"};
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!info) {
    png_destroy_read_struct(&png, nullptr, nullptr);
    return Error{"libpng could not start", ErrorCode::kInternal};
  }
  Image<T> image;
  std::vector<png_bytep> rows;
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    return Error{path + " is a damaged PNG file"};
  }
  png_init_io(png, file.get());
  png_set_sig_bytes(png, 8);
  png_read_info(png, info);
  if (auto refused =
          refused_size(png_get_image_width(png, info), png_get_image_height(png, info), limits);
      !refused.empty()) {
    png_destroy_read_struct(&png, &info, nullptr);
    return Error{path + refused};
  }
  const int depth = png_get_bit_depth(png, info), type = png_get_color_type(png, info);
  const bool want_rgb = bit_depth == 8;
  const bool fits = want_rgb
                        ? depth == 8 && (type == PNG_COLOR_TYPE_RGB || type == PNG_COLOR_TYPE_RGBA)
                        : depth == 16 && type == PNG_COLOR_TYPE_GRAY;
  if (!fits) {
    png_destroy_read_struct(&png, &info, nullptr);
    return Error{path + (want_rgb ? " is not an 8-bit RGB image" : " is not a 16-bit grey image")};
  }
  if (type == PNG_COLOR_TYPE_RGBA) png_set_strip_alpha(png);
  if (bit_depth == 16) png_set_swap(png);
  const int passes = png_set_interlace_handling(png);
  png_read_update_info(png, info);
  image.width = static_cast<int>(png_get_image_width(png, info));
  image.height = static_cast<int>(png_get_image_height(png, info));
  image.channels = want_rgb ? 3 : 1;
  image.data.resize(static_cast<size_t>(image.width) * image.height * image.channels);
  rows.resize(image.height);
  for (int y = 0; y < image.height; ++y)
    rows[y] = reinterpret_cast<png_bytep>(image.data.data() +
                                          static_cast<size_t>(y) * image.width * image.channels);
  // The buffers were resized after the first jump point; a jump must land after that.
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    return Error{path + " is a damaged PNG file"};
  }
  // Row by row, so that a stop condition is polled while a large image decodes.
  bool stopped = false;
  for (int pass = 0; pass < passes && !stopped; ++pass)
    for (int y = 0; y < image.height && !stopped; ++y) {
      png_read_row(png, rows[y], nullptr);
      stopped = y % 16 == 15 && limits.stop.can_stop() && limits.stop.should_stop();
    }
  if (!stopped) png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  if (stopped) return Error{"decoding " + path + " was stopped", ErrorCode::kUnavailable};
  return image;
}

}  // namespace

Result<std::string> encode_png(const Image<uint8_t>& image) { return encode(image, 8); }
Result<std::string> encode_png(const Image<uint16_t>& image) {
  if (image.channels != 1) return Error{"a 16-bit PNG here holds one channel"};
  return encode(image, 16);
}
Result<bool> write_png(const std::string& path, const Image<uint8_t>& image) {
  return write_file(path, encode_png(image));
}
Result<bool> write_png(const std::string& path, const Image<uint16_t>& image) {
  return write_file(path, encode_png(image));
}
Result<Image<uint8_t>> read_rgb_png(const std::string& path, const DecodeLimits& limits) {
  return read<uint8_t>(path, 8, limits);
}
Result<Image<uint16_t>> read_depth_png(const std::string& path, const DecodeLimits& limits) {
  return read<uint16_t>(path, 16, limits);
}

std::vector<uint16_t> depth_to_tum(const std::vector<float>& metres) {
  std::vector<uint16_t> out(metres.size());
  for (size_t i = 0; i < metres.size(); ++i) {
    const double units = std::round(metres[i] * kTumDepthScale);
    out[i] = units >= 1 && units <= 65535 ? static_cast<uint16_t>(units) : 0;
  }
  return out;
}

std::vector<float> depth_from_tum(const std::vector<uint16_t>& units) {
  std::vector<float> out(units.size());
  for (size_t i = 0; i < units.size(); ++i) out[i] = static_cast<float>(units[i] / kTumDepthScale);
  return out;
}

}  // namespace adom::io
