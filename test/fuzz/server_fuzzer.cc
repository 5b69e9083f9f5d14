// SPDX-License-Identifier: Apache-2.0
// libFuzzer target for the server's work: the first byte picks an RPC, the rest are its request
// bytes, sent over loopback to an in-process adom-server whose sessions simulate small piles
// (MuJoCo, short settles; one operation draws any engine's parameters from the edges of their
// ranges). Observe, SelectObject and GetScene run on a standing session unless
// the request names another; RemoveObject runs on a fresh copy of it, so every removal has a pile
// to work on. Every call has a deadline; a crash, a hang, INTERNAL or UNKNOWN is a bug.
// Built and run by scripts/fuzz beside scene_fuzzer.cc.

#include <grpcpp/grpcpp.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <thread>
#include <vector>

#include "adom/io/proto.h"
#include "adom/physics.h"
#include "adom/v1/pile_service.grpc.pb.h"
#include "server.h"

namespace {

namespace v1 = adom::v1;
using Stub = v1::PileService::Stub;

// Three boxes at rest: a carrier, the box it carries, and a lone one.
v1::Scene standing_pile() {
  auto box = [](int id, double x, double bottom, double side) {
    adom::Box b;
    b.id = id;
    b.size = Eigen::Vector3d::Constant(side);
    b.position = {x, 0.0, bottom + 0.5 * side};
    return b;
  };
  adom::Scene s;
  s.boxes = {box(1, 0.0, 0.0, 0.4), box(2, 0.0, 0.4, 0.2), box(3, 1.0, 0.0, 0.3)};
  return adom::io::to_proto(s);
}

struct World {
  std::unique_ptr<adom::server::Server> server;
  std::unique_ptr<Stub> stub;
};

World& world() {
  static World* w = [] {
    auto* made = new World;  // lives as long as the process, like the server it holds
    spdlog::set_level(spdlog::level::off);
    adom::server::ServerOptions o;
    o.listen = "127.0.0.1:0";
    o.limits.max_sessions = 8;
    o.limits.max_boxes = 12;
    o.physics.engine = "mujoco";
    o.physics.rest.max_time = 1.0;
    o.physics.rest.certify_time = 0.2;
    auto started = adom::server::Server::start(o);
    if (!started) std::abort();
    made->server = std::move(started).value();
    made->stub = v1::PileService::NewStub(grpc::CreateChannel(
        "127.0.0.1:" + std::to_string(made->server->port()), grpc::InsecureChannelCredentials()));
    // libFuzzer ends with exit(), which destroys the registries and the rest of the process's
    // statics: a call still running on a server thread (a CreateSession certifying its scene)
    // would read them freed. Registered after those statics exist, this runs before they go.
    std::atexit([] { world().server->shutdown(std::chrono::milliseconds(0)); });
    return made;
  }();
  return *w;
}

// Calls with a 3 s deadline; INTERNAL or UNKNOWN means the server failed where it should have
// answered with a reason.
template <class Req, class Res>
grpc::Status call(grpc::Status (Stub::*method)(grpc::ClientContext*, const Req&, Res*),
                  const Req& req, Res& res) {
  grpc::ClientContext ctx;
  ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(3));
  const grpc::Status s = (world().stub.get()->*method)(&ctx, req, &res);
  if (s.error_code() == grpc::StatusCode::INTERNAL || s.error_code() == grpc::StatusCode::UNKNOWN)
    __builtin_trap();
  return s;
}

std::string new_session(v1::CreateSessionRequest req) {
  req.mutable_physics()->clear_engine();  // the server's: MuJoCo, short settles
  auto& params = *req.mutable_physics()->mutable_params();
  params.erase("max_time");
  params.erase("certify_time");
  v1::CreateSessionResponse res;
  return call(&Stub::CreateSession, req, res).ok() ? res.session_id() : std::string();
}

void close(const std::string& id) {
  v1::CloseSessionRequest req;
  req.set_session_id(id);
  v1::CloseSessionResponse res;
  (void)call(&Stub::CloseSession, req, res);
}

// Physics drawn from the edges of every declared range (the bounds, one ulp inside, zero, the
// smallest denormal, 1e-300, the default), one byte per parameter: the class of input that once
// wedged a core (a fixed step of 1e-300 s) is searched for, not only found by hand.
v1::Physics edge_physics(const uint8_t* bytes, int n) {
  v1::Physics spec;
  const auto& engines = adom::engine_registry().list();
  int at = 0;
  auto next = [&] { return at < n ? bytes[at++] : uint8_t{0}; };
  const adom::PhysicsEngine& engine = engines[next() % engines.size()];
  spec.set_engine(engine.name);
  std::vector<adom::ParamSpec> params = adom::rest_criteria_params();
  params.insert(params.end(), engine.params.begin(), engine.params.end());
  for (const adom::ParamSpec& p : params) {
    const double edges[] = {p.min,
                            p.max,
                            std::nextafter(p.min, p.max),
                            std::nextafter(p.max, p.min),
                            0.0,
                            4.9e-324,
                            1e-300,
                            p.default_value};
    const uint8_t pick = next();
    if (pick % 9 == 8) continue;  // left at the server's value
    (*spec.mutable_params())[p.name] = edges[pick % 9];
  }
  return spec;
}

// A request naming no session works on `fallback`.
template <class Req>
void aim(Req& req, const std::string& fallback) {
  if (req.session_id().empty()) req.set_session_id(fallback);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const int op = data[0] % 9;
  const uint8_t* bytes = data + 1;
  const int n = static_cast<int>(size - 1);
  v1::CreateSessionRequest standing;
  *standing.mutable_scene() = standing_pile();
  static const std::string pile = new_session(standing);
  switch (op) {
    case 0: {  // a session from any request; closed again so sessions do not pile up
      v1::CreateSessionRequest req;
      if (!req.ParseFromArray(bytes, n)) return 0;
      if (const std::string id = new_session(req); !id.empty()) close(id);
      return 0;
    }
    case 1: {
      v1::ObserveRequest req;
      if (!req.ParseFromArray(bytes, n)) return 0;
      aim(req, pile);
      v1::ObserveResponse res;
      (void)call(&Stub::Observe, req, res);
      return 0;
    }
    case 2: {
      v1::SelectObjectRequest req;
      if (!req.ParseFromArray(bytes, n)) return 0;
      aim(req, pile);
      v1::SelectObjectResponse res;
      (void)call(&Stub::SelectObject, req, res);
      return 0;
    }
    case 3: {  // on a fresh copy of the standing pile
      v1::RemoveObjectRequest req;
      if (!req.ParseFromArray(bytes, n)) return 0;
      const std::string copy = new_session(standing);
      if (copy.empty()) return 0;
      req.set_session_id(copy);
      v1::RemoveObjectResponse res;
      (void)call(&Stub::RemoveObject, req, res);
      close(copy);
      return 0;
    }
    case 4: {
      v1::GetSceneRequest req;
      if (!req.ParseFromArray(bytes, n)) return 0;
      aim(req, pile);
      v1::GetSceneResponse res;
      (void)call(&Stub::GetScene, req, res);
      return 0;
    }
    case 5: {  // closing any session but the standing one
      v1::CloseSessionRequest req;
      if (!req.ParseFromArray(bytes, n) || req.session_id() == pile) return 0;
      v1::CloseSessionResponse res;
      (void)call(&Stub::CloseSession, req, res);
      return 0;
    }
    case 6: {  // a removal under physics from the edges of the declared ranges
      v1::CreateSessionRequest req;
      *req.mutable_scene() = standing_pile();
      *req.mutable_physics() = edge_physics(bytes, n);
      v1::CreateSessionResponse created;
      if (!call(&Stub::CreateSession, req, created).ok()) return 0;
      v1::RemoveObjectRequest rem;
      rem.set_session_id(created.session_id());
      rem.set_object_id(2);
      v1::RemoveObjectResponse removed;
      const auto t0 = std::chrono::steady_clock::now();
      (void)call(&Stub::RemoveObject, rem, removed);
      // The deadline is 3 s: past it and half a second more, the work did not stop.
      if (std::chrono::steady_clock::now() - t0 > std::chrono::milliseconds(3500)) __builtin_trap();
      close(created.session_id());
      return 0;
    }
    case 7: {  // a stream opened, read a little and abandoned: nothing may stay behind
      if (n < 1) return 0;
      const int reads = bytes[0] % 4;
      grpc::ClientContext ctx;
      ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(3));
      if (bytes[0] & 4) {
        v1::WatchSessionRequest req;
        if (!req.ParseFromArray(bytes + 1, n - 1)) return 0;
        aim(req, pile);
        auto reader = world().stub->WatchSession(&ctx, req);
        v1::WatchSessionResponse event;
        for (int k = 0; k < reads && reader->Read(&event);) ++k;
        ctx.TryCancel();
        (void)reader->Finish();
      } else {
        v1::CreateSessionRequest req;
        if (!req.ParseFromArray(bytes + 1, n - 1)) return 0;
        req.mutable_physics()->clear_engine();
        auto reader = world().stub->CreateSessionWatched(&ctx, req);
        v1::CreateSessionProgress progress;
        for (int k = 0; k < reads && reader->Read(&progress);) ++k;
        ctx.TryCancel();
        (void)reader->Finish();
      }
      // The abandoned creation's session (made or reserved) is closed within the server's checks.
      const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(2);
      for (;;) {
        v1::ListSessionsResponse sessions;
        (void)call(&Stub::ListSessions, v1::ListSessionsRequest{}, sessions);
        if (sessions.sessions_size() <= 1) return 0;
        if (std::chrono::steady_clock::now() > end) __builtin_trap();
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
      }
    }
    default: {
      v1::ListSessionsResponse sessions;
      (void)call(&Stub::ListSessions, v1::ListSessionsRequest{}, sessions);
      v1::GetServerInfoResponse info;
      (void)call(&Stub::GetServerInfo, v1::GetServerInfoRequest{}, info);
      return 0;
    }
  }
}
