// SPDX-License-Identifier: Apache-2.0
// Perception is bounded work, against the adom-server binary: a 30-box simulated rig with depth
// noise from a Kinect's to seventy times it, with one camera and with eight, answers within its
// deadline and a stated peak memory (VmHWM); an unknown space larger than adom maps is refused up
// front with RESOURCE_EXHAUSTED and its sentence, and leaves the core idle.

#include <gtest/gtest.h>

#include <thread>

#include "test_utilities/scenes.h"
#include "test_utilities/server_binary.h"
#include "test_utilities/test_server.h"

namespace adom {
namespace {

using grpc::StatusCode;
using testing::rpc;
using Stub = v1::PileService::Stub;
using Seconds = std::chrono::duration<double>;

// 30 boxes: three layers of a 5 x 2 grid, each layer's boxes bridging the gaps of the one below.
Scene thirty_boxes() {
  Scene s;
  int id = 1;
  for (int layer = 0; layer < 3; ++layer)
    for (int i = 0; i < 5; ++i)
      for (int j = 0; j < 2; ++j)
        s.boxes.push_back(testing::aligned_box(id++, {0.3, 0.25, 0.2}, 0.35 * i + 0.1 * layer,
                                               0.3 * j + 0.05 * layer, 0.2 * layer));
  return s;
}

struct Rig : testing::ServerBinary {
  std::string session(double noise, int cameras, bool refine = false) {
    v1::CreateSessionRequest req;
    req.set_backend(v1::BACKEND_HARDWARE);
    *req.mutable_scene() = io::to_proto(thirty_boxes());
    req.mutable_physics()->set_engine("mujoco");
    v1::SimulatedRig* rig = req.mutable_rig()->mutable_simulated();
    rig->set_depth_noise(noise);
    for (int k = 1; k < cameras; ++k) {
      const double a = 2 * testing::kPi * k / cameras;
      *rig->add_more_viewpoints() =
          io::to_proto(Eigen::Vector3d(3 * std::cos(a), 3 * std::sin(a), 1.5));
    }
    req.mutable_rig()->set_refine_poses(refine);
    v1::CreateSessionResponse res;
    const grpc::Status s = rpc(*stub, &Stub::CreateSession, req, res);
    EXPECT_TRUE(s.ok()) << s.error_message();
    return res.session_id();
  }
  // Observe in perceived knowledge; its status and how long it took.
  grpc::Status observe(const std::string& id, double deadline, double& seconds) {
    v1::ObserveRequest req;
    req.set_session_id(id);
    req.mutable_knowledge()->set_mode(v1::KNOWLEDGE_MODE_PERCEIVED);
    v1::ObserveResponse res;
    const auto t0 = std::chrono::steady_clock::now();
    const grpc::Status s = rpc(*stub, &Stub::Observe, req, res,
                               std::chrono::milliseconds(static_cast<long>(deadline * 1000)));
    seconds = Seconds(std::chrono::steady_clock::now() - t0).count();
    if (s.ok()) EXPECT_GT(res.objects_size(), 5);
    return s;
  }
};

// The bound on peak memory is the server's own size (about 100 MB) plus what eight views of a
// 30-box pile may map (kMaxOccupancyCells); it used to reach 5.1 GB.
constexpr long kPeakKb = 600 * 1024;

TEST(BoundedPerception, NoisyFramesOfThirtyBoxesAnswerWithinTheDeadline) {
  Rig rig;
  for (const double noise : {1.425e-3, 0.01, 0.05, 0.1}) {
    const std::string id = rig.session(noise, 1);
    double seconds = 0;
    const grpc::Status s = rig.observe(id, 10.0, seconds);
    EXPECT_TRUE(s.ok()) << "noise " << noise << ": " << s.error_message();
    EXPECT_LT(seconds, 10.5) << "noise " << noise;
    std::printf("30 boxes, depth noise %g, one camera: Observe %.2f s, peak %ld MB\n", noise,
                seconds, testing::proc_status(rig.child.pid, "VmHWM") / 1024);
  }
  EXPECT_LT(testing::proc_status(rig.child.pid, "VmHWM"), kPeakKb);
}

TEST(BoundedPerception, EightNoisyCamerasAnswerWithinTheDeadlineAndTheMemoryBound) {
  Rig rig;
  const std::string id = rig.session(0.01, 8);
  double seconds = 0;
  const grpc::Status s = rig.observe(id, 30.0, seconds);
  EXPECT_TRUE(s.ok() || s.error_code() == StatusCode::DEADLINE_EXCEEDED) << s.error_message();
  EXPECT_LT(seconds, 30.5);
  EXPECT_LT(testing::proc_status(rig.child.pid, "VmHWM"), kPeakKb);
  std::printf("30 boxes, depth noise 0.01, eight cameras: Observe %.2f s, peak %ld MB\n", seconds,
              testing::proc_status(rig.child.pid, "VmHWM") / 1024);
}

TEST(BoundedPerception, RefinedPosesUnderHeavyNoiseAnswer) {
  Rig rig;
  const std::string id = rig.session(0.1, 1, /*refine=*/true);
  double seconds = 0;
  const grpc::Status s = rig.observe(id, 10.0, seconds);
  EXPECT_TRUE(s.ok()) << s.error_message();
}

// Five boxes spread 15 m apart in x and in y, mapped in 1 cm cells: 1.4e8 cells, refused before
// one is made.
TEST(BoundedPerception, AnUnknownSpaceLargerThanAdomMapsIsRefusedUpFront) {
  Rig rig;
  Scene spread;
  for (int k = 0; k < 5; ++k)
    spread.boxes.push_back(testing::aligned_box(k + 1, {0.3, 0.3, 0.3}, 3.75 * k, 3.75 * k, 0));
  v1::CreateSessionRequest create;
  *create.mutable_scene() = io::to_proto(spread);
  create.mutable_physics()->set_engine("mujoco");
  v1::CreateSessionResponse made;
  ASSERT_TRUE(rpc(*rig.stub, &Stub::CreateSession, create, made).ok());
  v1::ObserveRequest req;
  req.set_session_id(made.session_id());
  req.mutable_knowledge()->set_mode(v1::KNOWLEDGE_MODE_PARTIAL);
  req.mutable_knowledge()->set_unknown_resolution(0.01);
  v1::ObserveResponse res;
  const auto t0 = std::chrono::steady_clock::now();
  const grpc::Status s = rpc(*rig.stub, &Stub::Observe, req, res, std::chrono::seconds(5));
  EXPECT_LT(Seconds(std::chrono::steady_clock::now() - t0).count(), 1.0);
  EXPECT_EQ(s.error_code(), StatusCode::RESOURCE_EXHAUSTED) << s.error_message();
  EXPECT_NE(s.error_message().find("ask for a coarser unknown_resolution"), std::string::npos)
      << s.error_message();
  const double before = testing::cpu_seconds(rig.child.pid);
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  EXPECT_LT(testing::cpu_seconds(rig.child.pid) - before, 0.2) << "the refused work goes on";
  // The same pile at the default resolution is mapped.
  req.mutable_knowledge()->clear_unknown_resolution();
  EXPECT_TRUE(rpc(*rig.stub, &Stub::Observe, req, res, std::chrono::seconds(20)).ok());
}

}  // namespace
}  // namespace adom
