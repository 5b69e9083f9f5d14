// SPDX-License-Identifier: Apache-2.0
#pragma once
// gRPC answers a request it cannot parse (garbage bytes; a string field that is not UTF-8, which
// proto3 forbids) with INTERNAL and no message, before any handler runs. This interceptor turns
// that answer into INVALID_ARGUMENT with a sentence, and logs it like any other call.

#include <grpcpp/support/server_interceptor.h>

#include <memory>

namespace adom::server {

std::unique_ptr<grpc::experimental::ServerInterceptorFactoryInterface> malformed_request_answer();

}  // namespace adom::server
