// SPDX-License-Identifier: Apache-2.0
#pragma once
// The one place a core Error becomes a gRPC status.

#include <grpcpp/grpcpp.h>

#include "adom/result.h"

namespace adom::server {

inline grpc::Status status_of(const Error& e, const std::string& context = "") {
  const std::string message = context.empty() ? e.message : context + ": " + e.message;
  switch (e.code) {
    case ErrorCode::kInvalidArgument:
      return {grpc::StatusCode::INVALID_ARGUMENT, message};
    case ErrorCode::kNotFound:
      return {grpc::StatusCode::NOT_FOUND, message};
    case ErrorCode::kFailedPrecondition:
      return {grpc::StatusCode::FAILED_PRECONDITION, message};
    case ErrorCode::kUnavailable:
      return {grpc::StatusCode::UNAVAILABLE, message};
    case ErrorCode::kResourceExhausted:
      return {grpc::StatusCode::RESOURCE_EXHAUSTED, message};
    case ErrorCode::kInternal:
      return {grpc::StatusCode::INTERNAL, message};
  }
  return {grpc::StatusCode::UNKNOWN, message};
}

}  // namespace adom::server
