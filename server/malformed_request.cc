// SPDX-License-Identifier: Apache-2.0
#include "malformed_request.h"

#include <spdlog/spdlog.h>

#include <string>

namespace adom::server {
namespace {

using grpc::experimental::InterceptionHookPoints;

class MalformedRequest final : public grpc::experimental::Interceptor {
 public:
  explicit MalformedRequest(const char* method) : method_(method ? method : "?") {}

  void Intercept(grpc::experimental::InterceptorBatchMethods* batch) override {
    // A message that could not be parsed reaches the interceptors as none.
    if (batch->QueryInterceptionHookPoint(InterceptionHookPoints::POST_RECV_MESSAGE) &&
        batch->GetRecvMessage() == nullptr)
      malformed_ = true;
    // Synchronous handlers answer it INTERNAL, callback streams UNIMPLEMENTED; both empty.
    const auto code = batch->QueryInterceptionHookPoint(InterceptionHookPoints::PRE_SEND_STATUS)
                          ? batch->GetSendStatus().error_code()
                          : grpc::StatusCode::OK;
    if (malformed_ &&
        (code == grpc::StatusCode::INTERNAL || code == grpc::StatusCode::UNIMPLEMENTED)) {
      const std::string message =
          "the request could not be parsed as " + method_ +
          "'s request message (malformed protobuf bytes, or a string field that is not UTF-8)";
      spdlog::warn("rpc={} status={} error={}", method_,
                   static_cast<int>(grpc::StatusCode::INVALID_ARGUMENT), message);
      batch->ModifySendStatus({grpc::StatusCode::INVALID_ARGUMENT, message});
    }
    batch->Proceed();
  }

 private:
  std::string method_;  // gRPC's own method path, never the client's text
  bool malformed_ = false;
};

class Factory final : public grpc::experimental::ServerInterceptorFactoryInterface {
 public:
  grpc::experimental::Interceptor* CreateServerInterceptor(
      grpc::experimental::ServerRpcInfo* info) override {
    return new MalformedRequest(info->method());
  }
};

}  // namespace

std::unique_ptr<grpc::experimental::ServerInterceptorFactoryInterface> malformed_request_answer() {
  return std::make_unique<Factory>();
}

}  // namespace adom::server
