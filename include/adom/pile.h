// SPDX-License-Identifier: Apache-2.0
#pragma once
// A pile a session works on, whatever it is made of: a simulated pile (the physics model is the
// truth), or a camera-and-arm rig (what the camera perceives; the truth too when the rig is
// simulated). The server's sessions hold one and stay the same for both.

#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "adom/markers.h"
#include "adom/metrics.h"
#include "adom/observation.h"
#include "adom/perception.h"
#include "adom/physics.h"
#include "adom/removal.h"
#include "adom/result.h"
#include "adom/rig.h"
#include "adom/selector.h"

namespace adom {

/// The pile while a removal settles (simulated physics only), for watchers.
struct PilePoses {
  int removing = 0;
  double sim_time = 0.0;  // s since the removal started
  Scene scene;
};
using PoseSink = std::function<void(const PilePoses&)>;

struct PileRemoval {
  int removed = 0;
  int held = 0;  // the box the second hand held (0: none); removed too unless released
  bool released = false;
  std::optional<Removal> truth;         // the physics' account, where there is a physics model
  std::optional<Disturbance> observed;  // between the perceived observations before and after
};

class Pile {
 public:
  virtual ~Pile() = default;
  virtual const char* backend() const = 0;  // "simulated" or "hardware"
  /// The engine and parameters of DBA's rollouts on this pile.
  virtual const PhysicsParams& physics() const = 0;
  /// A hardware pile knows only what its camera perceives: other knowledge modes are refused
  /// (kFailedPrecondition).
  virtual Result<Observation> observe(const ObserveOptions& options) = 0;
  /// Lifts box `id` along `approach`; with `hold`, a second hand holds that box meanwhile
  /// (removal.h). Fails with kNotFound for a box that is not (or no longer) there,
  /// kInvalidArgument for a hold that cannot be (invalid_hold_reason, an arm with one hand),
  /// kFailedPrecondition when the arm cannot lift it that way; the pile is unchanged then.
  virtual Result<PileRemoval> remove(int id, const Hold& hold, const Eigen::Vector3d& approach,
                                     const StopCondition& stop, const PoseSink& poses) = 0;
  /// The true pile, where the backend has one.
  virtual std::optional<Scene> truth() const = 0;
  /// The latest camera frame, for piles that have a camera.
  virtual const Frame* frame() const { return nullptr; }
  /// The camera that took it (intrinsics and pose), for piles that have a camera.
  virtual std::optional<CameraModel> camera() const { return std::nullopt; }
  /// Why no removal can change the pile as this backend sees it (empty: one can): a task, which
  /// plans on what each removal did, is refused on such a pile before its first removal.
  virtual std::string unchangeable_reason() const { return {}; }
};

std::unique_ptr<Pile> simulated_pile(Scene scene, PhysicsParams physics);

/// A further camera on the rig, with the markers as it sees them: each look perceives its
/// frame too and fuses what every camera found into one observation (a box seen by several
/// appears once; the occupancy map takes every camera's rays).
struct RigCamera {
  std::unique_ptr<Camera> camera;
  DimensionTable table;
};

struct RigParts {
  std::unique_ptr<Camera> camera;
  std::unique_ptr<Arm> arm;
  DimensionTable table;
  std::vector<RigCamera> more_cameras;
  PerceptionOptions perception;
  PhysicsParams physics;                  // DBA's rollouts on the perceived pile
  std::shared_ptr<SimulatedWorld> world;  // the truth of a simulated rig; empty otherwise
};

/// Grabs the first frame (polling `stop` while it waits or decodes); fails when the camera cannot
/// give one or perception refuses it.
Result<std::unique_ptr<Pile>> hardware_pile(RigParts parts, const StopCondition& stop = {});

/// An arm for recorded frames: the recording was made with a real arm, so every removal
/// succeeds and the next frame shows the pile after it.
std::unique_ptr<Arm> replay_arm();

}  // namespace adom
