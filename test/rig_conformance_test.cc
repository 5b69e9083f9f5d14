// SPDX-License-Identifier: Apache-2.0
// One suite over every camera and every Pile backend: a new driver or backend gets it for free
// by adding a line to the lists below.

#include <gtest/gtest.h>

#include <filesystem>
#include <functional>

#include "adom/pile.h"
#include "adom/recorded_camera.h"
#include "adom/render.h"
#include "test_utilities/camera_conformance.h"
#include "test_utilities/cli_run.h"
#include "test_utilities/scenes.h"

namespace adom {
namespace {

std::shared_ptr<SimulatedWorld> world() {
  PhysicsParams physics;
  physics.engine = "mujoco";
  return std::make_shared<SimulatedWorld>(SimulatedWorld{pile(), physics, std::nullopt});
}

// A recording of the pile, then of the pile without box 3 (as after removing it).
std::string recording(const std::string& name) {
  const auto dir = testing::scratch() / name;
  std::filesystem::remove_all(dir);
  const CameraModel cam = *scene_camera(pile(), kEye);
  const DimensionTable table = *marker_table_for(pile(), kEye);
  Frame f = render_frame(pile(), cam, &table);
  EXPECT_TRUE(record_frame(dir.string(), cam, f));
  f = render_frame(without_box(pile(), 3), cam, &table);
  f.timestamp = 1;
  EXPECT_TRUE(record_frame(dir.string(), cam, f));
  return dir.string();
}

std::vector<CameraCase> cameras() {
  return {
      {"simulated",
       [] {
         SimulatedCameraOptions o;
         o.viewpoint = kEye;
         return std::move(simulated_camera(world(), *marker_table_for(pile(), kEye), o)).value();
       }},
      {"recorded", [] { return std::move(open_recorded_camera(recording("conf-cam"))).value(); }},
  };
}

INSTANTIATE_TEST_SUITE_P(EveryCamera, CameraConformance, ::testing::ValuesIn(cameras()),
                         [](const auto& info) { return info.param.name; });

struct PileCase {
  std::string name;
  std::function<std::unique_ptr<Pile>()> make;
  Knowledge knowledge;
};

std::unique_ptr<Pile> rig_pile(bool recorded) {
  RigParts parts;
  parts.table = *marker_table_for(pile(), kEye);
  parts.physics.engine = "mujoco";
  if (recorded) {
    parts.camera = std::move(open_recorded_camera(recording("conf-pile"))).value();
    parts.arm = replay_arm();
  } else {
    parts.world = world();
    SimulatedCameraOptions o;
    o.viewpoint = kEye;
    parts.camera = std::move(simulated_camera(parts.world, parts.table, o)).value();
    parts.arm = simulated_arm(parts.world);
  }
  return std::move(hardware_pile(std::move(parts))).value();
}

std::vector<PileCase> piles() {
  PhysicsParams mujoco;
  mujoco.engine = "mujoco";
  return {
      {"simulated", [mujoco] { return simulated_pile(pile(), mujoco); }, Knowledge::kFull},
      {"simulated_rig", [] { return rig_pile(false); }, Knowledge::kPerceived},
      {"recorded_frames", [] { return rig_pile(true); }, Knowledge::kPerceived},
  };
}

void PrintTo(const PileCase& c, std::ostream* os) { *os << c.name; }

class PileConformance : public ::testing::TestWithParam<PileCase> {
 protected:
  std::vector<int> observed_ids(Pile& p) {
    auto obs = p.observe({.knowledge = GetParam().knowledge});
    EXPECT_TRUE(obs) << obs.error();
    std::vector<int> ids;
    for (const ObservedBox& b : obs->boxes) ids.push_back(b.box.id);
    return ids;
  }
};

TEST_P(PileConformance, RemovingAFreeBoxLeavesTheOthers) {
  const auto p = GetParam().make();
  EXPECT_EQ(observed_ids(*p), (std::vector<int>{1, 2, 3}));
  auto removed = p->remove(3, Hold{}, Eigen::Vector3d::UnitZ(), StopCondition{}, {});
  ASSERT_TRUE(removed) << removed.error();
  EXPECT_EQ(removed->removed, 3);
  EXPECT_TRUE(removed->truth || removed->observed);
  if (removed->truth) EXPECT_LT(removed->truth->disturbance.max_dS, 1e-3);
  if (removed->observed) EXPECT_LT(removed->observed->max_dS, 1e-2);
  EXPECT_EQ(observed_ids(*p), (std::vector<int>{1, 2}));
  if (const auto truth = p->truth()) EXPECT_FALSE(truth->find(3));
}

TEST_P(PileConformance, AnUnknownBoxIsNotFoundAndChangesNothing) {
  const auto p = GetParam().make();
  auto removed = p->remove(99, Hold{}, Eigen::Vector3d::UnitZ(), StopCondition{}, {});
  ASSERT_FALSE(removed);
  EXPECT_EQ(removed.code(), ErrorCode::kNotFound);
  EXPECT_EQ(observed_ids(*p), (std::vector<int>{1, 2, 3}));
}

TEST_P(PileConformance, UsesThePhysicsItWasGiven) {
  EXPECT_EQ(GetParam().make()->physics().engine, "mujoco");
}

INSTANTIATE_TEST_SUITE_P(EveryPile, PileConformance, ::testing::ValuesIn(piles()),
                         [](const auto& info) { return info.param.name; });

}  // namespace
}  // namespace adom
