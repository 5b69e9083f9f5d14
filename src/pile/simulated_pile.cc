// SPDX-License-Identifier: Apache-2.0
#include "adom/generator.h"
#include "adom/pile.h"

namespace adom {
namespace {

class SimulatedPile final : public Pile {
 public:
  SimulatedPile(Scene scene, PhysicsParams physics)
      : scene_(std::move(scene)), physics_(std::move(physics)) {}

  const char* backend() const override { return "simulated"; }
  const PhysicsParams& physics() const override { return physics_; }
  Result<Observation> observe(const ObserveOptions& options) override {
    return adom::observe(scene_, options);
  }
  std::optional<Scene> truth() const override { return scene_; }

  Result<PileRemoval> remove(int id, const Hold& hold, const Eigen::Vector3d&,
                             const StopCondition& stop, const PoseSink& poses) override {
    if (!scene_.find(id))
      return Error{"the pile has no box " + std::to_string(id), ErrorCode::kNotFound};
    if (auto why = invalid_hold_reason(scene_, id, hold); !why.empty())
      return Error{why, ErrorCode::kInvalidArgument};
    int checks = 0;
    GenerationClock clock;  // the settle and its certificate, one after the other
    auto removal = remove_box(
        scene_, id, hold, physics_,
        [&](const Simulation& sim) {
          const double t = clock(sim);
          if (poses && ++checks % 5 == 0) poses({id, t, sim.scene()});  // every 50 ms
          return true;
        },
        stop);
    if (!removal) return Error{removal.error(), ErrorCode::kInternal};
    if (removal->stopped) return Error{"stopped", ErrorCode::kUnavailable};
    scene_ = removal->after;
    return PileRemoval{id, hold.id, removal->released, std::move(removal).value(), std::nullopt};
  }

 private:
  Scene scene_;
  PhysicsParams physics_;
};

}  // namespace

std::unique_ptr<Pile> simulated_pile(Scene scene, PhysicsParams physics) {
  return std::make_unique<SimulatedPile>(std::move(scene), std::move(physics));
}

}  // namespace adom
