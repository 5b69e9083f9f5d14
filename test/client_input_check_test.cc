// SPDX-License-Identifier: Apache-2.0
// adom-client is as careful as adom with a scene that does not stand (issue 34): it warns, and
// --strict has the server refuse it with exit 2.

#include <gtest/gtest.h>
#include <signal.h>

#include "adom/scene_io.h"
#include "test_utilities/cli_run.h"
#include "test_utilities/scenes.h"
#include "test_utilities/server_process.h"

namespace adom {
namespace {

TEST(ClientInputCheck, AFloatingBoxIsWarnedOfAndRefusedUnderStrict) {
  Scene floating = testing::support_and_lone_box();
  floating.boxes.push_back(testing::aligned_box(4, {0.2, 0.2, 0.2}, -1.0, 0, 1.5));
  const std::string file = (testing::scratch() / "floating.json").string();
  ASSERT_TRUE(write_text_file(file, scene_to_json(floating)));
  const std::string standing = (testing::scratch() / "standing.json").string();
  ASSERT_TRUE(write_text_file(standing, scene_to_json(testing::support_and_lone_box())));

  const testing::Child server = testing::spawn_server({});
  ASSERT_GT(server.port, 0);
  const std::string client = std::string(ADOM_CLIENT) +
                             " --server 127.0.0.1:" + std::to_string(server.port) +
                             " create --engine mujoco --scene ";
  const auto warned = testing::run(client + file);
  EXPECT_EQ(warned.code, 0) << warned.err;
  EXPECT_NE(warned.err.find("warning: the scene is not at rest: box 4 cannot be held"),
            std::string::npos)
      << warned.err;
  EXPECT_NE(warned.err.find("--strict refuses such a scene"), std::string::npos) << warned.err;

  const auto refused = testing::run(client + file + " --strict");
  EXPECT_EQ(refused.code, 2) << refused.err;
  EXPECT_NE(refused.err.find("box 4 cannot be held"), std::string::npos) << refused.err;
  EXPECT_TRUE(refused.out.empty()) << refused.out;

  const auto quiet = testing::run(client + standing + " --strict");
  EXPECT_EQ(quiet.code, 0) << quiet.err;
  EXPECT_EQ(quiet.err.find("warning"), std::string::npos) << quiet.err;
  testing::stop_server(server);
}

// `clear` marks a step over --max-du and goes on; --stop-over-threshold stops there (exit 3).
TEST(ClientClear, GoesOnOverTheThresholdUnlessToldToStop) {
  const std::string file = (testing::scratch() / "pile.json").string();
  ASSERT_TRUE(write_text_file(file, scene_to_json(testing::support_and_lone_box())));
  const testing::Child server = testing::spawn_server({});
  ASSERT_GT(server.port, 0);
  // The first removal of this pile moves the others by more than 1e-30 J (integration buzz).
  const std::string clear = std::string(ADOM_CLIENT) +
                            " --server 127.0.0.1:" + std::to_string(server.port) +
                            " clear --engine mujoco --selector kba --max-du 1e-30 --scene " + file;
  const auto on = testing::run(clear);
  EXPECT_EQ(on.code, 0) << on.err;
  EXPECT_NE(on.out.find("OVER threshold"), std::string::npos) << on.out;
  EXPECT_NE(on.out.find("step 3:"), std::string::npos) << on.out;
  const auto stopped = testing::run(clear + " --stop-over-threshold");
  EXPECT_EQ(stopped.code, 3) << stopped.err;
  EXPECT_NE(stopped.out.find("stopped: step 1 moved a box by"), std::string::npos) << stopped.out;
  EXPECT_EQ(stopped.out.find("step 2:"), std::string::npos) << stopped.out;
  testing::stop_server(server);
}

}  // namespace
}  // namespace adom
