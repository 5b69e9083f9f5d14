// SPDX-License-Identifier: Apache-2.0
// Streams that are not read hold nothing, against the adom-server binary: clients whose HTTP/2
// window stays 0 (test_utilities/silent_client.h) start CreateSessionWatched and WatchSession
// and never read; CloseSession ends them at once, the stall bound ends them otherwise, and the
// session limit is theirs only until then. And the watch clock: under churn (removals cut short
// by their deadlines, sessions closed mid-removal) no stream's sim_time runs back, and at
// SIGTERM every open stream gets CLOSED. Bounds are generous (the machines are shared).

#include <gtest/gtest.h>

#include <random>
#include <thread>

#include "test_utilities/scenes.h"
#include "test_utilities/server_binary.h"
#include "test_utilities/silent_client.h"
#include "test_utilities/test_server.h"
#include "test_utilities/watch_reactor.h"

namespace adom {
namespace {

using grpc::StatusCode;
using testing::rpc;
using Stub = v1::PileService::Stub;
using Seconds = std::chrono::duration<double>;

struct Binary : testing::ServerBinary {
  using ServerBinary::ServerBinary;
  std::vector<v1::SessionInfo> sessions() const {
    v1::ListSessionsResponse res;
    EXPECT_TRUE(rpc(*stub, &Stub::ListSessions, v1::ListSessionsRequest{}, res).ok());
    return {res.sessions().begin(), res.sessions().end()};
  }
  // Waits up to `seconds` for the server to hold `n` sessions.
  bool holds(size_t n, double seconds) const {
    const auto end = std::chrono::steady_clock::now() + Seconds(seconds);
    while (sessions().size() != n && std::chrono::steady_clock::now() < end)
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    return sessions().size() == n;
  }
  grpc::Status create_small(std::string* id = nullptr, const std::string& engine = "mujoco") const {
    v1::CreateSessionRequest req;
    *req.mutable_scene() = io::to_proto(testing::support_and_lone_box());
    req.mutable_physics()->set_engine(engine);
    v1::CreateSessionResponse res;
    const grpc::Status s = rpc(*stub, &Stub::CreateSession, req, res);
    if (id) *id = res.session_id();
    return s;
  }
};

// A generation that takes a simbody pile many seconds: long enough to be stuck in.
std::string slow_generation(int seed) {
  v1::CreateSessionRequest req;
  req.mutable_generator()->set_seed(static_cast<uint64_t>(seed));
  req.mutable_generator()->set_objects(15);
  req.mutable_physics()->set_engine("simbody");
  return req.SerializeAsString();
}

std::vector<std::unique_ptr<testing::SilentClient>> silent_creations(int port, int n) {
  std::vector<std::unique_ptr<testing::SilentClient>> clients;
  for (int i = 0; i < n; ++i) {
    clients.push_back(std::make_unique<testing::SilentClient>(
        port, "/adom.v1.PileService/CreateSessionWatched", slow_generation(100 + i)));
    EXPECT_TRUE(clients.back()->connected());
  }
  return clients;
}

bool all_ended(const std::vector<std::unique_ptr<testing::SilentClient>>& clients, double seconds) {
  const auto end = std::chrono::steady_clock::now() + Seconds(seconds);
  const auto ended = [&] {
    return std::all_of(clients.begin(), clients.end(),
                       [](const auto& c) { return c->call_ended(); });
  };
  while (!ended() && std::chrono::steady_clock::now() < end)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  return ended();
}

TEST(Streams, UnreadCreationsEndAtOnceWhenTheirSessionsAreClosed) {
  Binary b({"--max-sessions", "8", "--stall-timeout", "60"});
  const long threads_before = testing::proc_status(b.child.pid, "Threads");
  auto clients = silent_creations(b.child.port, 8);
  ASSERT_TRUE(b.holds(8, 10.0));
  for (const auto& s : b.sessions()) EXPECT_TRUE(s.generating()) << s.session_id();
  EXPECT_EQ(b.create_small().error_code(), StatusCode::RESOURCE_EXHAUSTED);

  for (const auto& s : b.sessions()) {
    v1::CloseSessionRequest close;
    close.set_session_id(s.session_id());
    v1::CloseSessionResponse res;
    EXPECT_TRUE(rpc(*b.stub, &Stub::CloseSession, close, res).ok());
  }
  // Every generation stopped and every stream ended within a second, though none was ever read.
  EXPECT_TRUE(all_ended(clients, 1.0));
  EXPECT_LT(b.cpu_over(1.0), 0.3) << "a generation still runs after its session was closed";
  for (const auto& c : clients) EXPECT_EQ(c->data_bytes(), 0) << "a window of 0 took data";
  // A handler blocked in a write held a thread each (8 more); gRPC's own pools may add a few.
  EXPECT_LT(testing::proc_status(b.child.pid, "Threads"), threads_before + 8);
  EXPECT_TRUE(b.holds(0, 1.0));
  EXPECT_TRUE(b.create_small().ok());
}

TEST(Streams, UnreadCreationsHoldTheSessionLimitOnlyUntilTheStallBound) {
  Binary b({"--max-sessions", "8", "--stall-timeout", "1"});
  auto clients = silent_creations(b.child.port, 8);
  ASSERT_TRUE(b.holds(8, 10.0));
  // Their first progress message could not be written: after the bound each call is cancelled,
  // its generation stops and its reserved session is closed.
  EXPECT_TRUE(all_ended(clients, 1.0 + 3.0));
  EXPECT_TRUE(b.holds(0, 2.0));
  EXPECT_LT(b.cpu_over(1.0), 0.3);
  EXPECT_TRUE(b.create_small().ok());
}

TEST(Streams, ASessionWhoseAnswerWasNeverReadIsClosedAgain) {
  Binary b({"--stall-timeout", "1"});
  v1::CreateSessionRequest req;
  *req.mutable_scene() = io::to_proto(testing::support_and_lone_box());
  req.mutable_physics()->set_engine("mujoco");
  testing::SilentClient client(b.child.port, "/adom.v1.PileService/CreateSessionWatched",
                               req.SerializeAsString());
  ASSERT_TRUE(b.holds(1, 10.0));  // made, but its one message cannot be sent
  const auto end = std::chrono::steady_clock::now() + Seconds(4.0);
  while (!client.call_ended() && std::chrono::steady_clock::now() < end)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_TRUE(client.call_ended());
  EXPECT_TRUE(b.holds(0, 1.0)) << "nobody knows the session's id: it must not wait for expiry";
}

TEST(Streams, AnUnreadWatchStreamIsCancelledAfterTheStallBound) {
  Binary b({"--stall-timeout", "1"});
  std::string id;
  ASSERT_TRUE(b.create_small(&id).ok());
  v1::WatchSessionRequest req;
  req.set_session_id(id);
  testing::SilentClient client(b.child.port, "/adom.v1.PileService/WatchSession",
                               req.SerializeAsString());
  const auto t0 = std::chrono::steady_clock::now();
  while (!client.call_ended() && std::chrono::steady_clock::now() - t0 < Seconds(5.0))
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  const double took = Seconds(std::chrono::steady_clock::now() - t0).count();
  EXPECT_TRUE(client.call_ended());
  EXPECT_GE(took, 0.9) << "cancelled before its bound";
  EXPECT_EQ(client.data_bytes(), 0);
  // A removal is not held up by it, and the session is still there.
  v1::RemoveObjectRequest remove;
  remove.set_session_id(id);
  remove.set_object_id(3);
  v1::RemoveObjectResponse res;
  EXPECT_TRUE(rpc(*b.stub, &Stub::RemoveObject, remove, res).ok());
}

// Four clients create, watch, remove with deadlines from 50 ms to 2 s, and close, sometimes
// while the removal runs: every stream's clock only moves on, and every stream ends CLOSED.
TEST(Streams, TheWatchClockNeverRunsBackUnderChurn) {
  Binary b({"--max-sessions", "64"});
  std::vector<std::unique_ptr<testing::Watch>> watches;
  std::mutex watches_mutex;
  std::atomic<int> watching{0}, closed{0}, done{0}, removals{0}, failed{0};
  std::vector<std::thread> clients;
  for (int c = 0; c < 4; ++c)
    clients.emplace_back([&, c] {
      std::mt19937 random(static_cast<unsigned>(c));
      auto stub = v1::PileService::NewStub(grpc::CreateChannel(
          "127.0.0.1:" + std::to_string(b.child.port), grpc::InsecureChannelCredentials()));
      for (int round = 0; round < 6; ++round) {
        std::string id;
        if (!b.create_small(&id, "simbody").ok()) continue;  // removals of a second or so
        {
          std::lock_guard lock(watches_mutex);
          watches.push_back(std::make_unique<testing::Watch>(*stub, id, watching, closed, done));
        }
        const int deadline_ms = std::uniform_int_distribution<int>(50, 2000)(random);
        std::thread closer;
        if (round % 2)  // close it while the removal may still run
          closer = std::thread([&stub, id, deadline_ms] {
            std::this_thread::sleep_for(std::chrono::milliseconds(deadline_ms / 2));
            v1::CloseSessionRequest close;
            close.set_session_id(id);
            v1::CloseSessionResponse res;
            (void)rpc(*stub, &Stub::CloseSession, close, res);
          });
        for (int box : {1, 3}) {
          v1::RemoveObjectRequest remove;
          remove.set_session_id(id);
          remove.set_object_id(box);
          v1::RemoveObjectResponse res;
          const grpc::Status s =
              rpc(*stub, &Stub::RemoveObject, remove, res, std::chrono::milliseconds(deadline_ms));
          ++(s.ok() ? removals : failed);
        }
        if (closer.joinable()) closer.join();
        v1::CloseSessionRequest close;
        close.set_session_id(id);
        v1::CloseSessionResponse res;
        (void)rpc(*stub, &Stub::CloseSession, close, res);
      }
    });
  for (auto& t : clients) t.join();
  const int streams = static_cast<int>(watches.size());
  ASSERT_GT(streams, 12);
  EXPECT_TRUE(testing::wait_for(done, streams, 20.0));
  std::printf("%d streams, %d removals done, %d failed or cut short\n", streams, removals.load(),
              failed.load());
  EXPECT_GT(failed, 0) << "no removal was cut short: the churn tested nothing";
  for (const auto& w : watches) {
    EXPECT_EQ(w->ran_back(), "");
    EXPECT_EQ(w->last_kind(), v1::SESSION_EVENT_KIND_CLOSED);
  }
}

TEST(Streams, AtShutdownEveryOpenWatchStreamGetsClosed) {
  constexpr int kStreams = 1000;
  Binary b({"--grace", "2"});
  std::string id;
  ASSERT_TRUE(b.create_small(&id).ok());
  std::vector<std::unique_ptr<Stub>> stubs;
  for (int c = 0; c < 10; ++c) {
    grpc::ChannelArguments args;
    args.SetInt("adom.test.unique", c);
    stubs.push_back(v1::PileService::NewStub(grpc::CreateCustomChannel(
        "127.0.0.1:" + std::to_string(b.child.port), grpc::InsecureChannelCredentials(), args)));
  }
  std::atomic<int> watching{0}, closed{0}, done{0};
  std::vector<std::unique_ptr<testing::Watch>> watches;
  for (int i = 0; i < kStreams; ++i)
    watches.push_back(std::make_unique<testing::Watch>(*stubs[i % 10], id, watching, closed, done));
  ASSERT_TRUE(testing::wait_for(watching, kStreams, 60));
  kill(b.child.pid, SIGTERM);
  double seconds = 0;
  EXPECT_EQ(testing::wait_exit(b.child.pid, 20.0, seconds), 0);
  b.child.pid = -1;
  EXPECT_TRUE(testing::wait_for(done, kStreams, 20));
  EXPECT_EQ(closed, kStreams) << kStreams - closed << " streams ended without CLOSED";
  for (const auto& w : watches) EXPECT_TRUE(w->status.ok()) << w->status.error_message();
}

}  // namespace
}  // namespace adom
