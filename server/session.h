// SPDX-License-Identifier: Apache-2.0
#pragma once
// The server's sessions: one pile each, its calls serialised by `busy`, watched by any number of
// WatchSession streams. The store enforces the session limit and expires idle sessions.

#include <grpcpp/grpcpp.h>

#include <atomic>
#include <chrono>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <vector>

#include "adom/pile.h"
#include "adom/scene.h"
#include "adom/v1/pile_service.pb.h"
#include "outbound_stream.h"

namespace adom::server {

/// A WatchSession stream: CLOSED is its last event; pose updates are what a slow reader loses.
using WatchStream = OutboundStream<v1::WatchSessionResponse>;
inline bool droppable_event(const v1::WatchSessionResponse& e) {
  return e.kind() == v1::SESSION_EVENT_KIND_POSES || e.kind() == v1::SESSION_EVENT_KIND_GENERATING;
}

struct Session {
  std::string id;
  v1::Backend backend = v1::BACKEND_SIMULATED;
  std::string engine;  // of its removals and DBA rollouts
  // True while CreateSession generates the pile: it holds busy meanwhile, so calls on the session
  // wait for the pile; pile is null until then.
  std::atomic<bool> generating{false};
  std::timed_mutex busy;       // held by the call working on this session
  std::unique_ptr<Pile> pile;  // used only by the call holding busy (its physics() is fixed)
  // The pile as clients see it (the truth, or the perceived boxes where there is none). Written
  // only by a call holding busy, and then under scene_mutex too, so that cheap readers
  // (GetScene, WatchSession, ListSessions) need not wait for a long call.
  std::mutex scene_mutex;
  Scene scene;
  std::vector<int> removed;
  std::string unchangeable;  // the pile's unchangeable_reason(), for GetScene's readers
  // Simulated s since the session began, its generation included: the one clock of its events.
  // It only moves on (advance_clock, publish), under the watchers' lock, so that every event of
  // every stream carries the clock as it stood when the event was sent, and none runs back.
  std::atomic<double> sim_clock{0.0};
  // Whether the pile stands as it is (a given scene's check; then each removal's rest), for the
  // next removal's input_at_rest; absent where there is no truth to check.
  std::optional<bool> pile_at_rest;
  std::atomic<Clock::rep> last_used{0};
  // s without a call before the store closes it; 0 until CreateSession sets it: the store's own.
  std::atomic<long> idle_expiry{0};
  std::atomic<bool> closed{false};

  void touch() { last_used = Clock::now().time_since_epoch().count(); }
  double idle_seconds() const;
  /// Moves the clock on to `at` (simulated s) if that is later; returns the clock.
  double advance_clock(double at);
  /// Sends `event` to every watcher, stamped with the clock, first moved on to `at` if given.
  void publish(v1::WatchSessionResponse event, std::optional<double> at = std::nullopt);
  /// Adds a watcher: `first()` is its first event (stamped like the others, and CLOSED for a
  /// closed session), then every event published after it, with nothing lost in between.
  void watch(const std::shared_ptr<WatchStream>& stream,
             const std::function<v1::WatchSessionResponse()>& first);
  bool watched();

 private:
  std::mutex watchers_mutex_;
  std::vector<std::weak_ptr<WatchStream>> watchers_;
};

class SessionStore {
 public:
  SessionStore(int max_sessions, std::chrono::seconds idle_expiry)
      : max_sessions_(max_sessions), idle_expiry_(idle_expiry) {}

  /// RESOURCE_EXHAUSTED when the store is full.
  grpc::Status add(std::unique_ptr<Pile> pile, Scene scene, v1::Backend backend,
                   std::shared_ptr<Session>& out);
  /// A session whose pile is still to be generated: listed and watchable at once, `generating`,
  /// its busy lock held by the caller (who must adopt it) before any other call can see it.
  grpc::Status reserve(v1::Backend backend, std::string engine, std::shared_ptr<Session>& out);
  /// NOT_FOUND for an unknown (or expired, or closed) id.
  grpc::Status find(const std::string& id, std::shared_ptr<Session>& out);
  grpc::Status close(const std::string& id);
  std::vector<std::shared_ptr<Session>> list();
  /// Closes sessions idle for longer than the expiry; returns how many.
  int expire_idle();
  /// Closes every session (server shutdown), ending their watchers.
  void close_all();

 private:
  void close_locked(std::map<std::string, std::shared_ptr<Session>>::iterator it,
                    const std::string& reason);
  grpc::Status insert_locked(std::shared_ptr<Session>& out);

  const int max_sessions_;
  const std::chrono::seconds idle_expiry_;
  std::mutex mutex_;
  std::map<std::string, std::shared_ptr<Session>> sessions_;
  uint64_t next_id_ = 1;
};

}  // namespace adom::server
