// SPDX-License-Identifier: Apache-2.0
// adom-server against hostile or odd clients: untrusted strings in statuses and logs, deadlines
// centuries away, and reflection describing what it lists.

#include <grpcpp/generic/generic_stub.h>
#include <gtest/gtest.h>
#include <spdlog/sinks/ringbuffer_sink.h>

#include <filesystem>

#include "adom/quote.h"
#include "deadline.h"
#include "test_utilities/cli_run.h"
#include "test_utilities/scenes.h"
#include "test_utilities/test_server.h"

namespace adom {
namespace {

using grpc::StatusCode;
using testing::create_session;
using testing::rpc;
using testing::select_request;
using testing::TestServer;
using Stub = v1::PileService::Stub;

TEST(Server, UntrustedIdsAndNamesAreQuotedAndCutShortInStatusAndLog) {
  TestServer t;
  auto sink = std::make_shared<spdlog::sinks::ringbuffer_sink_mt>(16);
  auto previous = spdlog::default_logger();
  spdlog::set_default_logger(std::make_shared<spdlog::logger>("capture", sink));
  spdlog::set_level(spdlog::level::info);
  const std::string huge(1 << 20, 'x'), forged = "s1\nrpc=CloseSession session=s2 status=0";
  for (const std::string& id : {huge, forged}) {
    v1::GetSceneRequest req;
    req.set_session_id(id);
    v1::GetSceneResponse res;
    const grpc::Status s = rpc(*t.stub, &Stub::GetScene, req, res);
    EXPECT_EQ(s.error_code(), StatusCode::NOT_FOUND);
    EXPECT_LT(s.error_message().size(), 200u);
    EXPECT_EQ(s.error_message().find('\n'), std::string::npos) << s.error_message();
  }
  v1::SelectObjectResponse sel;
  const grpc::Status s = rpc(*t.stub, &Stub::SelectObject, select_request("nope", huge), sel);
  EXPECT_EQ(s.error_code(), StatusCode::NOT_FOUND);
  EXPECT_LT(s.error_message().size(), 200u);
  const std::vector<std::string> lines = sink->last_formatted();
  spdlog::set_default_logger(previous);
  spdlog::set_level(spdlog::level::warn);
  ASSERT_EQ(lines.size(), 3u);  // one line per call, none forged
  for (const std::string& line : lines) {
    EXPECT_LT(line.size(), 400u);
    EXPECT_EQ(line.find('\n'), line.size() - 1) << line;  // only the line's own end
  }
}

// A drawn box count (objects 0: 5 to 25) is held to the box limit too, before any simulation.
TEST(Server, TheBoxLimitHoldsForADrawnBoxCount) {
  server::ServerOptions o;
  o.limits.max_boxes = 10;
  TestServer t(o);
  v1::CreateSessionRequest req;
  req.mutable_generator()->set_seed(1);
  req.mutable_generator()->set_objects(0);
  v1::CreateSessionResponse res;
  const grpc::Status drawn = rpc(*t.stub, &Stub::CreateSession, req, res);
  EXPECT_EQ(drawn.error_code(), StatusCode::RESOURCE_EXHAUSTED) << drawn.error_message();
  EXPECT_NE(drawn.error_message().find("draws up to 25"), std::string::npos);
  req.mutable_generator()->set_objects(11);
  EXPECT_EQ(rpc(*t.stub, &Stub::CreateSession, req, res).error_code(),
            StatusCode::RESOURCE_EXHAUSTED);
}

TEST(Quoted, EscapesAndCutsShort) {
  EXPECT_EQ(quoted("abc"), "'abc'");
  EXPECT_EQ(quoted("a'b\\c\n"), "'a\\'b\\\\c\\x0a'");
  EXPECT_EQ(quoted(std::string(100, 'y'), 4), "'yyyy'...(100 bytes)");
}

TEST(Deadline, CenturiesAwayIsNoneAndNearIsKept) {
  const gpr_timespec now = gpr_now(GPR_CLOCK_REALTIME);
  EXPECT_FALSE(
      server::deadline_from(gpr_time_add(now, gpr_time_from_hours(2562047, GPR_TIMESPAN))));
  EXPECT_FALSE(server::deadline_from(gpr_inf_future(GPR_CLOCK_REALTIME)));
  const auto soon =
      server::deadline_from(gpr_time_add(now, gpr_time_from_seconds(10, GPR_TIMESPAN)));
  ASSERT_TRUE(soon);
  const double left =
      std::chrono::duration<double>(*soon - std::chrono::steady_clock::now()).count();
  EXPECT_NEAR(left, 10.0, 0.5);
  const auto passed =
      server::deadline_from(gpr_time_sub(now, gpr_time_from_seconds(1, GPR_TIMESPAN)));
  ASSERT_TRUE(passed);
  EXPECT_LT(*passed, std::chrono::steady_clock::now());
}

TEST(Server, ADeadlineCenturiesAwayIsNoDeadline) {
  TestServer t;
  const std::string id = create_session(*t.stub, testing::support_and_lone_box());
  grpc::ClientContext ctx;
  // What a Go client sends for "no deadline": 2562047 hours, the most an int64 of ns holds.
  ctx.set_deadline(
      gpr_time_add(gpr_now(GPR_CLOCK_REALTIME), gpr_time_from_hours(2562047, GPR_TIMESPAN)));
  v1::SelectObjectResponse sel;
  const grpc::Status s = t.stub->SelectObject(&ctx, select_request(id, "dba"), &sel);
  EXPECT_TRUE(s.ok()) << s.error_message();
  EXPECT_TRUE(sel.result().has_selected());
}

TEST(Server, ReflectionListsThePileService) {
  TestServer t;
  const std::string bytes =
      testing::reflect(t.channel, testing::string_field(7, ""));  // list_services
  EXPECT_NE(bytes.find("adom.v1.PileService"), std::string::npos);
  EXPECT_NE(bytes.find("grpc.health.v1.Health"), std::string::npos);
}

TEST(Server, ReflectionDescribesEveryServiceItLists) {
  TestServer t;
  for (const auto& [symbol, file] :
       {std::pair<std::string, std::string>{"grpc.health.v1.Health", "grpc/health/v1/health.proto"},
        {"adom.v1.PileService", "adom/v1/pile_service.proto"}}) {
    const std::string bytes =
        testing::reflect(t.channel, testing::string_field(4, symbol));  // file_containing_symbol
    EXPECT_NE(bytes.find(file), std::string::npos) << symbol << " is listed but not described";
  }
}

// A token that cannot be sent in a header (a newline inside, a byte that is not ASCII) is
// refused by the server's start and by adom-client, each with a sentence that does not hold it.
TEST(Server, ATokenThatCannotBeSentIsRefusedWithoutBeingEchoed) {
  const std::string token_file =
      (std::filesystem::temp_directory_path() / ("adom_bad_token_" + std::to_string(getpid())))
          .string();
  for (const std::string token : {"s3cret\nforged", "s3cr\xc3\xa9t", "s3cret token"}) {
    ASSERT_TRUE(write_text_file(token_file, token + "\n"));
    server::ServerOptions o;
    o.listen = "127.0.0.1:0";
    o.token_file = token_file;
    const auto started = server::Server::start(o);
    ASSERT_FALSE(started);
    EXPECT_NE(started.error().find("cannot be sent in a header"), std::string::npos)
        << started.error();
    EXPECT_EQ(started.error().find("s3cr"), std::string::npos) << started.error();
    const auto client = testing::run(
        std::string(ADOM_CLIENT) + " --server 127.0.0.1:1 --token-file " + token_file + " health");
    EXPECT_EQ(client.code, 2) << client.err;
    EXPECT_NE(client.err.find("cannot be sent in a header"), std::string::npos) << client.err;
    EXPECT_EQ(client.err.find("s3cr"), std::string::npos) << client.err;
  }
  std::filesystem::remove(token_file);
}

}  // namespace
}  // namespace adom
