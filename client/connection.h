// SPDX-License-Identifier: Apache-2.0
#pragma once
// adom-client's channel to the server: credentials, per-call deadline and token, and a failed
// call as an exception that carries its status.

#include <grpcpp/grpcpp.h>

#include <memory>
#include <string>

#include "adom/v1/pile_service.grpc.pb.h"
#include "requests.h"

namespace adom::client {

struct CallFailed {
  std::string what;  // the RPC's name
  grpc::Status status;
};

/// What went wrong, one sentence of ours first: where a transport failure has a likely cause (a
/// TLS server asked in plaintext, nothing listening), it is named before gRPC's own text.
std::string failure_sentence(const CallFailed& f, const Options& o);

/// The status code's name as the proto spells it ("INVALID_ARGUMENT").
const char* status_name(grpc::StatusCode code);

/// adom-client's exit code for a failed call, the same as `adom`'s for the same kind of cause:
/// 2 for input the server refused (INVALID_ARGUMENT, NOT_FOUND, FAILED_PRECONDITION,
/// OUT_OF_RANGE, ALREADY_EXISTS), 1 for everything else (unreachable, internal, cancelled).
int exit_code_of(grpc::StatusCode code);

class Connection {
 public:
  explicit Connection(const Options& o);

  /// Calls a unary RPC; throws CallFailed when its status is not OK.
  template <class Req, class Res, class Fn>
  Res call(const char* what, const Req& req, Fn fn) {
    grpc::ClientContext ctx;
    prepare(ctx);
    Res res;
    grpc::Status s = (stub_.get()->*fn)(&ctx, req, &res);
    if (!s.ok()) throw CallFailed{what, s};
    return res;
  }

  /// The deadline (--timeout) and the token on a call's context.
  void prepare(grpc::ClientContext& ctx) const;

  v1::PileService::Stub& stub() { return *stub_; }
  std::shared_ptr<grpc::Channel> channel() { return channel_; }

 private:
  const Options& o_;
  std::string token_;
  std::shared_ptr<grpc::Channel> channel_;
  std::unique_ptr<v1::PileService::Stub> stub_;
};

}  // namespace adom::client
