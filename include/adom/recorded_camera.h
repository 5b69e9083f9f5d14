// SPDX-License-Identifier: Apache-2.0
#pragma once
// Frames captured from a real sensor with any tool, replayed: a folder in the TUM RGB-D layout
// (rgb/*.png 8-bit colour, depth/*.png 16-bit depth at depth_scale units per metre, and
// associations.txt pairing them, one "t_rgb rgb/F.png t_depth depth/F.png" per line) plus
// camera.json (adom.v1.CameraInfo: intrinsics and X_WC).

#include <memory>
#include <optional>
#include <string>

#include "adom/camera.h"
#include "adom/result.h"

namespace adom {

/// Checks the folder whole (camera.json, associations.txt, every file it names) before the first
/// frame, so a missing file fails here and not halfway through a session. grab() returns the
/// frames in order, then kUnavailable. With `confine_to`, every one of those files must resolve
/// (symbolic links followed) inside that folder, or the recording is refused.
Result<std::unique_ptr<Camera>> open_recorded_camera(const std::string& folder,
                                                     const std::string& confine_to = "");

/// `path` with every symbolic link resolved, when it exists and lies inside `root` (resolved
/// too); nothing otherwise.
std::optional<std::string> resolved_inside(const std::string& path, const std::string& root);

/// Appends a frame to a recording folder (created if need be), writing camera.json too.
Result<bool> record_frame(const std::string& folder, const CameraModel& camera, const Frame& frame);

}  // namespace adom
