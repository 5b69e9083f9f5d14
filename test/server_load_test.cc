// SPDX-License-Identifier: Apache-2.0
// adom-server under load: 16 concurrent clients give the same answers as serial calls; SIGTERM
// under load exits cleanly within the grace period; TLS end to end.

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <mutex>
#include <thread>

#include "adom/generator.h"
#include "adom/scene_io.h"
#include "test_utilities/server_process.h"
#include "test_utilities/test_server.h"
#include "test_utilities/watch_reactor.h"

namespace adom {
namespace {

using testing::Child;
using testing::rpc;
using testing::spawn_server;
using testing::wait_exit;
using Stub = v1::PileService::Stub;

const Scene& small_pile() {
  static const Scene pile = [] {
    PileSpec spec;
    spec.seed = 21;
    spec.objects = 6;
    return generate_pile(spec, PhysicsParams{}).value().pile;
  }();
  return pile;
}

// One client's scripted session: 500 calls mixing Observe (full and partial), CHA and KBA
// selections, a few DBA selections and three removals. Returns every answer as text, with the
// wall-time fields cleared, or the first unexpected error.
std::vector<std::string> scripted_session(Stub& stub) {
  std::vector<std::string> transcript;
  const std::string id = testing::create_session(stub, small_pile());
  for (int i = 0; i < 500; ++i) {
    grpc::Status s;
    if (i % 4 == 0) {
      v1::ObserveRequest req;
      req.set_session_id(id);
      req.mutable_knowledge()->set_mode(i % 8 == 0 ? v1::KNOWLEDGE_MODE_FULL
                                                   : v1::KNOWLEDGE_MODE_PARTIAL);
      v1::ObserveResponse res;
      s = rpc(stub, &Stub::Observe, req, res);
      transcript.push_back(res.SerializeAsString());
    } else if (i == 150 || i == 300 || i == 450) {
      v1::SelectObjectRequest sreq;
      sreq.set_session_id(id);
      sreq.set_selector("kba");
      v1::SelectObjectResponse sel;
      s = rpc(stub, &Stub::SelectObject, sreq, sel);
      if (s.ok() && sel.result().has_selected()) {
        v1::RemoveObjectRequest req;
        req.set_session_id(id);
        req.set_object_id(sel.result().selected());
        v1::RemoveObjectResponse res;
        s = rpc(stub, &Stub::RemoveObject, req, res);
        for (v1::PhysicsPhase& p : *res.mutable_result()->mutable_phases()) p.clear_seconds();
        transcript.push_back(res.SerializeAsString());
      }
    } else {
      v1::SelectObjectRequest req;
      req.set_session_id(id);
      req.set_selector(i % 100 == 1 ? "dba" : (i % 2 ? "kba" : "cha"));
      if (i % 100 == 1) (*req.mutable_params())["threads"] = 1;
      v1::SelectObjectResponse res;
      s = rpc(stub, &Stub::SelectObject, req, res);
      res.mutable_result()->clear_seconds();
      transcript.push_back(res.SerializeAsString());
    }
    if (!s.ok()) return {"call " + std::to_string(i) + ": " + s.error_message()};
  }
  return transcript;
}

TEST(ServerLoad, SixteenConcurrentClientsMatchSerialCalls) {
  testing::TestServer t;
  const std::vector<std::string> serial = scripted_session(*t.stub);
  ASSERT_EQ(serial.size(), 500u) << serial.front();
  std::vector<std::vector<std::string>> concurrent(16);
  {
    std::vector<std::jthread> clients;
    for (auto& out : concurrent)
      clients.emplace_back([&t, &out] {
        auto stub = t.new_stub();
        out = scripted_session(*stub);
      });
  }
  for (size_t c = 0; c < concurrent.size(); ++c) {
    ASSERT_EQ(concurrent[c].size(), 500u) << "client " << c << ": " << concurrent[c].front();
    for (size_t i = 0; i < 500; ++i)
      ASSERT_EQ(concurrent[c][i], serial[i]) << "client " << c << ", answer " << i;
  }
}

// The load: 16 client threads, each 250 calls in rounds of create (a given scene: its
// rest check is the costly part; every eighth on simbody, which costs ~1 s of CPU), watch,
// observe, select, remove, observe partial, GetScene and close, all with 30 s deadlines, on the
// binary. No call fails but by its own deadline, and the server's own figures (GetServerInfo)
// show the calls running and waiting for their session while it is loaded, and none after.
TEST(ServerLoad, SixteenClientsOfMixedCallsFailOnlyByTheirDeadlines) {
  constexpr int kClients = 16, kCalls = 250;
  const Child server = spawn_server({"--max-sessions", "64"});
  ASSERT_GT(server.port, 0);
  const std::string address = "127.0.0.1:" + std::to_string(server.port);
  std::atomic<int> ok{0}, deadline{0}, watching{0}, closed{0}, done{0};
  std::mutex failures_mutex;
  std::vector<std::string> failures;
  std::vector<double> latencies;
  std::vector<std::unique_ptr<testing::Watch>> watches;
  std::atomic<bool> loaded{true};
  int most_running = 0;
  std::thread monitor([&] {
    auto stub =
        v1::PileService::NewStub(grpc::CreateChannel(address, grpc::InsecureChannelCredentials()));
    while (loaded) {
      v1::GetServerInfoResponse info;
      if (rpc(*stub, &Stub::GetServerInfo, v1::GetServerInfoRequest{}, info).ok())
        most_running = std::max(most_running, info.calls_running());
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
  });
  {
    std::vector<std::jthread> clients;
    for (int c = 0; c < kClients; ++c)
      clients.emplace_back([&, c] {
        grpc::ChannelArguments args;
        args.SetInt("adom.test.unique", c);
        auto stub = v1::PileService::NewStub(
            grpc::CreateCustomChannel(address, grpc::InsecureChannelCredentials(), args));
        const auto count = [&](const char* what, const grpc::Status& s, double seconds) {
          std::lock_guard lock(failures_mutex);
          latencies.push_back(seconds);
          if (s.ok()) return (void)++ok;
          if (s.error_code() == grpc::StatusCode::DEADLINE_EXCEEDED) return (void)++deadline;
          failures.push_back(std::string(what) + ": " + s.error_message());
        };
        const auto timed = [&](const char* what, auto method, const auto& req, auto& res) {
          const auto t0 = std::chrono::steady_clock::now();
          const grpc::Status s = rpc(*stub, method, req, res, std::chrono::seconds(30));
          count(what, s,
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
          return s;
        };
        for (int calls = 0, round = 0; calls < kCalls; ++round) {
          v1::CreateSessionRequest create;
          *create.mutable_scene() = io::to_proto(testing::support_and_lone_box());
          create.mutable_physics()->set_engine((round + c) % 8 ? "mujoco" : "simbody");
          v1::CreateSessionResponse made;
          ++calls;
          if (!timed("CreateSession", &Stub::CreateSession, create, made).ok()) continue;
          const std::string id = made.session_id();
          {
            std::lock_guard lock(failures_mutex);
            watches.push_back(std::make_unique<testing::Watch>(*stub, id, watching, closed, done));
          }
          v1::ObserveRequest observe;
          observe.set_session_id(id);
          v1::ObserveResponse seen;
          timed("Observe", &Stub::Observe, observe, seen);
          v1::SelectObjectResponse selected;
          timed("SelectObject", &Stub::SelectObject, testing::select_request(id, "kba"), selected);
          v1::RemoveObjectRequest remove;
          remove.set_session_id(id);
          remove.set_object_id(selected.result().has_selected() ? selected.result().selected() : 3);
          v1::RemoveObjectResponse removed;
          timed("RemoveObject", &Stub::RemoveObject, remove, removed);
          observe.mutable_knowledge()->set_mode(v1::KNOWLEDGE_MODE_PARTIAL);
          timed("Observe", &Stub::Observe, observe, seen);
          v1::GetSceneRequest get;
          get.set_session_id(id);
          v1::GetSceneResponse scene;
          timed("GetScene", &Stub::GetScene, get, scene);
          v1::CloseSessionRequest close;
          close.set_session_id(id);
          v1::CloseSessionResponse bye;
          timed("CloseSession", &Stub::CloseSession, close, bye);
          calls += 7;  // the watch stream counted as one
        }
      });
  }
  loaded = false;
  monitor.join();
  for (const std::string& f : failures) ADD_FAILURE() << f;
  EXPECT_TRUE(testing::wait_for(done, static_cast<int>(watches.size()), 20.0));
  EXPECT_EQ(closed, static_cast<int>(watches.size())) << "every watch stream ends with CLOSED";
  std::sort(latencies.begin(), latencies.end());
  const auto at = [&](double q) {
    return latencies[static_cast<size_t>(q * (latencies.size() - 1))];
  };
  std::printf("%d calls: %d ok, %d past their deadline; p50 %.3f s, p99 %.3f s; most running %d\n",
              ok + deadline, ok.load(), deadline.load(), at(0.5), at(0.99), most_running);
  EXPECT_GT(ok, 0);
  EXPECT_GT(most_running, 1) << "the monitor saw no concurrent call";
  auto stub =
      v1::PileService::NewStub(grpc::CreateChannel(address, grpc::InsecureChannelCredentials()));
  v1::GetServerInfoResponse info;
  ASSERT_TRUE(rpc(*stub, &Stub::GetServerInfo, v1::GetServerInfoRequest{}, info).ok());
  EXPECT_EQ(info.calls_running(), 0);
  EXPECT_EQ(info.calls_waiting_for_session(), 0);
  EXPECT_EQ(info.sessions(), 0);
  kill(server.pid, SIGTERM);
  double seconds = 0;
  EXPECT_EQ(wait_exit(server.pid, 20.0, seconds), 0);
}

TEST(ServerLoad, SigtermUnderLoadExitsCleanlyWithinTheGracePeriod) {
  const Child server = spawn_server({"--grace", "1"});
  ASSERT_GT(server.port, 0);
  auto channel = grpc::CreateChannel("127.0.0.1:" + std::to_string(server.port),
                                     grpc::InsecureChannelCredentials());
  auto stub = v1::PileService::NewStub(channel);
  // DBA works on a session of its own, so the KBA calls are not queued behind it.
  const std::string kba_session = testing::create_session(*stub, small_pile());
  const std::string dba_session = testing::create_session(*stub, small_pile());
  std::atomic<int> answered{0}, unexpected{0};
  {
    std::vector<std::jthread> clients;
    for (int c = 0; c < 4; ++c)
      clients.emplace_back([&, c] {
        auto own = v1::PileService::NewStub(channel);
        for (int i = 0; i < 200; ++i) {
          v1::SelectObjectRequest req;
          req.set_session_id(c == 0 ? dba_session : kba_session);
          req.set_selector(c == 0 ? "dba" : "kba");
          (*req.mutable_params())[c == 0 ? "horizon" : "up_tolerance"] = c == 0 ? 20 : 0.05;
          v1::SelectObjectResponse res;
          const grpc::Status s =
              rpc(*own, &Stub::SelectObject, req, res, std::chrono::seconds(10), false);
          if (s.ok())
            ++answered;
          else if (s.error_code() != grpc::StatusCode::UNAVAILABLE &&
                   s.error_code() != grpc::StatusCode::CANCELLED &&
                   s.error_code() != grpc::StatusCode::DEADLINE_EXCEEDED)
            ++unexpected;
        }
      });
    // Under load means: calls are being answered. Waiting for that, not a fixed time, keeps the
    // test deterministic on a busy machine.
    for (int k = 0; k < 1000 && answered.load() == 0; ++k)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    ASSERT_EQ(kill(server.pid, SIGTERM), 0);
    double seconds = 0;
    EXPECT_EQ(wait_exit(server.pid, 10.0, seconds), 0);
    EXPECT_LT(seconds, 1.0 + 2.0);  // the grace plus the time to cancel what is still running
  }
  EXPECT_GT(answered.load(), 0);
  EXPECT_EQ(unexpected.load(), 0);
}

TEST(ServerLoad, ServesOverTls) {
  const std::string dir =
      (std::filesystem::temp_directory_path() / ("adom_tls_" + std::to_string(getpid()))).string();
  std::filesystem::create_directories(dir);
  const std::string make =
      "openssl req -x509 -newkey rsa:2048 -nodes -days 1 -subj /CN=localhost "
      "-addext subjectAltName=DNS:localhost,IP:127.0.0.1 -keyout " +
      dir + "/key.pem -out " + dir + "/cert.pem 2>/dev/null";
  ASSERT_EQ(std::system(make.c_str()), 0) << "openssl (scripts/setup installs it)";
  const Child server =
      spawn_server({"--tls-cert", dir + "/cert.pem", "--tls-key", dir + "/key.pem"});
  ASSERT_GT(server.port, 0);
  grpc::SslCredentialsOptions ssl;
  ssl.pem_root_certs = *read_text_file(dir + "/cert.pem");
  auto stub = v1::PileService::NewStub(
      grpc::CreateChannel("localhost:" + std::to_string(server.port), grpc::SslCredentials(ssl)));
  v1::ListSelectorsResponse res;
  EXPECT_TRUE(
      rpc(*stub, &Stub::ListSelectors, v1::ListSelectorsRequest{}, res, std::chrono::seconds(10))
          .ok());
  auto plain = v1::PileService::NewStub(grpc::CreateChannel(
      "127.0.0.1:" + std::to_string(server.port), grpc::InsecureChannelCredentials()));
  EXPECT_FALSE(rpc(*plain, &Stub::ListSelectors, v1::ListSelectorsRequest{}, res,
                   std::chrono::seconds(5), false)
                   .ok());
  kill(server.pid, SIGTERM);
  double seconds = 0;
  EXPECT_EQ(wait_exit(server.pid, 15.0, seconds), 0);
  std::filesystem::remove_all(dir);
}

TEST(ServerLoad, TheBinaryDescribesEveryServiceItLists) {
  const Child server = spawn_server({});
  ASSERT_GT(server.port, 0);
  auto channel = grpc::CreateChannel("127.0.0.1:" + std::to_string(server.port),
                                     grpc::InsecureChannelCredentials());
  const std::string bytes =
      testing::reflect(channel, testing::string_field(4, "grpc.health.v1.Health"));
  EXPECT_NE(bytes.find("grpc/health/v1/health.proto"), std::string::npos)
      << "buf curl --list-methods needs it";
  kill(server.pid, SIGTERM);
  double seconds = 0;
  EXPECT_EQ(wait_exit(server.pid, 15.0, seconds), 0);
}

TEST(ServerLoad, AnUnknownLogLevelIsAnError) {
  const std::string cmd = "timeout 20 " + std::string(ADOM_SERVER) +
                          " --listen 127.0.0.1:0 --log-level nope >/dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 2) << "it used to start with logging off";
}

TEST(ServerLoad, EveryNumericOptionOutOfItsRangeExitsTwoWithTheRange) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--max-frame-bytes 9223372036854775808", "--max-frame-bytes must be a whole number in"},
      {"--max-frame-bytes 0", "--max-frame-bytes must be a whole number in [1024, "},
      {"--max-sessions 2.5", "--max-sessions must be a whole number in [1, 4096]"},
      {"--max-watchers -1", "--max-watchers must be a whole number in"},
      {"--max-boxes 101", "--max-boxes must be a whole number in [1, 100]"},
      {"--max-message-bytes 1e12", "--max-message-bytes must be a whole number in"},
      {"--idle-expiry 0", "--idle-expiry must be a number in [1, 1e+07]"},
      {"--grace 7200", "--grace must be a number in [0, 3600]"},
      {"--stall-timeout 0", "--stall-timeout must be a number in [0.1, 3600]"},
  };
  const std::string err =
      (std::filesystem::temp_directory_path() / ("adom_range_" + std::to_string(getpid())))
          .string();
  for (const auto& [option, sentence] : cases) {
    const std::string cmd = "timeout 20 " + std::string(ADOM_SERVER) + " --listen 127.0.0.1:0 " +
                            option + " >/dev/null 2>" + err;
    const int status = std::system(cmd.c_str());
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 2) << option << " started";
    EXPECT_NE(read_text_file(err)->find(sentence), std::string::npos)
        << option << ": " << *read_text_file(err);
  }
  std::filesystem::remove(err);
}

TEST(ServerLoad, ASecondServerOnAPortInUseFailsWithASentence) {
  const Child first = spawn_server({});
  ASSERT_GT(first.port, 0);
  const std::string err =
      (std::filesystem::temp_directory_path() / ("adom_port_" + std::to_string(getpid()))).string();
  // `timeout`: before the fix the second server listened too (SO_REUSEPORT) and never exited.
  const std::string cmd = "timeout 20 " + std::string(ADOM_SERVER) +
                          " --listen 127.0.0.1:" + std::to_string(first.port) +
                          " --log-level warn >/dev/null 2>" + err;
  const int status = std::system(cmd.c_str());
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) != 0)
      << "a second server must not share the port";
  EXPECT_NE(read_text_file(err)->find("cannot listen on 127.0.0.1:" + std::to_string(first.port)),
            std::string::npos)
      << *read_text_file(err);
  kill(first.pid, SIGTERM);
  double seconds = 0;
  EXPECT_EQ(wait_exit(first.pid, 15.0, seconds), 0);
  std::filesystem::remove(err);
}

}  // namespace
}  // namespace adom
