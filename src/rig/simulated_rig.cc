// SPDX-License-Identifier: Apache-2.0
#include <cmath>

#include "adom/random.h"
#include "adom/render.h"
#include "adom/rig.h"
#include "geometry/box_collision.h"

namespace adom {
namespace {

constexpr double kSweepStep = 5e-3;       // m
constexpr double kSweepTolerance = 1e-3;  // m deeper than where it started

// Why the gripper cannot lift box `id` of `scene` along `approach` (unit), or "" when it can.
std::string swept_through(const Scene& scene, int id, const Eigen::Vector3d& approach) {
  const auto blocker = sweep_blocker(scene, id, approach);
  if (!blocker) return {};
  return "the gripper cannot lift box " + std::to_string(id) +
         " along that approach: it would sweep through " +
         (*blocker > 0    ? "box " + std::to_string(*blocker)
          : *blocker == 0 ? std::string("the ground")
                          : "wall " + std::to_string(-1 - *blocker));
}

class SimulatedCamera final : public Camera {
 public:
  SimulatedCamera(std::shared_ptr<SimulatedWorld> world, DimensionTable markers, CameraModel model,
                  const SimulatedCameraOptions& options)
      : world_(std::move(world)), markers_(std::move(markers)), model_(model), options_(options) {}

  CameraModel model() const override { return model_; }

  Result<Frame> grab() override {
    RenderOptions r;
    r.depth_noise = options_.depth_noise;
    r.noise_seed = derive_seed(options_.noise_seed, frames_);
    Frame f = render_frame(world_->scene, model_, &markers_, r);
    f.timestamp = static_cast<double>(frames_++);
    return f;
  }

 private:
  std::shared_ptr<SimulatedWorld> world_;
  DimensionTable markers_;
  CameraModel model_;
  SimulatedCameraOptions options_;
  uint64_t frames_ = 0;
};

class SimulatedArm final : public Arm {
 public:
  explicit SimulatedArm(std::shared_ptr<SimulatedWorld> world) : world_(std::move(world)) {}

  Result<bool> remove(int id, const Eigen::Vector3d& approach, const StopCondition& stop) override {
    return remove_holding(id, Hold{}, approach, stop);
  }

  int hands() const override { return 2; }

  Result<bool> remove_holding(int id, const Hold& hold, const Eigen::Vector3d& approach,
                              const StopCondition& stop) override {
    const Scene& pile = world_->scene;
    if (!pile.find(id))
      return Error{"the pile has no box " + std::to_string(id), ErrorCode::kNotFound};
    if (auto why = invalid_hold_reason(pile, id, hold); !why.empty())
      return Error{why, ErrorCode::kInvalidArgument};
    if (!approach.allFinite() || approach.norm() < 1e-9)
      return Error{"the approach direction must be a non-zero vector"};
    if (auto blocked = swept_through(pile, id, approach.normalized()); !blocked.empty())
      return Error{blocked, ErrorCode::kFailedPrecondition};
    if (hold.id != 0 && !hold.release)
      if (auto blocked = swept_through(without_box(pile, id), hold.id, Eigen::Vector3d::UnitZ());
          !blocked.empty())
        return Error{
            blocked + " (the held box, lifted straight up after box " + std::to_string(id) + ")",
            ErrorCode::kFailedPrecondition};
    auto removal = remove_box(pile, id, hold, world_->physics, {}, stop);
    if (!removal) return Error{removal.error(), ErrorCode::kInternal};
    if (removal->stopped)
      return Error{"the removal was stopped before the pile settled", ErrorCode::kUnavailable};
    world_->scene = removal->after;
    world_->last_removal = std::move(removal).value();
    return true;
  }

 private:
  std::shared_ptr<SimulatedWorld> world_;
};

// How deep the box's deepest corner is inside the support's solid (negative: clear of it).
double depth_in(const Box& box, const Plane& support) {
  double d = -INFINITY;
  for (const Eigen::Vector3d& c : box.corners())
    d = std::max(d, support.offset - support.normal.dot(c));
  return d;
}

double depth_against(const geometry::BoxGeom& moving, const Scene& scene, size_t j) {
  geometry::PairContact c;
  return geometry::box_box_contact(moving, geometry::geom_of(scene.boxes[j]), c) ? c.depth
                                                                                 : -INFINITY;
}

}  // namespace

std::optional<int> sweep_blocker(const Scene& scene, int id, const Eigen::Vector3d& approach) {
  size_t index = 0;
  while (index < scene.boxes.size() && scene.boxes[index].id != id) ++index;
  if (index == scene.boxes.size()) return std::nullopt;
  const Box& box = scene.boxes[index];
  geometry::BoxGeom moving = geometry::geom_of(box);
  const std::vector<Plane> supports = scene.supports();
  std::vector<double> start(scene.boxes.size()), start_plane(supports.size());
  for (size_t j = 0; j < scene.boxes.size(); ++j)
    if (j != index) start[j] = depth_against(moving, scene, j);
  for (size_t k = 0; k < supports.size(); ++k) start_plane[k] = depth_in(box, supports[k]);
  // Far enough that the box has left the scene's bounds entirely.
  const Eigen::AlignedBox3d bounds = scene.bounds();
  const double travel = bounds.diagonal().norm() + box.size.norm();
  for (double s = kSweepStep; s <= travel + kSweepStep; s += kSweepStep) {
    moving.center = box.position + s * approach;
    for (size_t j = 0; j < scene.boxes.size(); ++j)
      if (j != index && depth_against(moving, scene, j) > std::max(start[j], 0.0) + kSweepTolerance)
        return scene.boxes[j].id;
    Box moved = box;
    moved.position = moving.center;
    for (size_t k = 0; k < supports.size(); ++k)
      if (depth_in(moved, supports[k]) > std::max(start_plane[k], 0.0) + kSweepTolerance)
        return k == 0 ? kGroundId : -static_cast<int>(k);
  }
  return std::nullopt;
}

Result<std::unique_ptr<Camera>> simulated_camera(std::shared_ptr<SimulatedWorld> world,
                                                 const DimensionTable& markers,
                                                 const SimulatedCameraOptions& options) {
  if (!(options.depth_noise >= 0 && options.depth_noise <= 0.1))
    return Error{"the depth noise must be in [0, 0.1] 1/m"};
  auto model = scene_camera(world->scene, options.viewpoint, options.intrinsics);
  if (!model) return model.failure();
  return std::unique_ptr<Camera>(new SimulatedCamera(std::move(world), markers, *model, options));
}

std::unique_ptr<Arm> simulated_arm(std::shared_ptr<SimulatedWorld> world) {
  return std::make_unique<SimulatedArm>(std::move(world));
}

}  // namespace adom
