// SPDX-License-Identifier: Apache-2.0
// One exit code per kind of mistake on every path (issue 34): the same mistake made through `adom`
// and through `adom-client` against a real server ends with the exit code docs/limits.md's table
// (adom/exit_codes.h) gives its gRPC status, and the client names the status.

#include "adom/exit_codes.h"

#include <gtest/gtest.h>
#include <signal.h>

#include "adom/scene_io.h"
#include "test_utilities/cli_run.h"
#include "test_utilities/scenes.h"
#include "test_utilities/server_process.h"

namespace adom {
namespace {

int table_exit_code(const std::string& status) {
  for (const FailureKind& k : kFailureKinds)
    if (status == k.grpc_name) return k.exit_code;
  ADD_FAILURE() << status << " is not in the table";
  return -1;
}

TEST(ExitCodes, TheTableCoversEveryStatusAndEveryCoreError) {
  int expected = 0;
  for (const FailureKind& k : kFailureKinds) EXPECT_EQ(k.grpc_code, expected++) << k.grpc_name;
  EXPECT_EQ(expected, 17);  // OK .. UNAUTHENTICATED
  for (ErrorCode c : {ErrorCode::kInvalidArgument, ErrorCode::kNotFound,
                      ErrorCode::kFailedPrecondition, ErrorCode::kResourceExhausted})
    EXPECT_EQ(exit_code_of(c), 2);  // the caller's to fix
  for (ErrorCode c : {ErrorCode::kUnavailable, ErrorCode::kInternal}) EXPECT_EQ(exit_code_of(c), 1);
}

struct Mistake {
  std::string what, status, cli, client;  // cli or client empty: that path cannot make it
};

TEST(ExitCodes, TheSameMistakeExitsTheSameOnBothPaths) {
  const std::string scene = (testing::scratch() / "pile.json").string();
  ASSERT_TRUE(write_text_file(scene, scene_to_json(testing::support_and_lone_box())));
  const std::string token = (testing::scratch() / "token").string();
  ASSERT_TRUE(write_text_file(token, "s3cret-token\n"));
  const testing::Child server = testing::spawn_server({"--token-file", token});
  ASSERT_GT(server.port, 0);
  const std::string at = " --server 127.0.0.1:" + std::to_string(server.port) + " ";
  const std::string client = std::string(ADOM_CLIENT) + at + "--token-file " + token + " ";
  const auto made = testing::run(client + "create --engine mujoco --scene " + scene);
  ASSERT_EQ(made.code, 0) << made.err;
  const std::string session = made.out.substr(0, made.out.find_last_not_of('\n') + 1);
  ASSERT_EQ(testing::run(client + "remove --session " + session + " --object 3").code, 0);

  const std::vector<Mistake> mistakes{
      {"an unknown engine", "INVALID_ARGUMENT", "generate --objects 5 --engine bullet",
       "create --objects 5 --engine bullet"},
      {"more boxes than the limit", "RESOURCE_EXHAUSTED", "generate --objects 500",
       "create --objects 500"},
      {"a box that is not there", "NOT_FOUND",
       "remove --engine mujoco --object 99 --scene " + scene,
       "remove --session " + session + " --object 99"},
      {"a box already removed", "FAILED_PRECONDITION", "",
       "remove --session " + session + " --object 3"},
      {"no server there", "UNAVAILABLE", "", "--server 127.0.0.1:1 create --objects 5"},
  };
  for (const Mistake& m : mistakes) {
    const int expected = table_exit_code(m.status);
    if (!m.cli.empty()) {
      const auto r = testing::adom(m.cli);
      EXPECT_EQ(r.code, expected) << m.what << " (adom): " << r.err;
    }
    // A row that names its own server runs without the test server's.
    const bool own_server = m.client.rfind("--server", 0) == 0;
    const auto r = testing::run((own_server ? std::string(ADOM_CLIENT) + " " : client) + m.client);
    EXPECT_EQ(r.code, expected) << m.what << " (adom-client): " << r.err;
    EXPECT_NE(r.err.find(m.status), std::string::npos) << m.what << ": " << r.err;
  }
  // Without the token: the caller's to fix.
  const auto anonymous = testing::run(std::string(ADOM_CLIENT) + at + "create --objects 5");
  EXPECT_EQ(anonymous.code, table_exit_code("UNAUTHENTICATED")) << anonymous.err;
  EXPECT_NE(anonymous.err.find("UNAUTHENTICATED"), std::string::npos) << anonymous.err;
  EXPECT_NE(anonymous.err.find("this server needs a token"), std::string::npos) << anonymous.err;
  // A wrong token reads as refused, not as missing.
  const std::string wrong = (testing::scratch() / "wrong-token").string();
  ASSERT_TRUE(write_text_file(wrong, "not-the-token\n"));
  const auto refused =
      testing::run(std::string(ADOM_CLIENT) + at + "--token-file " + wrong + " create --objects 5");
  EXPECT_EQ(refused.code, table_exit_code("UNAUTHENTICATED")) << refused.err;
  EXPECT_NE(refused.err.find("the token was refused"), std::string::npos) << refused.err;
  testing::stop_server(server);
}

// The client words a command line it cannot parse as adom does (src/cli/parse_errors.h).
TEST(ExitCodes, AClientCommandLineMistakeIsOneSentenceAndExitsTwo) {
  for (const auto& [args, expected] : std::vector<std::pair<std::string, std::string>>{
           {"craete", "adom-client: no command 'craete' (did you mean 'create'?)"},
           {"create --objetcs 5",
            "adom-client create: no option '--objetcs' (did you mean "
            "'--objects'?)"},
           {"create --objects abc",
            "adom-client create: --objects takes a whole number, not "
            "'abc'"},
           {"", "adom-client: say which command"}}) {
    const auto r = testing::run(std::string(ADOM_CLIENT) + " " + args);
    EXPECT_EQ(r.code, 2) << args;
    EXPECT_EQ(r.err.rfind(expected, 0), 0u) << args << ": " << r.err;
  }
}

}  // namespace
}  // namespace adom
