// SPDX-License-Identifier: Apache-2.0
#pragma once
// How every server-streaming call writes (WatchSession, CreateSessionWatched): on gRPC's callback
// API, so that no thread waits while a client reads slowly or not at all. Messages wait in a
// bounded queue and go out one at a time; a reader that falls behind loses the oldest droppable
// messages (progress), never the others. A write its client has not taken within the stall bound
// gets the call cancelled by the StreamMonitor, so a client that stops reading holds nothing for
// longer than that; a stream that is ending with an error waits at most kEndingGrace for it.

#include <grpcpp/grpcpp.h>

#include <chrono>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <vector>

namespace adom::server {

using Clock = std::chrono::steady_clock;

/// What the monitor sees of a stream: how long its current write has waited.
class Stallable {
 public:
  virtual ~Stallable() = default;
  /// Cancels the call if a write has waited longer than `bound`; true if it did.
  virtual bool cancel_if_stalled(Clock::time_point now, Clock::duration bound) = 0;
};

/// Every open stream of the server; the reaper calls cancel_stalled() a few times a second.
class StreamMonitor {
 public:
  explicit StreamMonitor(Clock::duration bound) : bound_(bound) {}
  void add(const std::shared_ptr<Stallable>& stream) {
    std::lock_guard lock(mutex_);
    streams_.push_back(stream);
  }
  /// Cancels the streams whose client stopped reading; returns how many.
  int cancel_stalled() {
    std::vector<std::shared_ptr<Stallable>> open;
    {
      std::lock_guard lock(mutex_);
      std::erase_if(streams_, [](const auto& s) { return s.expired(); });
      for (const auto& s : streams_)
        if (auto stream = s.lock()) open.push_back(std::move(stream));
    }
    int n = 0;
    const auto now = Clock::now();
    for (const auto& s : open) n += s->cancel_if_stalled(now, bound_) ? 1 : 0;
    return n;
  }

 private:
  const Clock::duration bound_;
  std::mutex mutex_;
  std::vector<std::weak_ptr<Stallable>> streams_;
};

template <class Message>
class OutboundStream : public grpc::ServerWriteReactor<Message>,
                       public Stallable,
                       public std::enable_shared_from_this<OutboundStream<Message>> {
 public:
  /// Called once, when gRPC is done with the stream: its status, and whether the message sent
  /// as the last one reached the client (false when it was never sent).
  using Done = std::function<void(const grpc::Status&, bool last_delivered)>;
  using Droppable = bool (*)(const Message&);
  static constexpr size_t kMaxQueued = 64;
  static constexpr Clock::duration kEndingGrace = std::chrono::milliseconds(500);

  /// A stream on `ctx`, watched by `monitor` (may be null). The stream keeps itself alive until
  /// gRPC's OnDone; callers may hold it longer (a shared_ptr), never past the server's life.
  static std::shared_ptr<OutboundStream> open(grpc::CallbackServerContext* ctx,
                                              StreamMonitor* monitor, Droppable droppable,
                                              Done done) {
    std::shared_ptr<OutboundStream> s(new OutboundStream(ctx, droppable, std::move(done)));
    s->self_ = s;
    if (monitor) monitor->add(s);
    return s;
  }

  /// Queues `message`; `last`: the stream finishes OK once it is written. Nothing is queued after
  /// the last message or once the stream has ended.
  void send(const Message& message, bool last = false) {
    std::lock_guard lock(mutex_);
    if (finished_ || last_queued_ || ending_) return;
    enqueue_locked(message);
    last_queued_ = last;
    if (!in_flight_) write_next_locked();
  }
  /// Ends the stream with `status`: at once if nothing is being written, else after the write in
  /// flight (queued messages are dropped); a client that does not take it within kEndingGrace is
  /// cancelled.
  void end(const grpc::Status& status) {
    std::lock_guard lock(mutex_);
    if (finished_ || ending_) return;
    ending_ = status;
    queue_.clear();
    last_queued_ = false;
    if (!in_flight_) finish_locked(status);
  }
  /// True once the client went away, the call was cancelled or the stream finished: a producer
  /// stops then.
  bool gone() const {
    std::lock_guard lock(mutex_);
    return finished_ || cancelled_;
  }

  bool cancel_if_stalled(Clock::time_point now, Clock::duration bound) override {
    std::lock_guard lock(mutex_);
    if (!in_flight_ || cancelled_ || done_called_) return false;
    if (now - write_started_ <= (ending_ ? std::min(bound, kEndingGrace) : bound)) return false;
    cancelled_ = true;
    ctx_->TryCancel();  // the write in flight then completes as failed, which finishes
    return true;
  }

 private:
  OutboundStream(grpc::CallbackServerContext* ctx, Droppable droppable, Done done)
      : ctx_(ctx), droppable_(droppable), done_(std::move(done)) {}

  void enqueue_locked(const Message& message) {
    if (queue_.size() >= kMaxQueued && droppable_) {
      auto oldest = std::find_if(queue_.begin(), queue_.end(), droppable_);
      if (oldest != queue_.end())
        queue_.erase(oldest);
      else if (droppable_(message))
        return;
    }
    queue_.push_back(message);
  }
  void write_next_locked() {
    if (finished_) return;
    if (writing_last_) {
      last_delivered_ = true;
      return finish_locked(grpc::Status::OK);
    }
    if (ending_) return finish_locked(*ending_);
    if (queue_.empty()) return;
    writing_ = std::move(queue_.front());
    queue_.pop_front();
    writing_last_ = last_queued_ && queue_.empty();
    in_flight_ = true;
    write_started_ = Clock::now();
    this->StartWrite(&writing_);
  }
  void OnWriteDone(bool ok) override {
    std::lock_guard lock(mutex_);
    in_flight_ = false;
    if (!ok) {  // the client went away, or the call was cancelled
      cancelled_ = true;
      return finish_locked(grpc::Status::CANCELLED);
    }
    write_next_locked();
  }
  void OnCancel() override {
    std::lock_guard lock(mutex_);
    cancelled_ = true;
    if (!in_flight_) finish_locked(grpc::Status::CANCELLED);
    // else OnWriteDone(false) follows and finishes
  }
  void finish_locked(const grpc::Status& status) {
    if (finished_) return;
    finished_ = true;
    status_ = status;
    this->Finish(status);
  }
  void OnDone() override {
    std::shared_ptr<OutboundStream> last;
    {
      std::lock_guard lock(mutex_);
      done_called_ = true;
      last = std::move(self_);
    }
    if (done_) done_(status_, last_delivered_);
    // `last` may be the final owner: the stream is deleted here, or when a producer lets go.
  }

  mutable std::mutex mutex_;
  grpc::CallbackServerContext* const ctx_;  // valid until OnDone
  const Droppable droppable_;
  const Done done_;
  std::deque<Message> queue_;
  Message writing_;  // the message in flight: gRPC reads it until OnWriteDone
  bool in_flight_ = false, writing_last_ = false, last_queued_ = false, last_delivered_ = false;
  bool finished_ = false, cancelled_ = false, done_called_ = false;
  std::optional<grpc::Status> ending_;
  Clock::time_point write_started_;
  grpc::Status status_;
  std::shared_ptr<OutboundStream> self_;  // keeps the stream alive until gRPC's OnDone
};

}  // namespace adom::server
