// SPDX-License-Identifier: Apache-2.0
#include "server.h"

#include <grpcpp/ext/proto_server_reflection_plugin.h>
#include <grpcpp/health_check_service_interface.h>
#include <spdlog/spdlog.h>

#include <thread>
#include <vector>

#include "adom/bearer_token.h"
#include "adom/plugin_loader.h"
#include "adom/scene_io.h"
#include "grpc/health/v1/health.pb.h"
#include "malformed_request.h"

namespace adom::server {
namespace {

Result<std::shared_ptr<grpc::ServerCredentials>> credentials(const ServerOptions& o) {
  if (o.tls_cert.empty() != o.tls_key.empty()) return Error{"--tls-cert and --tls-key go together"};
  if (o.tls_cert.empty()) return grpc::InsecureServerCredentials();
  const auto cert = read_text_file(o.tls_cert);
  if (!cert) return Error{"--tls-cert: " + cert.error()};
  const auto key = read_text_file(o.tls_key);
  if (!key) return Error{"--tls-key: " + key.error()};
  grpc::SslServerCredentialsOptions ssl;
  ssl.pem_key_cert_pairs.push_back({*key, *cert});
  return grpc::SslServerCredentials(ssl);
}

Result<std::string> token(const std::string& path) {
  if (path.empty()) return std::string();
  auto text = read_text_file(path);
  if (!text) return Error{"--token-file: " + text.error()};
  std::string t = *text;
  while (!t.empty() && std::isspace(static_cast<unsigned char>(t.back()))) t.pop_back();
  if (t.empty()) return Error{"--token-file: " + path + " is empty"};
  if (auto why = bearer_token_problem(t); !why.empty())
    return Error{"--token-file: " + path + ": " + why};
  return t;
}

// gRPC itself accepts ports above 65535 without complaint.
bool valid_listen_address(const std::string& listen) {
  const size_t colon = listen.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == listen.size()) return false;
  const std::string port = listen.substr(colon + 1);
  return port.size() <= 5 && std::all_of(port.begin(), port.end(), ::isdigit) &&
         std::stoi(port) <= 65535;
}

}  // namespace

Result<std::unique_ptr<Server>> Server::start(const ServerOptions& o) {
  if (!valid_listen_address(o.listen))
    return Error{"--listen takes HOST:PORT with a port in [0, 65535], not '" + o.listen + "'"};
  if (auto e = o.physics.invalid_reason(); !e.empty()) return Error{e};
  if (o.limits.max_sessions < 1 || o.limits.max_boxes < 1 || o.limits.max_watchers < 1 ||
      o.limits.rig.frame_bytes < 1 || o.max_message_bytes < 1024)
    return Error{"limits must be positive (and messages at least 1 KiB)"};
  if (o.limits.max_boxes > kMaxBoxes)
    return Error{"--max-boxes must be at most " + std::to_string(kMaxBoxes) +
                 " (adom's limit for every engine, docs/limits.md)"};
  RigDrivers drivers = builtin_rig_drivers();
  if (!o.plugin_dir.empty())
    if (auto n = load_plugins(o.plugin_dir, default_registry(), drivers); !n)
      return Error{n.error()};
  auto creds = credentials(o);
  if (!creds) return Error{creds.error()};
  auto tok = token(o.token_file);
  if (!tok) return Error{tok.error()};

  std::unique_ptr<Server> s(new Server());
  s->drivers_ = std::move(drivers);
  s->service_ =
      std::make_unique<PileService>(default_registry(), s->drivers_, o.limits, o.physics, *tok);
  grpc::EnableDefaultHealthCheckService(true);
  grpc::reflection::InitProtoReflectionServerBuilderPlugin();
  // Reflection lists the health service; its descriptors must be linked in for it to describe it.
  (void)grpc::health::v1::HealthCheckRequest::descriptor();
  grpc::ServerBuilder builder;
  // gRPC turns SO_REUSEPORT on by default: a second server on a used port would "listen" and take
  // a share of the first one's connections.
  builder.AddChannelArgument(GRPC_ARG_ALLOW_REUSEPORT, 0);
  builder.AddListeningPort(o.listen, *creds, &s->port_);
  builder.RegisterService(s->service_.get());
  builder.SetMaxReceiveMessageSize(o.max_message_bytes);
  builder.SetMaxSendMessageSize(o.max_message_bytes);
  std::vector<std::unique_ptr<grpc::experimental::ServerInterceptorFactoryInterface>> intercept;
  intercept.push_back(malformed_request_answer());
  builder.experimental().SetInterceptorCreators(std::move(intercept));
  s->grpc_ = builder.BuildAndStart();
  if (!s->grpc_ || s->port_ == 0)
    return Error{"cannot listen on " + o.listen + " (address in use or malformed?)"};
  s->grpc_->GetHealthCheckService()->SetServingStatus(true);
  s->reaper_ = std::jthread([svc = s->service_.get()](std::stop_token stop) {
    while (!stop.stop_requested()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
      if (int n = svc->sessions().expire_idle(); n > 0)
        spdlog::info("expired {} idle session(s)", n);
      if (int n = svc->cancel_stalled_streams(); n > 0)
        spdlog::warn("cancelled {} stream(s) whose client stopped reading", n);
    }
  });
  return s;
}

void Server::shutdown(std::chrono::milliseconds grace) {
  if (stopped_) return;
  stopped_ = true;
  grpc_->GetHealthCheckService()->SetServingStatus(false);
  const auto t0 = std::chrono::steady_clock::now();
  // Watch streams never finish on their own, so they end first, each with CLOSED; other calls
  // get what is left of the grace.
  service_->stop_watches(grace);
  service_->drain();  // calls arriving from now on: UNAVAILABLE, which clients may retry
  // The grace ends early when the running calls do: idle connections hold nothing up.
  while (service_->calls_running() > 0 && std::chrono::steady_clock::now() - t0 < grace)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  // Then the running calls are told to stop, and answer UNAVAILABLE within one engine step; gRPC
  // cancels whatever is left a margin later.
  service_->stop();
  const auto margin =
      service_->calls_running() > 0 ? std::chrono::milliseconds(500) : std::chrono::milliseconds(0);
  grpc_->Shutdown(std::chrono::system_clock::now() + margin);
  grpc_->Wait();
  reaper_.request_stop();
  spdlog::info(
      "server stopped after {:.0f} ms",
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
}

Server::~Server() {
  if (grpc_) shutdown(std::chrono::milliseconds(0));
}

}  // namespace adom::server
