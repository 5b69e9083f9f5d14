// SPDX-License-Identifier: Apache-2.0
#include "pile_service.h"

#include <spdlog/spdlog.h>

#include <cmath>
#include <thread>

#include "adom/generator.h"
#include "adom/io/gltf.h"
#include "adom/io/png.h"
#include "adom/io/proto.h"
#include "adom/io/rig_files.h"
#include "adom/observation.h"
#include "adom/quote.h"
#include "adom/removal.h"
#include "adom/version.h"
#include "deadline.h"
#include "handler_support.h"
#include "rig_request.h"
#include "session_removal.h"
#include "status.h"

namespace adom::server {
namespace {

using grpc::Status;
using grpc::StatusCode;

}  // namespace

Status read_knowledge(const v1::Knowledge& k, ObserveOptions& options) {
  switch (k.mode()) {
    case v1::KNOWLEDGE_MODE_UNSPECIFIED:
    case v1::KNOWLEDGE_MODE_FULL:
      options.knowledge = Knowledge::kFull;
      break;
    case v1::KNOWLEDGE_MODE_PARTIAL:
      options.knowledge = Knowledge::kPartial;
      break;
    case v1::KNOWLEDGE_MODE_PERCEIVED:
      options.knowledge = Knowledge::kPerceived;
      break;
    default:
      return invalid("unknown knowledge mode " + std::to_string(k.mode()));
  }
  if (k.has_viewpoint()) {
    auto eye = io::point_from_proto(k.viewpoint(), "the viewpoint");
    if (!eye) return invalid(eye.error());
    options.viewpoint = *eye;
  }
  options.hidden_contacts_known = k.hidden_contacts_known();
  if (k.has_depth_noise()) options.depth_noise = k.depth_noise();
  if (k.has_unknown_resolution()) options.unknown.resolution = k.unknown_resolution();
  options.perception.refine_poses = k.refine_poses();
  return Status::OK;
}

namespace {

// The time taken does not depend on where the strings differ (the length is not a secret).
bool equal_in_constant_time(const std::string& a, const std::string& b) {
  if (a.size() != b.size()) return false;
  unsigned char diff = 0;
  for (size_t i = 0; i < a.size(); ++i) diff |= static_cast<unsigned char>(a[i] ^ b[i]);
  return diff == 0;
}

}  // namespace

PileService::PileService(const SelectorRegistry& registry, const RigDrivers& drivers,
                         ServiceLimits limits, PhysicsParams physics, std::string token)
    : registry_(registry),
      drivers_(drivers),
      limits_(limits),
      physics_(physics),
      token_(std::move(token)),
      sessions_(limits.max_sessions, limits.idle_expiry),
      streams_(limits.stall) {}

PileService::~PileService() {
  stop();
  std::unique_lock lock(workers_mutex_);
  workers_idle_.wait(lock, [this] { return workers_ == 0; });
}

void PileService::stop() {
  watches_ending_ = true;
  draining_ = true;
  stopping_ = true;
  sessions_.close_all();
}

void PileService::stop_watches(std::chrono::milliseconds grace) {
  watches_ending_ = true;
  v1::WatchSessionResponse bye;
  bye.set_kind(v1::SESSION_EVENT_KIND_CLOSED);
  bye.set_reason("the server is stopping");
  for (const auto& s : sessions_.list()) s->publish(bye);
  // Each stream finishes once CLOSED is written; one whose client does not read is cancelled by
  // the stall bound, or by the shutdown after the grace.
  const auto end = Clock::now() + grace;
  while (watchers_ > 0 && Clock::now() < end) {
    (void)streams_.cancel_stalled();
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
}

Status PileService::authorize(const grpc::ServerContextBase* ctx) const {
  if (token_.empty()) return Status::OK;
  const auto& md = ctx->client_metadata();
  const auto it = md.find("authorization");
  const std::string given = it == md.end() ? "" : std::string(it->second.data(), it->second.size());
  if (given.empty())
    return {StatusCode::UNAUTHENTICATED,
            "this server needs a token: the metadata 'authorization: Bearer <token>' "
            "(adom-client --token-file)"};
  // Whether a token came is no secret; which bytes of it were wrong stays one.
  if (!equal_in_constant_time(given, "Bearer " + token_))
    return {StatusCode::UNAUTHENTICATED, "the token was refused: it is not this server's"};
  return Status::OK;
}

Status PileService::call(const char* name, grpc::ServerContext* ctx, const std::string& session,
                         const std::function<Status()>& work, bool needs_token) {
  const auto t0 = Clock::now();
  ++calls_running_;
  Status status = admit(ctx, needs_token);
  if (status.ok()) status = guarded(work);
  --calls_running_;
  return finish(name, session, t0, status);
}

Status PileService::guarded(const std::function<Status()>& work) {
  try {
    return work();
  } catch (const std::bad_alloc&) {
    return {StatusCode::RESOURCE_EXHAUSTED,
            "the server ran out of memory for this call; try a smaller one"};
  } catch (const SimulationDiverged& e) {  // the session's physics, not the server
    return {StatusCode::INVALID_ARGUMENT, e.what()};
  } catch (const std::exception& e) {
    return {StatusCode::INTERNAL, std::string("internal error: ") + e.what()};
  }
}

Status PileService::admit(const grpc::ServerContextBase* ctx, bool needs_token,
                          bool shutting_down) const {
  if (draining_ || shutting_down)
    return {StatusCode::UNAVAILABLE, "the server is shutting down; retry on another instance"};
  return needs_token ? authorize(ctx) : Status::OK;
}

Status PileService::finish(const char* name, const std::string& session, Clock::time_point t0,
                           const Status& given) {
  const Status status =
      given.ok() ? given : Status(given.error_code(), contained(given.error_message()));
  const double ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  const auto level = status.ok() ? spdlog::level::info : spdlog::level::warn;
  spdlog::log(level, "rpc={} session={} ms={:.2f} status={}{}{}", name,
              session.empty() ? "-" : quoted(session), ms, static_cast<int>(status.error_code()),
              status.ok() ? "" : " error=", status.error_message());
  return status;
}

Status PileService::with_session(std::optional<Clock::time_point> deadline, const std::string& id,
                                 std::shared_ptr<Session>& session,
                                 std::unique_lock<std::timed_mutex>& lock) {
  if (Status s = sessions_.find(id, session); !s.ok()) return s;
  lock = std::unique_lock(session->busy, std::defer_lock);
  ++waiting_for_session_;
  const bool locked = deadline ? lock.try_lock_until(*deadline) : (lock.lock(), true);
  --waiting_for_session_;
  if (!locked)
    return {StatusCode::DEADLINE_EXCEEDED,
            "session " + quoted(id) + " stayed busy with another call past the deadline"};
  if (session->closed) return {StatusCode::NOT_FOUND, "session " + quoted(id) + " was closed"};
  return Status::OK;
}

Status PileService::observe_session(grpc::ServerContext* ctx, const std::string& id,
                                    const v1::Knowledge& knowledge,
                                    std::shared_ptr<Session>& session,
                                    std::unique_lock<std::timed_mutex>& lock, Observation& out) {
  ObserveOptions options;
  if (Status s = read_knowledge(knowledge, options); !s.ok()) return s;
  if (Status s = with_session(deadline_of(ctx), id, session, lock); !s.ok()) return s;
  if (session->backend == v1::BACKEND_HARDWARE &&
      knowledge.mode() == v1::KNOWLEDGE_MODE_UNSPECIFIED)
    options.knowledge = Knowledge::kPerceived;
  options.unknown.stop = stop_condition(call_end(ctx), session.get());
  auto obs = session->pile->observe(options);
  if (!obs && options.unknown.stop.should_stop())
    return stopped_status(options.unknown.stop, "the observation", stopping_, session.get());
  if (!obs) return status_of(obs.failure());
  out = std::move(obs).value();
  return Status::OK;
}

StopCondition PileService::stop_condition(const CallEnd& end, const Session* session) const {
  return StopCondition(end.deadline, [left = end.client_left, this, session] {
    return stopping_ || left() || (session && session->closed);
  });
}

Status PileService::Observe(grpc::ServerContext* ctx, const v1::ObserveRequest* req,
                            v1::ObserveResponse* res) {
  return call("Observe", ctx, req->session_id(), [&]() -> Status {
    std::shared_ptr<Session> session;
    std::unique_lock<std::timed_mutex> lock;
    Observation observation;
    if (Status s =
            observe_session(ctx, req->session_id(), req->knowledge(), session, lock, observation);
        !s.ok())
      return s;
    res->set_mode(io::to_proto(observation.knowledge));
    *res->mutable_viewpoint() = io::to_proto(observation.viewpoint);
    for (const Eigen::Vector3d& v : observation.more_viewpoints)
      *res->add_more_viewpoints() = io::to_proto(v);
    for (const ObservedBox& b : observation.boxes) {
      v1::ObservedObject* o = res->add_objects();
      *o->mutable_box() = io::to_proto(b.box);
      o->set_visible_vertices(b.visible_vertices);
      for (const Contact& c : b.contacts) *o->add_contacts() = io::to_proto(c);
      if (observation.unknown) *o->mutable_evidence() = io::evidence_of(b);
    }
    if (observation.unknown)
      *res->mutable_unknown() = io::to_proto(*observation.unknown, req->unknown_cells());
    if (const auto truth = session->pile->truth())
      for (const Box& b : truth->boxes)
        if (!observation.find(b.id)) res->add_hidden(b.id);
    if (req->frames()) {
      const Frame* frame = session->pile->frame();
      if (!frame)
        return {StatusCode::FAILED_PRECONDITION, "a simulated session has no camera frames"};
      auto colour = io::encode_png(io::Image<uint8_t>{frame->width, frame->height, 3, frame->rgb});
      auto depth = io::encode_png(
          io::Image<uint16_t>{frame->width, frame->height, 1, io::depth_to_tum(frame->depth)});
      if (!colour || !depth) return {StatusCode::INTERNAL, "the frame could not be encoded"};
      res->set_colour_png(std::move(colour).value());
      res->set_depth_png(std::move(depth).value());
      if (const auto camera = session->pile->camera())
        *res->mutable_camera() = io::to_proto(*camera, io::kTumDepthScale);
    }
    return Status::OK;
  });
}

Status PileService::SelectObject(grpc::ServerContext* ctx, const v1::SelectObjectRequest* req,
                                 v1::SelectObjectResponse* res) {
  return call("SelectObject", ctx, req->session_id(), [&]() -> Status {
    if (req->selector().empty())
      return invalid("selector is required (this server has: " + registry_.names() + ")");
    if (!registry_.find(req->selector()))
      return {StatusCode::NOT_FOUND, "no selector named " + quoted(req->selector()) +
                                         " (this server has: " + registry_.names() + ")"};
    ParamValues values(req->params().begin(), req->params().end());
    if (auto checked = registry_.create(req->selector(), values); !checked)
      return invalid(checked.error());
    std::shared_ptr<Session> session;
    std::unique_lock<std::timed_mutex> lock;
    Observation observation;
    if (Status s =
            observe_session(ctx, req->session_id(), req->knowledge(), session, lock, observation);
        !s.ok())
      return s;
    auto selector = registry_.create(req->selector(), values, {session->pile->physics()});
    if (!selector) return invalid(selector.error());
    const StopCondition stop = stop_condition(call_end(ctx), session.get());
    const Selection selection = (*selector)->rank(observation, stop);
    if (selection.stopped) return stopped_status(stop, "the selection", stopping_, session.get());
    session->touch();  // a long selection is use, not idleness
    *res->mutable_result() = io::to_proto(req->selector(), observation, selection);
    return Status::OK;
  });
}

Status PileService::RemoveObject(grpc::ServerContext* ctx, const v1::RemoveObjectRequest* req,
                                 v1::RemoveObjectResponse* res) {
  return call("RemoveObject", ctx, req->session_id(), [&]() -> Status {
    const double threshold = req->has_max_du() ? req->max_du() : 1.0;
    if (!std::isfinite(threshold) || threshold < 0)
      return invalid("max_du must be a finite number of J >= 0");
    std::shared_ptr<Session> session;
    std::unique_lock<std::timed_mutex> lock;
    if (Status s = with_session(deadline_of(ctx), req->session_id(), session, lock); !s.ok())
      return s;
    const int id = req->object_id();
    if (id == 0) return invalid("object_id is required (a box id > 0)");
    if (req->has_hold_object_id() && req->hold_object_id() <= 0)
      return invalid(bad_held_id(req->hold_object_id()));
    if (req->release_held() && !req->has_hold_object_id())
      return invalid("release_held needs hold_object_id: there is no held box to let go");
    const Hold hold{req->has_hold_object_id() ? req->hold_object_id() : 0, req->release_held()};
    Eigen::Vector3d approach = Eigen::Vector3d::UnitZ();
    if (req->has_approach()) {
      const v1::Vec3& a = req->approach();
      approach = {a.x(), a.y(), a.z()};
      if (!approach.allFinite() || approach.norm() < 1e-9)
        return invalid("approach must be a finite, non-zero direction");
    }

    const StopCondition stop = stop_condition(call_end(ctx), session.get());
    const auto failure = [&](const Error& e) {
      return (stop.should_stop() ? stopped_status(stop, "the removal", stopping_, session.get())
                                 : status_of(e))
          .error_message();
    };
    auto done = remove_from_session(*session, id, hold, approach.normalized(), stop, failure);
    if (!done)
      return stop.should_stop() ? stopped_status(stop, "the removal", stopping_, session.get())
                                : status_of(done.failure());
    const SessionRemoval& removal = *done;
    if (removal.removal.truth) {
      *res->mutable_result() = removal.result;
      res->set_within_threshold(removal.removal.truth->disturbance.max_dU <= threshold);
    }
    if (removal.removal.observed) {
      *res->mutable_observed() = removal.observed;
      if (!removal.removal.truth)
        res->set_within_threshold(removal.removal.observed->max_dU <= threshold);
    }
    *res->mutable_scene() = io::to_proto(removal.shown);
    return Status::OK;
  });
}

grpc::ServerWriteReactor<v1::WatchSessionResponse>* PileService::WatchSession(
    grpc::CallbackServerContext* ctx, const v1::WatchSessionRequest* req) {
  const auto t0 = Clock::now();
  const std::string id = req->session_id();
  // One log line per stream, when it ends, like every other call's.
  auto stream = WatchStream::open(ctx, &streams_, droppable_event,
                                  [this, t0, id](const Status& status, bool) {
                                    --watchers_;
                                    (void)finish("WatchSession", id, t0, status);
                                  });
  const auto refuse = [&stream](const Status& s) {
    stream->end(s);
    return stream.get();
  };
  if (++watchers_ > limits_.max_watchers)
    return refuse({StatusCode::RESOURCE_EXHAUSTED, "the server holds its maximum of " +
                                                       std::to_string(limits_.max_watchers) +
                                                       " watch streams"});
  // A stream that starts after the watches were ended would miss their CLOSED.
  if (Status s = admit(ctx, /*needs_token=*/true, watches_ending_); !s.ok()) return refuse(s);
  std::shared_ptr<Session> session;
  if (Status s = sessions_.find(id, session); !s.ok()) return refuse(s);
  session->watch(stream, [&session] {
    v1::WatchSessionResponse event;
    event.set_kind(session->closed ? v1::SESSION_EVENT_KIND_CLOSED
                                   : v1::SESSION_EVENT_KIND_WATCHING);
    if (!session->closed && session->idle_expiry > 0)
      event.set_idle_expiry_seconds(static_cast<double>(session->idle_expiry.load()));
    std::lock_guard lock(session->scene_mutex);
    *event.mutable_scene() = io::to_proto(session->scene);
    return event;
  });
  return stream.get();
}

Status PileService::ListSelectors(grpc::ServerContext* ctx, const v1::ListSelectorsRequest*,
                                  v1::ListSelectorsResponse* res) {
  return call("ListSelectors", ctx, "", [&]() -> Status {
    *res->mutable_selectors() = io::to_proto(registry_.list()).selectors();
    return Status::OK;
  });
}

Status PileService::GetScene(grpc::ServerContext* ctx, const v1::GetSceneRequest* req,
                             v1::GetSceneResponse* res) {
  return call("GetScene", ctx, req->session_id(), [&]() -> Status {
    std::shared_ptr<Session> session;
    if (Status s = sessions_.find(req->session_id(), session); !s.ok()) return s;
    std::lock_guard lock(session->scene_mutex);
    *res->mutable_scene() = io::to_proto(session->scene);
    for (int id : session->removed) res->add_removed(id);
    res->set_unchangeable(session->unchangeable);
    if (req->gltf()) {
      auto glb = io::scene_to_gltf(session->scene);
      if (!glb) return status_of(glb.failure());
      res->set_glb(std::move(*glb));
    }
    return Status::OK;
  });
}

Status PileService::CloseSession(grpc::ServerContext* ctx, const v1::CloseSessionRequest* req,
                                 v1::CloseSessionResponse*) {
  return call("CloseSession", ctx, req->session_id(),
              [&] { return sessions_.close(req->session_id()); });
}

Status PileService::ListSessions(grpc::ServerContext* ctx, const v1::ListSessionsRequest*,
                                 v1::ListSessionsResponse* res) {
  return call("ListSessions", ctx, "", [&]() -> Status {
    for (const auto& s : sessions_.list()) {
      v1::SessionInfo* info = res->add_sessions();
      info->set_session_id(s->id);
      info->set_backend(s->backend);
      info->set_engine(s->engine);
      info->set_generating(s->generating);
      info->set_idle_seconds(s->idle_seconds());
      std::lock_guard lock(s->scene_mutex);
      info->set_objects(static_cast<int>(s->scene.boxes.size()));
      for (int id : s->removed) info->add_removed(id);
    }
    return Status::OK;
  });
}

Status PileService::GetServerInfo(grpc::ServerContext* ctx, const v1::GetServerInfoRequest*,
                                  v1::GetServerInfoResponse* res) {
  return call(
      "GetServerInfo", ctx, "",
      [&]() -> Status {
        res->set_version(version_line());
        for (const auto& e : engine_registry().list()) res->add_engines(e.name);
        res->set_default_engine(physics_.engine);
        for (const auto& s : registry_.list()) res->add_selectors(s.name);
        for (const auto& c : drivers_.cameras.list()) res->add_camera_drivers(c.name);
        for (const auto& a : drivers_.arms.list()) res->add_arm_drivers(a.name);
        res->set_recordings(!limits_.rig.recordings_dir.empty());
        res->set_frame_bytes_per_session(limits_.rig.frame_bytes);
        res->set_max_watchers(limits_.max_watchers);
        *res->mutable_limits() = io::limits_to_proto(limits_.max_boxes);
        res->set_calls_running(calls_running_ - 1);  // not this one
        res->set_calls_waiting_for_session(waiting_for_session_);
        res->set_sessions(static_cast<int>(sessions_.list().size()));
        res->set_watch_streams(watchers_);
        return Status::OK;
      },
      /*needs_token=*/false);
}

}  // namespace adom::server
