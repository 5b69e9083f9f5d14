// SPDX-License-Identifier: Apache-2.0
#pragma once
// The adom gRPC server: PileService plus the standard health and reflection services, optional
// TLS and bearer token, selector plug-ins, idle-session expiry, graceful shutdown.

#include <grpcpp/grpcpp.h>

#include <memory>
#include <string>
#include <thread>

#include "adom/result.h"
#include "pile_service.h"

namespace adom::server {

struct ServerOptions {
  std::string listen = "127.0.0.1:50051";  // port 0: a free one (see Server::port)
  std::string tls_cert, tls_key;           // PEM files; both or neither
  std::string token_file;                  // calls need "authorization: Bearer <its content>"
  std::string plugin_dir;                  // selector plug-ins (*.so) to load
  ServiceLimits limits;
  int max_message_bytes = 4 << 20;
  PhysicsParams physics;
};

class Server {
 public:
  /// Loads plug-ins, binds and starts serving; the error says what was wrong.
  static Result<std::unique_ptr<Server>> start(const ServerOptions& options);
  ~Server();

  int port() const { return port_; }
  /// Health goes NOT_SERVING, new calls are refused, running ones get `grace` to finish, then
  /// they are cancelled. Returns when the server has stopped.
  void shutdown(std::chrono::milliseconds grace);

 private:
  Server() = default;
  RigDrivers drivers_;  // the service's camera and arm drivers: built-in and plug-ins
  std::unique_ptr<PileService> service_;
  std::unique_ptr<grpc::Server> grpc_;
  int port_ = 0;
  std::jthread reaper_;  // expires idle sessions
  bool stopped_ = false;
};

}  // namespace adom::server
