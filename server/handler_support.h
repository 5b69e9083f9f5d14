// SPDX-License-Identifier: Apache-2.0
#pragma once
// What the PileService handler files share: statuses for bad input and for stopped work, and
// the call's deadline.

#include <grpcpp/grpcpp.h>

#include <functional>
#include <optional>
#include <string>

#include "adom/observation.h"
#include "adom/quote.h"
#include "adom/selector.h"
#include "adom/v1/pile_service.pb.h"
#include "deadline.h"
#include "session.h"

namespace adom::server {

inline grpc::Status invalid(const std::string& message) {
  return {grpc::StatusCode::INVALID_ARGUMENT, message};
}

// The client's deadline on the steady clock, or none.
inline std::optional<Clock::time_point> deadline_of(const grpc::ServerContextBase* ctx) {
  return deadline_from(ctx->raw_deadline());
}

// When a call's work must give up, as its handler knows it: the client's deadline and whether the
// client went away. A callback call's work asks its stream, never the context (which goes with
// the stream's end, while the work may still be running).
struct CallEnd {
  std::optional<Clock::time_point> deadline;
  std::function<bool()> client_left;
};
inline CallEnd call_end(grpc::ServerContext* ctx) {
  return {deadline_of(ctx), [ctx] { return ctx->IsCancelled(); }};
}

// Why a stopped call stopped: its deadline, the server shutting down (retryable elsewhere), its
// session closed under it, or the client going away.
inline grpc::Status stopped_status(const StopCondition& stop, const char* what, bool shutting_down,
                                   const Session* session) {
  if (stop.past_deadline())
    return {grpc::StatusCode::DEADLINE_EXCEEDED, std::string(what) + " passed the call's deadline"};
  if (shutting_down)
    return {grpc::StatusCode::UNAVAILABLE,
            std::string(what) + " was stopped: the server is shutting down"};
  if (session && session->closed)
    return {grpc::StatusCode::NOT_FOUND, std::string(what) + " was stopped: session " +
                                             adom::quoted(session->id) + " was closed"};
  return {grpc::StatusCode::CANCELLED, std::string(what) + " was cancelled"};
}

/// A request's knowledge as the core's observe options (viewpoint, noise, unknown space...).
grpc::Status read_knowledge(const v1::Knowledge& knowledge, ObserveOptions& options);

}  // namespace adom::server
