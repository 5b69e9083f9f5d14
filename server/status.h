// SPDX-License-Identifier: Apache-2.0
#pragma once
// The one place a core Error becomes a gRPC status.

#include <grpcpp/grpcpp.h>

#include "adom/exit_codes.h"

namespace adom::server {

inline grpc::Status status_of(const Error& e, const std::string& context = "") {
  const std::string message = context.empty() ? e.message : context + ": " + e.message;
  return {static_cast<grpc::StatusCode>(grpc_code_of(e.code)), message};
}

}  // namespace adom::server
