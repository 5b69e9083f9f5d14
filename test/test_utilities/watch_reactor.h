// SPDX-License-Identifier: Apache-2.0
#pragma once
// One WatchSession stream on gRPC's callback client API (no thread of its own): it counts the
// events that matter to the tests and checks, event by event, that the session's clock never
// runs back.

#include <grpcpp/grpcpp.h>

#include <atomic>
#include <mutex>
#include <string>
#include <thread>

#include "adom/v1/pile_service.grpc.pb.h"

namespace adom::testing {

class Watch final : public grpc::ClientReadReactor<v1::WatchSessionResponse> {
 public:
  Watch(v1::PileService::Stub& stub, const std::string& session, std::atomic<int>& watching,
        std::atomic<int>& closed, std::atomic<int>& done)
      : watching_(watching), closed_(closed), done_(done) {
    req_.set_session_id(session);
    ctx_.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(120));
    stub.async()->WatchSession(&ctx_, &req_, this);
    StartRead(&event_);
    StartCall();
  }
  void OnReadDone(bool ok) override {
    if (!ok) return;
    {
      std::lock_guard lock(mutex_);
      if (event_.sim_time() < last_time_) {
        clock_ran_back_ = true;
        ran_back_ = v1::SessionEventKind_Name(last_kind_) + " at " + std::to_string(last_time_) +
                    " s, then " + v1::SessionEventKind_Name(event_.kind()) + " at " +
                    std::to_string(event_.sim_time()) + " s";
      }
      last_time_ = event_.sim_time();
      last_kind_ = event_.kind();
    }
    if (event_.kind() == v1::SESSION_EVENT_KIND_WATCHING) ++watching_;
    if (event_.kind() == v1::SESSION_EVENT_KIND_CLOSED) ++closed_;
    StartRead(&event_);
  }
  void OnDone(const grpc::Status& s) override {
    status = s;
    ++done_;
  }
  void cancel() { ctx_.TryCancel(); }
  /// Empty while the clock never ran back; else the two events where it did.
  std::string ran_back() const {
    std::lock_guard lock(mutex_);
    return clock_ran_back_ ? ran_back_ : "";
  }
  v1::SessionEventKind last_kind() const {
    std::lock_guard lock(mutex_);
    return last_kind_;
  }
  grpc::Status status;

 private:
  grpc::ClientContext ctx_;
  v1::WatchSessionRequest req_;
  v1::WatchSessionResponse event_;
  std::atomic<int>&watching_, &closed_, &done_;
  mutable std::mutex mutex_;
  double last_time_ = 0.0;
  v1::SessionEventKind last_kind_ = v1::SESSION_EVENT_KIND_UNSPECIFIED;
  bool clock_ran_back_ = false;
  std::string ran_back_;
};

/// Waits up to `seconds` for `n` to reach `target`.
inline bool wait_for(const std::atomic<int>& n, int target, double seconds) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (n < target && std::chrono::steady_clock::now() < end)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  return n >= target;
}

}  // namespace adom::testing
