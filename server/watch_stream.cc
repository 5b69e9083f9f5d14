// SPDX-License-Identifier: Apache-2.0
#include "watch_stream.h"

namespace adom::server {

WatchStream* WatchStream::refuse(const grpc::Status& status, DoneCallback done) {
  auto* stream = new WatchStream(std::move(done));
  stream->self_.reset(stream);
  std::lock_guard lock(stream->mutex_);
  stream->finish_locked(status);
  return stream;
}

WatchStream* WatchStream::start(Session& session,
                                const std::function<v1::WatchSessionResponse()>& first,
                                DoneCallback done) {
  auto* stream = new WatchStream(std::move(done));
  stream->self_.reset(stream);
  // Events published from the registration on are queued behind the first one: the stream
  // counts as writing until the first event is under way. (No lock here: a publisher holding
  // the session's watcher list may be waiting for this stream's.)
  stream->in_flight_ = true;
  session.watch(stream->self_);
  const v1::WatchSessionResponse watching = first();
  std::lock_guard lock(stream->mutex_);
  stream->writing_ = watching;
  stream->closed_written_ = watching.kind() == v1::SESSION_EVENT_KIND_CLOSED;
  stream->StartWrite(&stream->writing_);
  return stream;
}

void WatchStream::push(const v1::WatchSessionResponse& event) {
  std::lock_guard lock(mutex_);
  if (finished_ || closed_written_) return;
  queue_.push(event);
  if (!in_flight_) write_next_locked();
}

void WatchStream::write_next_locked() {
  if (finished_) return;
  if (closed_written_) return finish_locked(grpc::Status::OK);
  if (!queue_.pop(writing_)) return;
  in_flight_ = true;
  closed_written_ = writing_.kind() == v1::SESSION_EVENT_KIND_CLOSED;
  StartWrite(&writing_);
}

void WatchStream::OnWriteDone(bool ok) {
  std::lock_guard lock(mutex_);
  in_flight_ = false;
  if (!ok) return finish_locked(grpc::Status::OK);  // the client went away
  write_next_locked();
}

void WatchStream::OnCancel() {
  std::lock_guard lock(mutex_);
  if (!in_flight_) finish_locked(grpc::Status::CANCELLED);
  // else OnWriteDone(false) follows and finishes
}

void WatchStream::finish_locked(const grpc::Status& status) {
  if (finished_) return;
  finished_ = true;
  status_ = status;
  Finish(status);
}

void WatchStream::OnDone() {
  if (done_) done_(status_);
  std::shared_ptr<WatchStream> last;
  {
    std::lock_guard lock(mutex_);
    last = std::move(self_);
  }
  // `last` may be the final owner: the stream is deleted here, or when a publisher lets go.
}

}  // namespace adom::server
