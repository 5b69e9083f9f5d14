// SPDX-License-Identifier: Apache-2.0
#pragma once
// An adom server on a free loopback port inside the test process, and a stub to call it.

#include <grpcpp/generic/generic_stub.h>
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>
#include <spdlog/spdlog.h>

#include "adom/io/proto.h"
#include "adom/io/rig_files.h"
#include "adom/markers.h"
#include "adom/v1/pile_service.grpc.pb.h"
#include "server.h"
#include "test_utilities/scenes.h"

namespace adom::testing {

struct TestServer {
  std::unique_ptr<server::Server> server;
  std::shared_ptr<grpc::Channel> channel;
  std::unique_ptr<v1::PileService::Stub> stub;

  explicit TestServer(server::ServerOptions options = {}) {
    options.listen = "127.0.0.1:0";
    spdlog::set_level(spdlog::level::warn);  // one line per call would drown the test output
    auto started = server::Server::start(options);
    if (!started) throw std::runtime_error(started.error());
    server = std::move(started).value();
    channel = grpc::CreateChannel("127.0.0.1:" + std::to_string(server->port()),
                                  grpc::InsecureChannelCredentials());
    stub = v1::PileService::NewStub(channel);
  }

  std::unique_ptr<v1::PileService::Stub> new_stub() const {
    grpc::ChannelArguments args;
    args.SetInt("adom.test.unique", rand());  // its own connection, not a shared subchannel
    return v1::PileService::NewStub(grpc::CreateCustomChannel(
        "127.0.0.1:" + std::to_string(server->port()), grpc::InsecureChannelCredentials(), args));
  }
};

/// Calls `method` with a fresh context (deadline 60 s unless given) and returns the status.
/// wait_for_ready: gRPC 1.51 occasionally fails a first connect when 16 channels open at once
/// ("failed to connect to all addresses"); a real client retries, so the tests do too.
template <class Stub, class Req, class Res, class Method>
grpc::Status rpc(Stub& stub, Method method, const Req& req, Res& res,
                 std::chrono::milliseconds timeout = std::chrono::seconds(60),
                 bool wait_for_ready = true) {
  grpc::ClientContext ctx;
  ctx.set_deadline(std::chrono::system_clock::now() + timeout);
  ctx.set_wait_for_ready(wait_for_ready);
  return (stub.*method)(&ctx, req, &res);
}

// Boxes (two by default) 1 km up a frictionless 30 degree slope: whichever DBA removes, the other
// slides for the whole 20 s rollout (it needs 20 s to reach the ground), far longer than the
// deadline.
inline Scene sliding_pair(int boxes = 2) {
  Scene s;
  const double a = deg(30);
  const Eigen::Vector3d up(-std::sin(a), 0, std::cos(a)), along(std::cos(a), 0, std::sin(a));
  s.walls.push_back(Plane{up, 0.0, 0.0});
  for (int k = 0; k < boxes; ++k) {
    Box b;
    b.id = k + 1;
    b.size = {0.3, 0.3, 0.2};
    b.orientation = about_y(-a);
    b.position = (1000.0 + 0.5 * k) * along + 0.1 * up;
    s.boxes.push_back(b);
  }
  return s;
}

inline v1::SelectObjectRequest select_request(const std::string& session,
                                              const std::string& selector) {
  v1::SelectObjectRequest req;
  req.set_session_id(session);
  req.set_selector(selector);
  return req;
}

/// Server options whose sessions default to mujoco: removals settle in a fraction of a second.
inline server::ServerOptions on_mujoco() {
  server::ServerOptions o;
  o.physics.engine = "mujoco";
  return o;
}

/// A hardware session's request on the example plug-in's camera (one box, id 1, at (0, 0, 0.1))
/// and the replay arm, which has one hand and moves nothing.
inline v1::CreateSessionRequest one_box_replay_request() {
  v1::CreateSessionRequest req;
  req.set_backend(v1::BACKEND_HARDWARE);
  v1::DriverRig* rig = req.mutable_rig()->mutable_driver();
  rig->set_camera("one_box");
  rig->set_arm("replay");
  DimensionTable table;
  table.codes.push_back({1, palette_colour(0), {0.4, 0.3, 0.2}, 2300.0, 0});
  *rig->mutable_table() = io::to_proto(table);
  return req;
}

inline std::string create_session(v1::PileService::Stub& stub, const Scene& scene) {
  v1::CreateSessionRequest req;
  *req.mutable_scene() = io::to_proto(scene);
  v1::CreateSessionResponse res;
  const grpc::Status s = rpc(stub, &v1::PileService::Stub::CreateSession, req, res);
  EXPECT_TRUE(s.ok()) << s.error_message();
  return res.session_id();
}

// Server reflection, spoken with a generic stub and hand-encoded bytes (the reflection stubs are
// not shipped for C++): one ServerReflectionRequest, the raw bytes of the one response.
inline std::string reflect(const std::shared_ptr<grpc::Channel>& channel,
                           const std::string& request) {
  grpc::GenericStub generic(channel);
  grpc::CompletionQueue cq;
  grpc::ClientContext ctx;
  ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(10));
  void* tag = nullptr;
  bool ok = false;
  auto call = generic.PrepareCall(
      &ctx, "/grpc.reflection.v1alpha.ServerReflection/ServerReflectionInfo", &cq);
  call->StartCall(reinterpret_cast<void*>(1));
  std::string bytes;
  if (cq.Next(&tag, &ok) && ok) {
    grpc::Slice slice(request.data(), request.size());
    call->Write(grpc::ByteBuffer(&slice, 1), reinterpret_cast<void*>(2));
    grpc::ByteBuffer reply;
    if (cq.Next(&tag, &ok) && ok) call->Read(&reply, reinterpret_cast<void*>(3));
    std::vector<grpc::Slice> slices;
    if (cq.Next(&tag, &ok) && ok && reply.Dump(&slices).ok())
      for (const auto& sl : slices)
        bytes.append(reinterpret_cast<const char*>(sl.begin()), sl.size());
    call->WritesDone(reinterpret_cast<void*>(4));
    cq.Next(&tag, &ok);
  }
  grpc::Status status;
  call->Finish(&status, reinterpret_cast<void*>(5));
  cq.Next(&tag, &ok);
  cq.Shutdown();
  while (cq.Next(&tag, &ok)) {
  }
  return bytes;
}

// A string field of a hand-encoded message: tag (field << 3 | 2), a one-byte length, the bytes.
inline std::string string_field(int field, const std::string& value) {
  return std::string{static_cast<char>(field << 3 | 2), static_cast<char>(value.size())} + value;
}

}  // namespace adom::testing
