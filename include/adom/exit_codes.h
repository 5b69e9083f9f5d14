// SPDX-License-Identifier: Apache-2.0
#pragma once
// One answer per kind of failure on every path: the core's ErrorCode, the gRPC status the server
// sends for it, and the exit status of `adom` and `adom-client` (docs/limits.md, "Exit codes").
// 2: the caller's to fix (the input, the request, what it asks for); 1: not the caller's (a
// device or service gone, a deadline, our bug). `adom-client clear` adds 3: the pile was not
// cleared.

#include "adom/result.h"

namespace adom {

struct FailureKind {
  int grpc_code;          // grpc::StatusCode's value (the core does not include gRPC)
  const char* grpc_name;  // as the client prints it
  int exit_code;
  const char* meaning;
};

/// Every gRPC status code, in its numbering, with the exit code adom-client gives it.
inline constexpr FailureKind kFailureKinds[] = {
    {0, "OK", 0, "done"},
    {1, "CANCELLED", 1, "the call was cancelled"},
    {2, "UNKNOWN", 1, "a failure the server did not classify"},
    {3, "INVALID_ARGUMENT", 2, "bad input: a flag, a file, a request field out of range"},
    {4, "DEADLINE_EXCEEDED", 1, "the work did not finish within the deadline"},
    {5, "NOT_FOUND", 2, "no such box, session, selector, planner or file"},
    {6, "ALREADY_EXISTS", 2, "the name is taken"},
    {7, "PERMISSION_DENIED", 2, "the token is not allowed this"},
    {8, "RESOURCE_EXHAUSTED", 2, "over a limit: ask for less (docs/limits.md), or close sessions"},
    {9, "FAILED_PRECONDITION", 2, "valid input in the wrong state (a box already removed)"},
    {10, "ABORTED", 1, "the work was abandoned (the server is stopping)"},
    {11, "OUT_OF_RANGE", 2, "bad input: past the end"},
    {12, "UNIMPLEMENTED", 1, "the server does not offer this call"},
    {13, "INTERNAL", 1, "our bug or a library's failure"},
    {14, "UNAVAILABLE", 1, "the server, a device or a recording is gone for now: retry"},
    {15, "DATA_LOSS", 1, "data was lost"},
    {16, "UNAUTHENTICATED", 2, "no token, or the token was refused"},
};

/// The gRPC status code of a core error (the server's one mapping, server/status.h).
constexpr int grpc_code_of(ErrorCode code) {
  switch (code) {
    case ErrorCode::kInvalidArgument:
      return 3;
    case ErrorCode::kNotFound:
      return 5;
    case ErrorCode::kFailedPrecondition:
      return 9;
    case ErrorCode::kUnavailable:
      return 14;
    case ErrorCode::kResourceExhausted:
      return 8;
    case ErrorCode::kInternal:
      return 13;
  }
  return 2;
}

/// The exit status for a gRPC status code (adom-client) ...
constexpr int exit_code_of_grpc(int grpc_code) {
  for (const FailureKind& k : kFailureKinds)
    if (k.grpc_code == grpc_code) return k.exit_code;
  return 1;
}

/// ... and for a core error (adom): the same, through the status the server would send.
constexpr int exit_code_of(ErrorCode code) { return exit_code_of_grpc(grpc_code_of(code)); }

}  // namespace adom
