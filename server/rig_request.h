// SPDX-License-Identifier: Apache-2.0
#pragma once
// CreateSessionRequest.rig, validated at the boundary into a hardware Pile.

#include <memory>
#include <string>

#include "adom/pile.h"
#include "adom/rig_drivers.h"
#include "adom/v1/pile_service.pb.h"

namespace adom::server {

/// `truth` is the generated or given pile (a simulated rig's world), empty for recorded frames
/// and drivers; recorded folders are looked up inside `recordings_dir` only (empty: recorded
/// rigs refused); driver rigs open `drivers`' devices.
Result<std::unique_ptr<Pile>> rig_pile(const v1::Rig& rig, std::optional<Scene> truth,
                                       const PhysicsParams& physics,
                                       const std::string& recordings_dir,
                                       const RigDrivers& drivers);

}  // namespace adom::server
