// SPDX-License-Identifier: Apache-2.0
#pragma once
// A camera-and-arm rig (the paper's Section V). Drivers sit behind Camera (camera.h) and Arm;
// the simulated rig drives both over one simulated world, so what the camera sees is what the
// arm changed. Real drivers plug in as shared libraries (docs/hardware.md).

#include <Eigen/Core>
#include <memory>

#include "adom/camera.h"
#include "adom/markers.h"
#include "adom/physics.h"
#include "adom/removal.h"
#include "adom/result.h"
#include "adom/scene.h"
#include "adom/selector.h"

namespace adom {

/// An arm that lifts a box out of the pile along an approach direction.
class Arm {
 public:
  virtual ~Arm() = default;
  /// Removes box `id` moving it along `approach` (unit, world). Fails with kFailedPrecondition
  /// when the box cannot leave that way (the gripper would sweep it through another box), with
  /// kUnavailable when the arm is gone, and changes nothing then.
  virtual Result<bool> remove(int id, const Eigen::Vector3d& approach,
                              const StopCondition& stop) = 0;
  /// 2 for an arm with a second hand, which can hold one box where it is while lifting another.
  virtual int hands() const { return 1; }
  /// With the second hand: holds `hold.id` where it is while lifting `id` along `approach`, then
  /// lifts the held box straight up or, with hold.release, lets it go. Called only when hands()
  /// is 2; fails and changes nothing as remove() does.
  virtual Result<bool> remove_holding(int id, const Hold& hold, const Eigen::Vector3d& approach,
                                      const StopCondition& stop) {
    (void)id, (void)hold, (void)approach, (void)stop;
    return Error{"this arm has one hand", ErrorCode::kInvalidArgument};
  }
  /// False for an arm that moves nothing (the replay arm of recorded frames): what the camera
  /// shows after its removal is what was recorded, not what the removal did.
  virtual bool moves_boxes() const { return true; }
};

/// The truth a simulated rig acts on: the pile and the physics its removals settle with.
struct SimulatedWorld {
  Scene scene;
  PhysicsParams physics;
  std::optional<Removal> last_removal;  // the physics' account of the latest removal
};

struct SimulatedCameraOptions {
  std::optional<Eigen::Vector3d> viewpoint;  // default_viewpoint of the initial pile when empty
  Intrinsics intrinsics;
  double depth_noise = 0.0;  // 1/m (render.h)
  uint64_t noise_seed = 1;   // frame k's noise is seeded with derive_seed(noise_seed, k)
};

/// The camera of a simulated rig: renders the world's pile with its markers. The camera is
/// fixed where it was placed, however the pile changes.
Result<std::unique_ptr<Camera>> simulated_camera(std::shared_ptr<SimulatedWorld> world,
                                                 const DimensionTable& markers,
                                                 const SimulatedCameraOptions& options);

/// The arm of a simulated rig, two hands: checks the sweep along the approach (steps of 5 mm
/// until the box is clear of every other body; blocked when it would sink more than 1 mm deeper
/// into one), then removes the box in the physics model and lets the pile settle. A held box's
/// own lift, straight up, is checked the same way in the pile without the lifted box.
std::unique_ptr<Arm> simulated_arm(std::shared_ptr<SimulatedWorld> world);

/// The id of the first body a box would sweep through moving along `approach` (0 for the ground,
/// -1 - k for wall k), or nothing when the way is clear.
std::optional<int> sweep_blocker(const Scene& scene, int id, const Eigen::Vector3d& approach);

}  // namespace adom
