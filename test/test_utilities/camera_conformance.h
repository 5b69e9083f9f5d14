// SPDX-License-Identifier: Apache-2.0
#pragma once
// The camera conformance suite: a test file lists its cameras (CameraCase) and instantiates it
// with INSTANTIATE_TEST_SUITE_P(Name, CameraConformance, ...). The Kinect's runs in its own
// program (fakenect replaces libfreenect there).

#include <gtest/gtest.h>

#include <functional>
#include <memory>
#include <string>

#include "adom/camera.h"
#include "adom/perception.h"
#include "adom/render.h"
#include "test_utilities/scenes.h"

namespace adom {

inline const Eigen::Vector3d kEye(2.5, 1.0, 1.5);  // sees all three boxes of support_and_lone_box

inline Scene pile() { return testing::support_and_lone_box(); }

struct CameraCase {
  std::string name;
  std::function<std::unique_ptr<Camera>()> make;
  // How far a point measured at depth z (m) may lie from the surface it shows: the depth
  // format's quantisation (TUM's 0.2 mm units) and a float's rounding.
  std::function<double(double)> depth_error = [](double z) { return 1e-3 * std::max(1.0, z); };
};

inline void PrintTo(const CameraCase& c, std::ostream* os) { *os << c.name; }

class CameraConformance : public ::testing::TestWithParam<CameraCase> {};

TEST_P(CameraConformance, FramesFitTheModelAndShowThePile) {
  const auto camera = GetParam().make();
  const CameraModel m = camera->model();
  ASSERT_TRUE(m.intrinsics.invalid_reason().empty());
  EXPECT_TRUE((m.X_WC.linear().transpose() * m.X_WC.linear()).isIdentity(1e-9));
  auto frame = camera->grab();
  ASSERT_TRUE(frame) << frame.error();
  EXPECT_EQ(frame->invalid_reason(m.intrinsics), "");
  // Every measured pixel lies on the ground or on a box's surface, within the depth format's
  // quantisation.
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
      EXPECT_LT(nearest, GetParam().depth_error(z)) << u << "," << v;
      ++checked;
    }
  EXPECT_GT(checked, 1000);
  const DimensionTable table = *marker_table_for(s, kEye);
  const auto seen = perceive(*frame, m, table);
  ASSERT_TRUE(seen) << seen.error();
  EXPECT_EQ(seen->boxes.size(), 3u);
}

}  // namespace adom
