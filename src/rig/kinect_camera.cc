// SPDX-License-Identifier: Apache-2.0
#include "rig/kinect_camera.h"

#include <dlfcn.h>
#include <libfreenect.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <set>

#include "adom/kinect.h"
#include "adom/quote.h"

namespace adom {
namespace {

// libfreenect's contexts are independent, but fakenect's replay state is one per process and a
// device opens once: every call into the library holds this lock.
std::mutex& library_mutex() {
  static std::mutex m;
  return m;
}
std::set<std::string>& devices_in_use() {
  static std::set<std::string> in_use;
  return in_use;
}

// fakenect is the same API under the same soname: which one the loader chose is where
// freenect_init lives. It asserts (ends the process) on any depth format but 11-bit and exits on
// a missing dump, so adom checks for it first.
bool replaying_fakenect() {
  Dl_info info{};
  void* symbol = dlsym(RTLD_DEFAULT, "freenect_init");
  return symbol && dladdr(symbol, &info) != 0 && info.dli_fname &&
         std::string(info.dli_fname).find("fakenect") != std::string::npos;
}

Result<std::vector<double>> numbers(const DriverSettings& s, const std::string& key, size_t n) {
  const std::string& text = s.at(key);
  if (text.size() > 64 * n)
    return Error{"kinect setting " + key + " is " + std::to_string(text.size()) +
                 " bytes long; it takes " + std::to_string(n) + " numbers"};
  std::vector<double> v;
  // Every item between commas is a number written out whole: an empty one (a trailing comma), a
  // NUL byte or trailing text is refused, not read as far as strtod goes.
  for (size_t at = 0;;) {
    const size_t comma = std::min(text.find(',', at), text.size());
    const std::string item = text.substr(at, comma - at);
    char* end = nullptr;
    const double x = std::strtod(item.c_str(), &end);
    if (item.empty() || end != item.c_str() + item.size() || !std::isfinite(x))
      return Error{"kinect setting " + key + ": " + adom::quoted(item) + " is not a finite number"};
    v.push_back(x);
    if (comma == text.size()) break;
    at = comma + 1;
  }
  if (v.size() != n)
    return Error{"kinect setting " + key + " takes " + std::to_string(n) + " numbers, not " +
                 std::to_string(v.size())};
  return v;
}

struct KinectSettings {
  int index = 0;
  std::string serial;
  bool disparity = false;
  CameraModel model;
  double timeout = 2.0;
};

Result<KinectSettings> parse(const DriverSettings& s, bool fakenect) {
  static const std::set<std::string> known{"index", "serial", "depth", "fx",     "fy",     "cx",
                                           "cy",    "pose",   "eye",   "target", "timeout"};
  for (const auto& [key, value] : s)
    if (!known.count(key))
      return Error{"the kinect camera has no setting " + adom::quoted(key) +
                   " (index, serial, depth, fx, fy, cx, cy, pose or eye and target, timeout)"};
  KinectSettings k;
  if (s.count("index") && s.count("serial")) return Error{"kinect: give index or serial, not both"};
  if (s.count("index")) {
    auto v = numbers(s, "index", 1);
    if (!v) return v.failure();
    if ((*v)[0] < 0 || (*v)[0] > 15 || (*v)[0] != std::floor((*v)[0]))
      return Error{"kinect setting index must be a device number 0-15"};
    k.index = static_cast<int>((*v)[0]);
  }
  if (s.count("serial")) {
    // A Kinect's serial is 16 letters and digits ("A00364A03594049A"); nothing else is looked for.
    k.serial = s.at("serial");
    if (k.serial.empty() || k.serial.size() > 32 ||
        !std::all_of(k.serial.begin(), k.serial.end(),
                     [](unsigned char c) { return std::isalnum(c) != 0; }))
      return Error{"kinect setting serial is 1-32 letters and digits, not " +
                   adom::quoted(k.serial)};
  }
  const std::string depth = s.count("depth") ? s.at("depth")
                            : fakenect       ? "disparity"
                                             : "registered";
  if (depth != "registered" && depth != "disparity")
    return Error{"kinect setting depth is registered or disparity, not " + adom::quoted(depth)};
  if (fakenect && depth == "registered")
    return Error{"kinect: fakenect replays 11-bit disparity only; use depth=disparity"};
  k.disparity = depth == "disparity";
  Intrinsics& in = k.model.intrinsics;
  for (auto [key, field] :
       {std::pair{"fx", &in.fx}, {"fy", &in.fy}, {"cx", &in.cx}, {"cy", &in.cy}}) {
    if (!s.count(key)) continue;
    auto v = numbers(s, key, 1);
    if (!v) return v.failure();
    *field = (*v)[0];
  }
  if (auto why = k.model.intrinsics.invalid_reason(); !why.empty()) return Error{"kinect: " + why};
  if (s.count("pose") == (s.count("eye") || s.count("target")))
    return Error{
        "kinect: say where the camera is, with pose=x,y,z,qw,qx,qy,qz or eye=x,y,z and "
        "target=x,y,z (one of the two)"};
  if (s.count("pose")) {
    auto v = numbers(s, "pose", 7);
    if (!v) return v.failure();
    const auto& p = *v;
    const Eigen::Quaterniond q(p[3], p[4], p[5], p[6]);
    if (std::abs(q.norm() - 1.0) > 1e-6)
      return Error{"kinect setting pose: the quaternion qw,qx,qy,qz must have unit length"};
    k.model.X_WC = Eigen::Translation3d(p[0], p[1], p[2]) * q.normalized();
  } else {
    if (!s.count("eye") || !s.count("target")) return Error{"kinect: eye needs target, and back"};
    auto eye = numbers(s, "eye", 3);
    if (!eye) return eye.failure();
    auto target = numbers(s, "target", 3);
    if (!target) return target.failure();
    auto X = look_at({(*eye)[0], (*eye)[1], (*eye)[2]}, {(*target)[0], (*target)[1], (*target)[2]});
    if (!X) return Error{"kinect: " + X.error()};
    k.model.X_WC = *X;
  }
  if (s.count("timeout")) {
    auto v = numbers(s, "timeout", 1);
    if (!v) return v.failure();
    if ((*v)[0] <= 0 || (*v)[0] > 60) return Error{"kinect setting timeout is 0-60 s"};
    k.timeout = (*v)[0];
  }
  return k;
}

std::string number(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

class KinectCamera final : public Camera {
 public:
  KinectCamera(KinectSettings settings, std::string device)
      : settings_(std::move(settings)), device_(std::move(device)) {}
  ~KinectCamera() override {
    std::lock_guard lock(library_mutex());
    if (dev_) {
      freenect_stop_depth(dev_);
      freenect_stop_video(dev_);
      freenect_close_device(dev_);
    }
    if (ctx_) freenect_shutdown(ctx_);
    devices_in_use().erase(device_);
  }

  // Called with the library lock held.
  Result<bool> start() {
    if (freenect_init(&ctx_, nullptr) < 0)
      return Error{"libfreenect could not start (USB)", ErrorCode::kUnavailable};
    // The library's own messages go through our log, contained like every other line.
    freenect_set_log_callback(ctx_, [](freenect_context*, freenect_loglevel level, const char* m) {
      const std::string_view text = m ? m : "";
      const auto line =
          "libfreenect: " + adom::escaped(text.substr(0, text.find_last_not_of('\n') + 1), 512);
      spdlog::log(level <= FREENECT_LOG_ERROR    ? spdlog::level::err
                  : level <= FREENECT_LOG_NOTICE ? spdlog::level::warn
                                                 : spdlog::level::debug,
                  "{}", line);
    });
    freenect_set_log_level(ctx_, FREENECT_LOG_NOTICE);
    freenect_select_subdevices(ctx_, FREENECT_DEVICE_CAMERA);
    const int found = freenect_num_devices(ctx_);
    if (!settings_.serial.empty()) {
      if (freenect_open_device_by_camera_serial(ctx_, &dev_, settings_.serial.c_str()) < 0)
        return Error{"no Kinect with serial " + adom::quoted(settings_.serial) + " (" +
                         std::to_string(found) + " found)",
                     ErrorCode::kNotFound};
    } else {
      if (settings_.index >= found)
        return Error{"no Kinect at index " + std::to_string(settings_.index) + " (" +
                         std::to_string(found) + " found)",
                     ErrorCode::kNotFound};
      if (freenect_open_device(ctx_, &dev_, settings_.index) < 0)
        return Error{"the Kinect at index " + std::to_string(settings_.index) +
                         " could not be opened (in use, or no USB permission)",
                     ErrorCode::kUnavailable};
    }
    const freenect_frame_mode depth = freenect_find_depth_mode(
        FREENECT_RESOLUTION_MEDIUM,
        settings_.disparity ? FREENECT_DEPTH_11BIT : FREENECT_DEPTH_REGISTERED);
    const freenect_frame_mode video =
        freenect_find_video_mode(FREENECT_RESOLUTION_MEDIUM, FREENECT_VIDEO_RGB);
    if (!depth.is_valid || !video.is_valid || freenect_set_depth_mode(dev_, depth) < 0 ||
        freenect_set_video_mode(dev_, video) < 0)
      return Error{"the Kinect refused its 640x480 depth and colour modes",
                   ErrorCode::kUnavailable};
    freenect_set_user(dev_, this);
    freenect_set_depth_callback(dev_, &KinectCamera::on_depth);
    freenect_set_video_callback(dev_, &KinectCamera::on_video);
    if (freenect_start_depth(dev_) < 0 || freenect_start_video(dev_) < 0)
      return Error{"the Kinect's streams did not start", ErrorCode::kUnavailable};
    return true;
  }

  CameraModel model() const override { return settings_.model; }

  Result<Frame> grab() override {
    std::lock_guard lock(library_mutex());
    have_depth_ = have_video_ = false;
    const auto deadline =
        std::chrono::steady_clock::now() + std::chrono::duration<double>(settings_.timeout);
    while (!(have_depth_ && have_video_)) {
      if (stop_condition().should_stop())
        return Error{"the grab was stopped", ErrorCode::kUnavailable};
      if (std::chrono::steady_clock::now() > deadline)
        return Error{"no frame from the Kinect in " + std::to_string(settings_.timeout) + " s",
                     ErrorCode::kUnavailable};
      timeval wait{0, 100000};
      if (freenect_process_events_timeout(ctx_, &wait) < 0)
        return Error{"the Kinect has no more frames (unplugged, or the end of a replay)",
                     ErrorCode::kUnavailable};
    }
    frame_.timestamp = static_cast<double>(ticks_) / kKinectClockHz;
    return frame_;
  }

 private:
  static void on_depth(freenect_device* dev, void* data, uint32_t timestamp) {
    auto* self = static_cast<KinectCamera*>(freenect_get_user(dev));
    const auto* raw = static_cast<const uint16_t*>(data);
    Frame& f = self->frame_;
    f.width = kKinectWidth, f.height = kKinectHeight;
    f.depth.resize(static_cast<size_t>(kKinectWidth) * kKinectHeight);
    for (size_t i = 0; i < f.depth.size(); ++i)
      f.depth[i] = self->settings_.disparity ? kinect_depth(raw[i]) : raw[i] * 1e-3f;
    // The 32-bit 60 MHz clock wraps every 71.6 s; frames come far more often than that.
    self->ticks_ =
        self->started_ ? self->ticks_ + static_cast<uint32_t>(timestamp - self->last_) : timestamp;
    self->started_ = true, self->last_ = timestamp;
    self->have_depth_ = true;
  }
  static void on_video(freenect_device* dev, void* data, uint32_t) {
    auto* self = static_cast<KinectCamera*>(freenect_get_user(dev));
    const auto* rgb = static_cast<const uint8_t*>(data);
    self->frame_.rgb.assign(rgb, rgb + static_cast<size_t>(kKinectWidth) * kKinectHeight * 3);
    self->have_video_ = true;
  }

  KinectSettings settings_;
  std::string device_;
  freenect_context* ctx_ = nullptr;
  freenect_device* dev_ = nullptr;
  Frame frame_;
  bool have_depth_ = false, have_video_ = false, started_ = false;
  uint32_t last_ = 0;
  uint64_t ticks_ = 0;
};

}  // namespace

DriverSettings kinect_placement(const CameraModel& camera) {
  const Intrinsics& k = camera.intrinsics;
  const Eigen::Vector3d p = camera.X_WC.translation();
  const Eigen::Quaterniond q(camera.X_WC.linear());
  std::string pose;
  for (double x : {p.x(), p.y(), p.z(), q.w(), q.x(), q.y(), q.z()})
    pose += (pose.empty() ? "" : ",") + number(x);
  return {{"fx", number(k.fx)},
          {"fy", number(k.fy)},
          {"cx", number(k.cx)},
          {"cy", number(k.cy)},
          {"pose", pose}};
}

Result<std::unique_ptr<Camera>> open_kinect_camera(const DriverSettings& settings) {
  const bool fakenect = replaying_fakenect();
  auto parsed = parse(settings, fakenect);
  if (!parsed) return parsed.failure();
  std::string device = parsed->serial.empty() ? "index " + std::to_string(parsed->index)
                                              : "serial " + parsed->serial;
  std::unique_lock lock(library_mutex());
  if (fakenect) {
    // fakenect reads FAKENECT_PATH once per process and never rewinds, so one replay a process.
    const char* path = std::getenv("FAKENECT_PATH");
    if (!path)
      return Error{
          "libfreenect here is fakenect, which replays the dump named by FAKENECT_PATH; "
          "it is not set",
          ErrorCode::kFailedPrecondition};
    static std::string replayed;
    if (!replayed.empty())
      return Error{"fakenect replays one dump a process, and " + adom::quoted(replayed) +
                       " was opened already",
                   ErrorCode::kFailedPrecondition};
    if (auto dump = check_fakenect_dump(path); !dump) return dump.failure();
    replayed = path;
    device = "fakenect";
  }
  if (!devices_in_use().insert(device).second)
    return Error{"the Kinect at " + device + " is in use by another session",
                 ErrorCode::kFailedPrecondition};
  auto camera = std::make_unique<KinectCamera>(std::move(*parsed), device);
  if (auto started = camera->start(); !started) {
    lock.unlock();  // the camera's destructor takes the lock to close what did start
    return started.failure();
  }
  return std::unique_ptr<Camera>(std::move(camera));
}

}  // namespace adom
