// SPDX-License-Identifier: Apache-2.0
#include "adom/pile.h"

namespace adom {
namespace {

class ReplayArm final : public Arm {
 public:
  Result<bool> remove(int, const Eigen::Vector3d&, const StopCondition&) override { return true; }
  bool moves_boxes() const override { return false; }
};

class HardwarePile final : public Pile {
 public:
  explicit HardwarePile(RigParts parts) : parts_(std::move(parts)) {}

  // The current frames and what perception made of them; taken at creation and after each
  // removal, so that observing twice sees the same frames.
  // `stop` is the calling request's: each camera polls it only during its grab.
  Result<bool> look(const StopCondition& stop) {
    std::vector<Frame> frames;
    std::vector<CameraModel> models;
    std::vector<Perception> perceptions;
    auto grab = [&](Camera& camera, const DimensionTable& table) -> Result<bool> {
      camera.stop_when(stop);
      auto frame = camera.grab();
      camera.stop_when({});
      if (!frame) return frame.failure();
      models.push_back(camera.model());
      auto perception = perceive(*frame, models.back(), table, parts_.perception);
      if (!perception) return perception.failure();
      frames.push_back(std::move(frame).value());
      perceptions.push_back(std::move(perception).value());
      return true;
    };
    if (auto done = grab(*parts_.camera, parts_.table); !done) return done.failure();
    for (size_t k = 0; k < parts_.more_cameras.size(); ++k)
      if (auto done = grab(*parts_.more_cameras[k].camera, parts_.more_cameras[k].table); !done)
        return Error{"camera " + std::to_string(k + 2) + ": " + done.error(), done.code()};
    const std::vector<Plane> walls =
        parts_.world ? parts_.world->scene.walls : std::vector<Plane>{};
    const double friction = parts_.world ? parts_.world->scene.friction : kDefaultFriction;
    frames_ = std::move(frames);
    std::vector<View> views;
    for (size_t k = 0; k < frames_.size(); ++k) views.push_back({&frames_[k], models[k]});
    auto seen = perceived_observation(fuse_perceptions(perceptions), views, walls, friction,
                                      parts_.perception);
    if (!seen) return seen.failure();
    seen_ = std::move(seen).value();
    return true;
  }

  const char* backend() const override { return "hardware"; }
  const PhysicsParams& physics() const override { return parts_.physics; }
  const Frame* frame() const override { return &frames_.front(); }
  std::optional<CameraModel> camera() const override { return parts_.camera->model(); }
  std::optional<Scene> truth() const override {
    if (!parts_.world) return std::nullopt;
    return parts_.world->scene;
  }
  std::string unchangeable_reason() const override {
    if (parts_.arm->moves_boxes()) return {};
    return "this session's arm moves nothing (it replays recorded frames): the frame after a "
           "removal is the recording's next, whatever box was chosen, so a task cannot run on it "
           "(observe, select and remove can; a rig with an arm that lifts boxes runs tasks)";
  }

  Result<Observation> observe(const ObserveOptions& options) override {
    if (options.knowledge != Knowledge::kPerceived)
      return Error{std::string("a hardware session knows only what its camera perceives, not ") +
                       to_string(options.knowledge) + " knowledge",
                   ErrorCode::kFailedPrecondition};
    return seen_;
  }

  Result<PileRemoval> remove(int id, const Hold& hold, const Eigen::Vector3d& approach,
                             const StopCondition& stop, const PoseSink&) override {
    if (!seen_.find(id))
      return Error{"box " + std::to_string(id) + " is not perceived in the current frame",
                   ErrorCode::kNotFound};
    if (hold.id != 0 && parts_.arm->hands() < 2)
      return Error{"this rig's arm has one hand: it cannot hold box " + std::to_string(hold.id) +
                       " while it lifts box " + std::to_string(id),
                   ErrorCode::kInvalidArgument};
    if (auto why = invalid_hold_reason(seen_.as_scene(), id, hold); !why.empty())
      return Error{why, ErrorCode::kInvalidArgument};
    const Observation before = seen_;
    if (auto done = hold.id ? parts_.arm->remove_holding(id, hold, approach, stop)
                            : parts_.arm->remove(id, approach, stop);
        !done)
      return done.failure();
    if (auto looked = look(stop); !looked)
      return Error{"the arm removed box " + std::to_string(id) +
                       " but the camera could not see the pile after: " + looked.error(),
                   ErrorCode::kUnavailable};
    PileRemoval out;
    out.removed = id;
    out.held = hold.id;
    out.released = hold.release;
    out.observed = measure_disturbance(before.as_scene(), seen_.as_scene());
    if (parts_.world && parts_.world->last_removal) out.truth = parts_.world->last_removal;
    return out;
  }

 private:
  RigParts parts_;
  std::vector<Frame> frames_;  // the first camera's first
  Observation seen_;
};

}  // namespace

std::unique_ptr<Arm> replay_arm() { return std::make_unique<ReplayArm>(); }

Result<std::unique_ptr<Pile>> hardware_pile(RigParts parts, const StopCondition& stop) {
  if (!parts.camera || !parts.arm) return Error{"a rig needs a camera and an arm"};
  if (auto e = parts.table.invalid_reason(); !e.empty()) return Error{"dimension table: " + e};
  for (const RigCamera& c : parts.more_cameras) {
    if (!c.camera) return Error{"a rig's further camera is missing"};
    if (auto e = c.table.invalid_reason(); !e.empty()) return Error{"dimension table: " + e};
  }
  auto pile = std::make_unique<HardwarePile>(std::move(parts));
  if (auto looked = pile->look(stop); !looked) return looked.failure();
  return std::unique_ptr<Pile>(std::move(pile));
}

}  // namespace adom
