// SPDX-License-Identifier: Apache-2.0
#include "adom/pile.h"

namespace adom {
namespace {

class ReplayArm final : public Arm {
 public:
  Result<bool> remove(int, const Eigen::Vector3d&, const StopCondition&) override { return true; }
};

class HardwarePile final : public Pile {
 public:
  explicit HardwarePile(RigParts parts) : parts_(std::move(parts)) {}

  // The current frame and what perception made of it; taken at creation and after each removal,
  // so that observing twice sees the same frame.
  // `stop` is the calling request's: the camera polls it only during this grab.
  Result<bool> look(const StopCondition& stop) {
    parts_.camera->stop_when(stop);
    auto frame = parts_.camera->grab();
    parts_.camera->stop_when({});
    if (!frame) return frame.failure();
    const CameraModel camera = parts_.camera->model();
    auto perception = perceive(*frame, camera, parts_.table, parts_.perception);
    if (!perception) return perception.failure();
    const std::vector<Plane> walls =
        parts_.world ? parts_.world->scene.walls : std::vector<Plane>{};
    const double friction = parts_.world ? parts_.world->scene.friction : kDefaultFriction;
    frame_ = std::move(frame).value();
    seen_ =
        perceived_observation(*perception, {{&frame_, camera}}, walls, friction, parts_.perception);
    return true;
  }

  const char* backend() const override { return "hardware"; }
  const PhysicsParams& physics() const override { return parts_.physics; }
  const Frame* frame() const override { return &frame_; }
  std::optional<CameraModel> camera() const override { return parts_.camera->model(); }
  std::optional<Scene> truth() const override {
    if (!parts_.world) return std::nullopt;
    return parts_.world->scene;
  }

  Result<Observation> observe(const ObserveOptions& options) override {
    if (options.knowledge != Knowledge::kPerceived)
      return Error{std::string("a hardware session knows only what its camera perceives, not ") +
                       to_string(options.knowledge) + " knowledge",
                   ErrorCode::kFailedPrecondition};
    return seen_;
  }

  Result<PileRemoval> remove(int id, const Eigen::Vector3d& approach, const StopCondition& stop,
                             const PoseSink&) override {
    if (!seen_.find(id))
      return Error{"box " + std::to_string(id) + " is not perceived in the current frame",
                   ErrorCode::kNotFound};
    const Observation before = seen_;
    if (auto done = parts_.arm->remove(id, approach, stop); !done) return done.failure();
    if (auto looked = look(stop); !looked)
      return Error{"the arm removed box " + std::to_string(id) +
                       " but the camera could not see the pile after: " + looked.error(),
                   ErrorCode::kUnavailable};
    PileRemoval out;
    out.removed = id;
    out.observed = measure_disturbance(before.as_scene(), seen_.as_scene());
    if (parts_.world && parts_.world->last_removal) out.truth = parts_.world->last_removal;
    return out;
  }

 private:
  RigParts parts_;
  Frame frame_;
  Observation seen_;
};

}  // namespace

std::unique_ptr<Arm> replay_arm() { return std::make_unique<ReplayArm>(); }

Result<std::unique_ptr<Pile>> hardware_pile(RigParts parts, const StopCondition& stop) {
  if (!parts.camera || !parts.arm) return Error{"a rig needs a camera and an arm"};
  if (auto e = parts.table.invalid_reason(); !e.empty()) return Error{"dimension table: " + e};
  auto pile = std::make_unique<HardwarePile>(std::move(parts));
  if (auto looked = pile->look(stop); !looked) return looked.failure();
  return std::unique_ptr<Pile>(std::move(pile));
}

}  // namespace adom
