// SPDX-License-Identifier: Apache-2.0
#pragma once
// CreateSessionRequest.rig, validated at the boundary into a hardware Pile.

#include <memory>
#include <string>

#include "adom/pile.h"
#include "adom/rig_drivers.h"
#include "adom/v1/pile_service.pb.h"

namespace adom::server {

/// What a rig may use on this server.
struct RigLimits {
  /// Recorded folders are looked up inside it only, every file they open resolved (symbolic links
  /// followed) and refused outside it; empty: recorded rigs refused.
  std::string recordings_dir;
  /// A session's frame (colour and depth as held, kFrameBytesPerPixel a pixel) may take this
  /// much; a camera whose intrinsics promise more is refused before its first frame.
  long frame_bytes = 64L << 20;
};
/// Colour (3 bytes) and depth (a float) per pixel, as a session holds its current frame.
inline constexpr long kFrameBytesPerPixel = 7;

/// `truth` is the generated or given pile (a simulated rig's world), empty for recorded frames
/// and drivers; driver rigs open `drivers`' devices. The first frame is grabbed under `stop`.
Result<std::unique_ptr<Pile>> rig_pile(const v1::Rig& rig, std::optional<Scene> truth,
                                       const PhysicsParams& physics, const RigLimits& limits,
                                       const RigDrivers& drivers, const StopCondition& stop);

}  // namespace adom::server
