// SPDX-License-Identifier: Apache-2.0
#pragma once
// One WatchSession stream on gRPC's callback API: it holds no thread while it waits. Events
// pushed by the session are queued (bounded, see EventQueue) and written one at a time; the
// stream finishes after writing CLOSED, when the client goes away, or when the server ends it.

#include <grpcpp/grpcpp.h>

#include <atomic>
#include <functional>
#include <memory>
#include <mutex>

#include "session.h"

namespace adom::server {

class WatchStream final : public grpc::ServerWriteReactor<v1::WatchSessionResponse>,
                          public Watcher,
                          public std::enable_shared_from_this<WatchStream> {
 public:
  /// Called once, when gRPC is done with the stream, with its final status.
  using DoneCallback = std::function<void(const grpc::Status&)>;

  /// A stream that finishes at once with `status` (refused before it started).
  static WatchStream* refuse(const grpc::Status& status, DoneCallback done);
  /// A stream that writes `first()` and then the session's events. first() is called after the
  /// stream is registered, so that no event is lost between the first one and the rest.
  static WatchStream* start(Session& session,
                            const std::function<v1::WatchSessionResponse()>& first,
                            DoneCallback done);

  void push(const v1::WatchSessionResponse& event) override;

 private:
  explicit WatchStream(DoneCallback done) : done_(std::move(done)) {}
  void OnWriteDone(bool ok) override;
  void OnCancel() override;
  void OnDone() override;
  // With mutex_ held: writes the next queued event, or finishes after CLOSED.
  void write_next_locked();
  void finish_locked(const grpc::Status& status);

  std::mutex mutex_;
  EventQueue queue_;
  v1::WatchSessionResponse writing_;  // the event in flight; gRPC reads it until OnWriteDone
  bool in_flight_ = false, finished_ = false, closed_written_ = false;
  grpc::Status status_;
  DoneCallback done_;
  std::shared_ptr<WatchStream> self_;  // keeps the stream alive until gRPC's OnDone
};

}  // namespace adom::server
