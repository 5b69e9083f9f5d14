// SPDX-License-Identifier: Apache-2.0
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "adom/kinect.h"
#include "adom/quote.h"

namespace adom {
namespace {

namespace fs = std::filesystem;

constexpr double kA = 3.3309495161, kB = -0.0030711016;
constexpr double kNearest = 0.4, kFarthest = 10.0;  // m: the sensor's working range

std::string pgm_header() { return "P5 640 480 65535\n"; }
std::string ppm_header() { return "P6 640 480 255\n"; }

Result<bool> write_file(const fs::path& path, const std::string& header, const char* data,
                        size_t bytes) {
  std::ofstream out(path, std::ios::binary);
  out << header;
  out.write(data, static_cast<std::streamsize>(bytes));
  if (!out) return Error{"cannot write " + adom::quoted(path.string())};
  return true;
}

// The one-line header fakenect reads: "P5 640 480 65535" or "P6 640 480 255".
Result<bool> check_file(const fs::path& path, char type) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Error{"the dump lists " + adom::quoted(path.string()) + ", which cannot be read"};
  std::string header;
  std::getline(in, header);
  std::istringstream fields(header);
  std::string magic;
  int width = 0, height = 0, max = 0;
  fields >> magic >> width >> height >> max;
  const bool depth = type == 'd';
  if (magic != (depth ? "P5" : "P6") || max != (depth ? 65535 : 255))
    return Error{adom::quoted(path.string()) + " is not a fakenect " +
                 (depth ? "depth" : "colour") + " dump (its header is " + adom::quoted(header) +
                 ")"};
  if (width != kKinectWidth || height != kKinectHeight)
    return Error{adom::quoted(path.string()) + " is " + std::to_string(width) + "x" +
                 std::to_string(height) + "; the Kinect's frames are 640x480"};
  const auto body = static_cast<std::uintmax_t>(kKinectWidth * kKinectHeight * (depth ? 2 : 3));
  std::error_code ec;
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec || size != header.size() + 1 + body)
    return Error{adom::quoted(path.string()) + " holds " + std::to_string(ec ? 0 : size) +
                 " bytes, not the header and the " + std::to_string(body) + " of a frame"};
  return true;
}

}  // namespace

float kinect_depth(uint16_t disparity) {
  if (disparity >= kKinectNoDisparity) return 0.0f;
  const double denominator = kA + kB * disparity;
  if (denominator <= 0) return 0.0f;
  const double z = 1.0 / denominator;
  return z < kNearest || z > kFarthest ? 0.0f : static_cast<float>(z);
}

uint16_t kinect_disparity(float depth) {
  if (!(depth >= kNearest && depth <= kFarthest)) return kKinectNoDisparity;
  const long raw = std::lround((1.0 / depth - kA) / kB);
  // The rounding is on 1/z, so check the neighbour in z itself.
  long best = raw;
  for (long r = raw - 1; r <= raw + 1; ++r)
    if (r >= 0 && r < kKinectNoDisparity &&
        std::abs(kinect_depth(static_cast<uint16_t>(r)) - depth) <
            std::abs(kinect_depth(static_cast<uint16_t>(best)) - depth))
      best = r;
  return kinect_depth(static_cast<uint16_t>(best)) == 0.0f ? kKinectNoDisparity
                                                           : static_cast<uint16_t>(best);
}

double kinect_depth_error(double depth) {
  const double raw = (1.0 / depth - kA) / kB;
  const double below = 1.0 / (kA + kB * std::floor(raw)), above = 1.0 / (kA + kB * std::ceil(raw));
  return std::max(0.5 * (above - below), 0.0);
}

Result<bool> write_fakenect_frame(const std::string& folder, const Frame& frame, int index) {
  if (frame.width != kKinectWidth || frame.height != kKinectHeight)
    return Error{"a fakenect dump holds 640x480 frames; this one is " +
                 std::to_string(frame.width) + "x" + std::to_string(frame.height)};
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (ec) return Error{"cannot create " + adom::quoted(folder) + ": " + ec.message()};
  std::vector<uint16_t> disparity(frame.depth.size());
  for (size_t i = 0; i < disparity.size(); ++i) disparity[i] = kinect_disparity(frame.depth[i]);
  // fakenect copies the bytes as they are, so they are the machine's order: little-endian here.
  char name[96];
  const auto ticks = static_cast<unsigned>(std::llround(frame.timestamp * kKinectClockHz));
  std::string lines;
  std::snprintf(name, sizeof name, "d-%.6f-%u-%d.pgm", frame.timestamp, ticks, index);
  lines += std::string(name) + "\n";
  if (auto w = write_file(fs::path(folder) / name, pgm_header(),
                          reinterpret_cast<const char*>(disparity.data()), disparity.size() * 2);
      !w)
    return w;
  std::snprintf(name, sizeof name, "r-%.6f-%u-%d.ppm", frame.timestamp + 1e-6, ticks, index);
  lines += std::string(name) + "\n";
  if (auto w = write_file(fs::path(folder) / name, ppm_header(),
                          reinterpret_cast<const char*>(frame.rgb.data()), frame.rgb.size());
      !w)
    return w;
  std::ofstream index_file(fs::path(folder) / "INDEX.txt", std::ios::app);
  index_file << lines;
  if (!index_file) return Error{"cannot append to " + adom::quoted(folder + "/INDEX.txt")};
  return true;
}

Result<int> check_fakenect_dump(const std::string& folder) {
  const fs::path index_path = fs::path(folder) / "INDEX.txt";
  std::ifstream index(index_path);
  if (!index)
    return Error{adom::quoted(folder) + " is not a fakenect dump: it has no INDEX.txt",
                 ErrorCode::kNotFound};
  int depth = 0, colour = 0;
  std::string line;
  while (std::getline(index, line)) {
    if (line.empty()) continue;
    const char type = line[0];
    if (line.size() < 2 || line[1] != '-' || (type != 'd' && type != 'r' && type != 'a'))
      return Error{index_path.string() + " lists " + adom::quoted(line) +
                   ", not a d-, r- or a- file"};
    if (type == 'a') continue;  // accelerometer states: fakenect checks their size itself
    if (auto ok = check_file(fs::path(folder) / line, type); !ok) return ok.failure();
    (type == 'd' ? depth : colour) += 1;
  }
  if (depth == 0 || colour == 0)
    return Error{adom::quoted(folder) + ": the dump needs a depth and a colour frame (it has " +
                 std::to_string(depth) + " and " + std::to_string(colour) + ")"};
  return std::min(depth, colour);
}

}  // namespace adom
