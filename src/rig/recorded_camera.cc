// SPDX-License-Identifier: Apache-2.0
#include "adom/recorded_camera.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "adom/io/png.h"
#include "adom/io/proto.h"
#include "adom/io/rig_files.h"
#include "adom/quote.h"
#include "adom/scene_io.h"

namespace adom {
namespace {

namespace fs = std::filesystem;

struct Pair {
  double timestamp = 0;
  std::string rgb, depth;  // relative to the folder, or resolved (absolute) when confined
};

class RecordedCamera final : public Camera {
 public:
  RecordedCamera(fs::path folder, io::CameraFile file, std::vector<Pair> pairs)
      : folder_(std::move(folder)), file_(std::move(file)), pairs_(std::move(pairs)) {}

  CameraModel model() const override { return file_.camera; }

  Result<Frame> grab() override {
    if (next_ >= pairs_.size())
      return Error{"all " + std::to_string(pairs_.size()) + " recorded frames were replayed",
                   ErrorCode::kUnavailable};
    const Pair& pair = pairs_[next_++];
    // The header is checked against the intrinsics before any pixel buffer is allocated.
    const io::DecodeLimits limits{file_.camera.intrinsics.width, file_.camera.intrinsics.height,
                                  io::DecodeLimits{}.max_pixels, stop_condition()};
    auto rgb = io::read_rgb_png((folder_ / pair.rgb).string(), limits);
    if (!rgb) return rgb.failure();
    auto depth = io::read_depth_png((folder_ / pair.depth).string(), limits);
    if (!depth) return depth.failure();
    if (rgb->width != depth->width || rgb->height != depth->height)
      return Error{pair.rgb + " and " + pair.depth + " differ in size"};
    Frame frame;
    frame.width = rgb->width, frame.height = rgb->height;
    frame.rgb = std::move(rgb->data);
    frame.depth.resize(depth->data.size());
    for (size_t i = 0; i < depth->data.size(); ++i)
      frame.depth[i] = static_cast<float>(depth->data[i] / file_.depth_scale);
    frame.timestamp = pair.timestamp;
    if (auto e = frame.invalid_reason(file_.camera.intrinsics); !e.empty())
      return Error{pair.rgb + ": " + e};
    return frame;
  }

 private:
  fs::path folder_;
  io::CameraFile file_;
  std::vector<Pair> pairs_;
  size_t next_ = 0;
};

}  // namespace

std::optional<std::string> resolved_inside(const std::string& path, const std::string& root) {
  std::error_code ec;
  const fs::path real = fs::canonical(path, ec);
  if (ec) return std::nullopt;
  const fs::path real_root = fs::canonical(root, ec);
  if (ec) return std::nullopt;
  const auto [r, p] = std::mismatch(real_root.begin(), real_root.end(), real.begin(), real.end());
  if (r != real_root.end()) return std::nullopt;
  return real.string();
}

Result<std::unique_ptr<Camera>> open_recorded_camera(const std::string& folder,
                                                     const std::string& confine_to) {
  const fs::path dir(folder);
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    return Error{"no recording folder " + adom::quoted(folder), ErrorCode::kNotFound};
  // Files are opened by the paths resolved here, where they were checked.
  const auto confined = [&](const std::string& name) -> Result<fs::path> {
    // Absolute, so that folder_ / path is the path itself ("rec" given as a relative folder
    // once made "rec/rec/rgb/...").
    const fs::path path = fs::absolute(dir / name, ec);
    if (confine_to.empty()) return path;
    if (auto real = resolved_inside(path.string(), confine_to)) return fs::path(*real);
    return Error{
        "a file the recording names is not inside the recordings directory (a "
        "symbolic link or an absolute name leads out of it)",
        ErrorCode::kNotFound};
  };
  fs::path camera_json = dir / "camera.json", associations = dir / "associations.txt";
  for (fs::path* file : {&camera_json, &associations}) {
    if (!fs::exists(*file, ec)) continue;  // reported as missing below
    auto where = confined(file->filename().string());
    if (!where) return Error{file->filename().string() + ": " + where.error(), where.code()};
    *file = *where;
  }
  auto file = io::load_camera_file(camera_json.string());
  if (!file) return file.failure();
  std::ifstream list(associations);
  if (!list)
    return Error{folder + " has no associations.txt (the TUM RGB-D pairing of colour and depth)",
                 ErrorCode::kNotFound};
  std::vector<Pair> pairs;
  std::string line;
  for (int n = 1; std::getline(list, line); ++n) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    Pair p;
    double t_depth;
    if (!(fields >> p.timestamp >> p.rgb >> t_depth >> p.depth))
      return Error{"associations.txt line " + std::to_string(n) +
                   ": expected 't_rgb rgb/F.png t_depth depth/F.png'"};
    for (std::string* f : {&p.rgb, &p.depth}) {
      if (!fs::is_regular_file(dir / *f, ec))
        return Error{"associations.txt line " + std::to_string(n) + " names " + adom::quoted(*f) +
                         ", which is not in " + adom::quoted(folder),
                     ErrorCode::kNotFound};
      auto where = confined(*f);
      if (!where)
        return Error{"associations.txt line " + std::to_string(n) + ": " + where.error(),
                     where.code()};
      *f = where->string();
    }
    pairs.push_back(p);
  }
  if (pairs.empty()) return Error{folder + "/associations.txt lists no frames"};
  return std::unique_ptr<Camera>(
      new RecordedCamera(dir, std::move(file).value(), std::move(pairs)));
}

Result<bool> record_frame(const std::string& folder, const CameraModel& camera,
                          const Frame& frame) {
  if (auto e = frame.invalid_reason(camera.intrinsics); !e.empty()) return Error{e};
  const fs::path dir(folder);
  std::error_code ec;
  fs::create_directories(dir / "rgb", ec);
  fs::create_directories(dir / "depth", ec);
  if (ec) return Error{"cannot create " + folder + ": " + ec.message(), ErrorCode::kNotFound};
  char stamp[40];
  std::snprintf(stamp, sizeof stamp, "%.6f", frame.timestamp);
  const std::string rgb = std::string("rgb/") + stamp + ".png";
  const std::string depth = std::string("depth/") + stamp + ".png";
  if (auto w = io::write_png((dir / rgb).string(),
                             io::Image<uint8_t>{frame.width, frame.height, 3, frame.rgb});
      !w)
    return w;
  if (auto w = io::write_png(
          (dir / depth).string(),
          io::Image<uint16_t>{frame.width, frame.height, 1, io::depth_to_tum(frame.depth)});
      !w)
    return w;
  if (auto w = write_text_file((dir / "camera.json").string(),
                               io::to_json(io::to_proto(camera, io::kTumDepthScale)));
      !w)
    return w;
  std::ofstream list(dir / "associations.txt", std::ios::app);
  list << stamp << ' ' << rgb << ' ' << stamp << ' ' << depth << '\n';
  if (!list) return Error{"cannot append to " + folder + "/associations.txt"};
  return true;
}

}  // namespace adom
