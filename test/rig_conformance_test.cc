// SPDX-License-Identifier: Apache-2.0
// One suite over every camera and every Pile backend: a new driver or backend gets it for free
// by adding a line to the lists below.

#include <gtest/gtest.h>

#include <filesystem>
#include <functional>

#include "adom/pile.h"
#include "adom/recorded_camera.h"
#include "adom/render.h"
#include "test_utilities/cli_run.h"
#include "test_utilities/scenes.h"

namespace adom {
namespace {

const Eigen::Vector3d kEye(2.5, 1.0, 1.5);  // sees all three boxes of support_and_lone_box

Scene pile() { return testing::support_and_lone_box(); }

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

struct CameraCase {
  std::string name;
  std::function<std::unique_ptr<Camera>()> make;
};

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

void PrintTo(const CameraCase& c, std::ostream* os) { *os << c.name; }

class CameraConformance : public ::testing::TestWithParam<CameraCase> {};

TEST_P(CameraConformance, FramesFitTheModelAndShowThePile) {
  const auto camera = GetParam().make();
  const CameraModel m = camera->model();
  ASSERT_TRUE(m.intrinsics.invalid_reason().empty());
  EXPECT_TRUE((m.X_WC.linear().transpose() * m.X_WC.linear()).isIdentity(1e-9));
  auto frame = camera->grab();
  ASSERT_TRUE(frame) << frame.error();
  EXPECT_EQ(frame->invalid_reason(m.intrinsics), "");
  // Every measured pixel lies on the ground or on a box's surface (within the 0.2 mm of TUM
  // depth units and a float's rounding).
  const Scene s = pile();
  int checked = 0;
  for (int v = 0; v < frame->height; v += 7)
    for (int u = 0; u < frame->width; u += 7) {
      const float z = frame->depth[static_cast<size_t>(v) * frame->width + u];
      if (z <= 0) continue;
      const Eigen::Vector3d p = m.back_project(u, v, z);
      double nearest = std::abs(p.z());
      for (const Box& b : s.boxes) {
        const Eigen::Vector3d q = b.rotation().transpose() * (p - b.position);
        const Eigen::Vector3d out = (q.cwiseAbs() - b.half_size()).cwiseMax(0.0);
        const double inside = (q.cwiseAbs() - b.half_size()).maxCoeff();
        nearest = std::min(nearest, inside < 0 ? -inside : out.norm());
      }
      EXPECT_LT(nearest, 1e-3 * std::max(1.0f, z)) << u << "," << v;
      ++checked;
    }
  EXPECT_GT(checked, 1000);
  const DimensionTable table = *marker_table_for(s, kEye);
  const auto seen = perceive(*frame, m, table);
  ASSERT_TRUE(seen) << seen.error();
  EXPECT_EQ(seen->boxes.size(), 3u);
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
  auto removed = p->remove(3, Eigen::Vector3d::UnitZ(), StopCondition{}, {});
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
  auto removed = p->remove(99, Eigen::Vector3d::UnitZ(), StopCondition{}, {});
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
