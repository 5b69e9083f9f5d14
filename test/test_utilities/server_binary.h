// SPDX-License-Identifier: Apache-2.0
#pragma once
// The adom-server binary on a free loopback port with a stub to it, killed when the test ends
// unless terminate() stopped it; what it costs (CPU) is read through /proc.

#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>

#include <chrono>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "adom/v1/pile_service.grpc.pb.h"
#include "test_utilities/server_process.h"

namespace adom::testing {

struct ServerBinary {
  Child child;
  std::shared_ptr<grpc::Channel> channel;
  std::unique_ptr<v1::PileService::Stub> stub;

  explicit ServerBinary(const std::vector<std::string>& extra = {}) {
    child = spawn_server(extra);
    EXPECT_GT(child.port, 0);
    channel = grpc::CreateChannel("127.0.0.1:" + std::to_string(child.port),
                                  grpc::InsecureChannelCredentials());
    stub = v1::PileService::NewStub(channel);
  }
  ~ServerBinary() {
    if (child.pid <= 0) return;
    kill(child.pid, SIGKILL);
    waitpid(child.pid, nullptr, 0);
  }
  ServerBinary(const ServerBinary&) = delete;
  ServerBinary& operator=(const ServerBinary&) = delete;

  /// SIGTERM, and the exit status (-2: had to be killed) and how long it took.
  int terminate(double& seconds) {
    kill(child.pid, SIGTERM);
    const int status = wait_exit(child.pid, 20.0, seconds);
    child.pid = -1;
    return status;
  }
  /// CPU seconds the server burns over the next `window` s.
  double cpu_over(double window) const {
    const double before = cpu_seconds(child.pid);
    std::this_thread::sleep_for(std::chrono::duration<double>(window));
    return cpu_seconds(child.pid) - before;
  }
};

}  // namespace adom::testing
