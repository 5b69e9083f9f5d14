// SPDX-License-Identifier: Apache-2.0
#include "rig_request.h"

#include <filesystem>

#include "adom/io/proto.h"
#include "adom/io/rig_files.h"
#include "adom/quote.h"
#include "adom/recorded_camera.h"
#include "adom/render.h"

namespace adom::server {
namespace {

// A folder name relative to the recordings root that cannot climb out of it, by name or by a
// symbolic link (open_recorded_camera confines every file inside it the same way).
Result<std::string> recording_folder(const std::string& root, const std::string& name) {
  if (root.empty())
    return Error{"this server replays no recordings (start it with --recordings-dir)",
                 ErrorCode::kFailedPrecondition};
  const std::filesystem::path relative(name);
  if (name.empty() || relative.is_absolute() || name.find('\0') != std::string::npos)
    return Error{"recording must name a folder inside the server's recordings directory"};
  for (const auto& part : relative)
    if (part == "..") return Error{"recording must not leave the recordings directory ('..')"};
  const std::string folder = (std::filesystem::path(root) / relative).string();
  if (!resolved_inside(folder, root))
    return Error{"no recording " + adom::quoted(name) + " inside the server's recordings directory",
                 ErrorCode::kNotFound};
  return folder;
}

// The frames of every camera on the rig, held at once, against the session's budget.
Result<bool> frames_fit(const RigParts& parts, long budget) {
  const auto bytes_of = [](const Camera& camera) {
    const Intrinsics k = camera.model().intrinsics;
    return static_cast<double>(k.width) * k.height * kFrameBytesPerPixel;
  };
  double bytes = bytes_of(*parts.camera);
  for (const RigCamera& c : parts.more_cameras) bytes += bytes_of(*c.camera);
  if (bytes <= static_cast<double>(budget)) return true;
  const Intrinsics k = parts.camera->model().intrinsics;
  return Error{std::to_string(1 + parts.more_cameras.size()) + " frame(s) of " +
                   std::to_string(k.width) + " x " + std::to_string(k.height) + " take " +
                   std::to_string(static_cast<long>(bytes / (1 << 20))) +
                   " MiB; this server holds at most " + std::to_string(budget >> 20) +
                   " MiB of frames per session",
               ErrorCode::kResourceExhausted};
}

// A simulated rig's cameras after the first: each look renders and perceives every one.
constexpr int kMaxMoreCameras = 7;

}  // namespace

Result<std::unique_ptr<Pile>> rig_pile(const v1::Rig& rig, std::optional<Scene> truth,
                                       const PhysicsParams& physics, const RigLimits& limits,
                                       const RigDrivers& drivers, const StopCondition& stop) {
  RigParts parts;
  parts.physics = physics;
  if (rig.has_inflate()) parts.perception.inflate = rig.inflate();
  if (rig.has_contact_tolerance()) parts.perception.contact_tolerance = rig.contact_tolerance();
  parts.perception.refine_poses = rig.refine_poses();
  if (rig.has_uncertainty_pixels()) parts.perception.uncertainty_pixels = rig.uncertainty_pixels();
  if (auto e = parts.perception.invalid_reason(); !e.empty()) return Error{"rig: " + e};
  if (rig.has_simulated()) {
    if (!truth) return Error{"a simulated rig needs a pile: give a generator spec or a scene"};
    const v1::SimulatedRig& m = rig.simulated();
    if (m.more_viewpoints_size() > kMaxMoreCameras)
      return Error{"rig.simulated: at most " + std::to_string(kMaxMoreCameras) +
                   " more viewpoints"};
    SimulatedCameraOptions camera;
    if (m.has_viewpoint()) {
      auto eye = io::point_from_proto(m.viewpoint(), "rig.simulated.viewpoint");
      if (!eye) return eye.failure();
      camera.viewpoint = *eye;
    }
    if (m.has_depth_noise()) camera.depth_noise = m.depth_noise();
    if (m.has_noise_seed()) camera.noise_seed = m.noise_seed();
    auto world = std::make_shared<SimulatedWorld>(SimulatedWorld{*truth, physics, std::nullopt});
    // Each camera's markers are on the faces most turned to it (the perceived observer's rule).
    auto simulated = [&](const SimulatedCameraOptions& options) -> Result<RigCamera> {
      auto model = scene_camera(world->scene, options.viewpoint, options.intrinsics);
      if (!model) return Error{model.error()};
      auto table = marker_table_for(world->scene, model->position());
      if (!table) return Error{table.error()};
      auto cam = simulated_camera(world, *table, options);
      if (!cam) return Error{cam.error()};
      return RigCamera{std::move(cam).value(), *table};
    };
    auto first = simulated(camera);
    if (!first) return Error{"rig: " + first.error()};
    parts.camera = std::move(first->camera);
    parts.table = first->table;
    for (int k = 0; k < m.more_viewpoints_size(); ++k) {
      const std::string where = "rig.simulated.more_viewpoints[" + std::to_string(k) + "]";
      auto eye = io::point_from_proto(m.more_viewpoints(k), where);
      if (!eye) return eye.failure();
      SimulatedCameraOptions more = camera;
      more.viewpoint = *eye;
      more.noise_seed = camera.noise_seed + k + 1;
      auto extra = simulated(more);
      if (!extra) return Error{where + ": " + extra.error()};
      parts.more_cameras.push_back(std::move(extra).value());
    }
    parts.arm = simulated_arm(world);
    parts.world = world;
  } else if (rig.has_recorded()) {
    if (truth) return Error{"recorded frames carry their own pile: give no generator or scene"};
    auto folder = recording_folder(limits.recordings_dir, rig.recorded().recording());
    if (!folder) return folder.failure();
    auto table = io::from_proto(rig.recorded().table());
    if (!table) return Error{"rig.recorded.table: " + table.error()};
    if (table->codes.empty()) return Error{"rig.recorded.table lists no markers"};
    parts.table = *table;
    auto cam = open_recorded_camera(*folder, limits.recordings_dir);
    if (!cam) return Error{"rig.recorded: " + cam.error(), cam.code()};
    parts.camera = std::move(cam).value();
    parts.arm = replay_arm();
  } else if (rig.has_driver()) {
    const v1::DriverRig& m = rig.driver();
    if (truth) return Error{"a driver rig looks at a real pile: give no generator or scene"};
    const CameraDriver* camera = drivers.cameras.find(m.camera());
    if (!camera)
      return Error{"no camera driver " + adom::quoted(m.camera()) + " (this server has: " +
                       (drivers.cameras.list().empty() ? "none" : drivers.cameras.names()) + ")",
                   ErrorCode::kNotFound};
    const ArmDriver* arm = drivers.arms.find(m.arm());
    if (!arm)
      return Error{"no arm driver " + adom::quoted(m.arm()) +
                       " (this server has: " + drivers.arms.names() + ")",
                   ErrorCode::kNotFound};
    auto table = io::from_proto(m.table());
    if (!table) return Error{"rig.driver.table: " + table.error()};
    if (table->codes.empty()) return Error{"rig.driver.table lists no markers"};
    parts.table = *table;
    const DriverSettings settings(m.settings().begin(), m.settings().end());
    auto cam = camera->open(settings);
    if (!cam) return Error{"camera " + adom::quoted(m.camera()) + ": " + cam.error(), cam.code()};
    auto a = arm->open(settings);
    if (!a) return Error{"arm " + adom::quoted(m.arm()) + ": " + a.error(), a.code()};
    parts.camera = std::move(cam).value();
    parts.arm = std::move(a).value();
  } else {
    return Error{"a hardware session needs rig.simulated, rig.recorded or rig.driver"};
  }
  if (auto fits = frames_fit(parts, limits.frame_bytes); !fits) return fits.failure();
  auto pile = hardware_pile(std::move(parts), stop);
  if (!pile) return Error{"rig: " + pile.error(), pile.code()};
  return pile;
}

}  // namespace adom::server
