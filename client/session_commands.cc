// SPDX-License-Identifier: Apache-2.0
// The session calls the other subcommands build on (remove, close) and the two that read a
// stream or another service (watch, health).

#include <cstdio>
#include <stdexcept>

#include "adom/io/proto.h"
#include "adom/scene_io.h"
#include "commands.h"
#include "grpc/health/v1/health.grpc.pb.h"

namespace adom::client {

v1::RemoveObjectResponse remove(Connection& c, const Options& o, const std::string& session, int id,
                                const v1::Vec3* approach) {
  v1::RemoveObjectRequest req;
  req.set_session_id(session);
  req.set_object_id(id);
  if (approach) *req.mutable_approach() = *approach;
  req.set_max_du(o.max_du);
  if (o.hold) req.set_hold_object_id(*o.hold);
  req.set_release_held(o.release);
  return c.call<v1::RemoveObjectRequest, v1::RemoveObjectResponse>(
      "RemoveObject", req, &v1::PileService::Stub::RemoveObject);
}

void close_session(Connection& c, const std::string& session) {
  v1::CloseSessionRequest req;
  req.set_session_id(session);
  c.call<v1::CloseSessionRequest, v1::CloseSessionResponse>("CloseSession", req,
                                                            &v1::PileService::Stub::CloseSession);
}

int on_a_session(Connection& c, const Options& o,
                 const std::function<int(const std::string&)>& work) {
  if (!o.session.empty()) return work(o.session);
  const std::string session = create(c, o);
  try {
    const int code = work(session);
    close_session(c, session);
    return code;
  } catch (...) {
    try {
      close_session(c, session);
    } catch (const CallFailed&) {  // the first failure is the one to report
    }
    throw;
  }
}

int watch(Connection& c, const Options& o) {
  grpc::ClientContext ctx;
  if (o.timeout > 0) c.prepare(ctx);
  v1::WatchSessionRequest req;
  req.set_session_id(o.session);
  auto reader = c.stub().WatchSession(&ctx, req);
  v1::WatchSessionResponse event;
  // --record-poses: the next removal, from REMOVING (the pile before it) to SETTLED, on the
  // removal's own clock; written when it settles, and then the watch ends.
  v1::PoseRecording recording;
  double started = -1.0;
  while (reader->Read(&event)) {
    if (!o.poses.empty()) {
      const auto kind = event.kind();
      if (kind == v1::SESSION_EVENT_KIND_REMOVING && started < 0) {
        started = event.sim_time();
        recording.set_removed(event.object_id());
        *recording.mutable_before() = event.scene();
      } else if (started >= 0 &&
                 (kind == v1::SESSION_EVENT_KIND_POSES || kind == v1::SESSION_EVENT_KIND_SETTLED)) {
        v1::PoseFrame* frame = recording.add_frames();
        frame->set_sim_time(event.sim_time() - started);
        *frame->mutable_scene() = event.scene();
      } else if (started >= 0 && kind == v1::SESSION_EVENT_KIND_FAILED) {
        started = -1.0, recording.Clear();  // nothing moved: wait for the next removal
      }
    }
    // One line per event (README): the kind without its prefix, then what it carries.
    std::string kind = v1::SessionEventKind_Name(event.kind());
    kind = kind.substr(std::string("SESSION_EVENT_KIND_").size());
    std::printf("%s sim_time=%.2f object=%d boxes=%d", kind.c_str(), event.sim_time(),
                event.object_id(), event.scene().objects_size());
    if (event.has_result())
      std::printf(" max_du=%.4g sum_du=%.4g rest=%s", event.result().max_du(),
                  event.result().sum_du(), event.result().rest() ? "true" : "false");
    if (!event.error().empty()) std::printf(" error=\"%s\"", event.error().c_str());
    if (!event.reason().empty()) std::printf(" reason=\"%s\"", event.reason().c_str());
    if (event.idle_expiry_seconds() > 0)
      std::printf(" idle_expiry=%.0f", event.idle_expiry_seconds());
    std::printf("\n");
    std::fflush(stdout);
    if (!o.poses.empty() && started >= 0 && event.kind() == v1::SESSION_EVENT_KIND_SETTLED) {
      if (auto w = write_text_file(o.poses, io::to_json(recording)); !w)
        throw std::runtime_error(w.error());
      ctx.TryCancel();
      return 0;
    }
  }
  const grpc::Status s = reader->Finish();
  if (!s.ok() && s.error_code() != grpc::StatusCode::DEADLINE_EXCEEDED)
    throw CallFailed{"WatchSession", s};
  return 0;
}

int health(Connection& c) {
  auto stub = grpc::health::v1::Health::NewStub(c.channel());
  grpc::ClientContext ctx;
  c.prepare(ctx);
  grpc::health::v1::HealthCheckRequest req;
  grpc::health::v1::HealthCheckResponse res;
  const grpc::Status s = stub->Check(&ctx, req, &res);
  if (!s.ok()) throw CallFailed{"Health/Check", s};
  const bool serving = res.status() == grpc::health::v1::HealthCheckResponse::SERVING;
  std::printf("%s\n", serving ? "SERVING" : "NOT_SERVING");
  return serving ? 0 : 1;
}

}  // namespace adom::client
