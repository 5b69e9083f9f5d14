// SPDX-License-Identifier: Apache-2.0
#include "pile_service.h"

#include <spdlog/spdlog.h>

#include <cmath>

#include "adom/generator.h"
#include "adom/io/proto.h"
#include "adom/observation.h"
#include "adom/quote.h"
#include "adom/removal.h"
#include "deadline.h"

namespace adom::server {
namespace {

using grpc::Status;
using grpc::StatusCode;

Status invalid(const std::string& message) { return {StatusCode::INVALID_ARGUMENT, message}; }

// The client's deadline on the steady clock, or none.
std::optional<Clock::time_point> deadline_of(const grpc::ServerContext* ctx) {
  return deadline_from(ctx->raw_deadline());
}

Status stopped_status(const StopCondition& stop, const char* what) {
  if (stop.past_deadline())
    return {StatusCode::DEADLINE_EXCEEDED, std::string(what) + " passed the call's deadline"};
  return {StatusCode::CANCELLED, std::string(what) + " was cancelled"};
}

Status read_knowledge(const v1::Knowledge& k, ObserveOptions& options) {
  switch (k.mode()) {
    case v1::KNOWLEDGE_MODE_UNSPECIFIED:
    case v1::KNOWLEDGE_MODE_FULL:
      options.knowledge = Knowledge::kFull;
      break;
    case v1::KNOWLEDGE_MODE_PARTIAL:
      options.knowledge = Knowledge::kPartial;
      break;
    default:
      return invalid("unknown knowledge mode " + std::to_string(k.mode()));
  }
  if (k.has_viewpoint()) {
    const v1::Vec3& v = k.viewpoint();
    if (!v.has_x() || !v.has_y() || !v.has_z()) return invalid("the viewpoint needs x, y and z");
    options.viewpoint = Eigen::Vector3d(v.x(), v.y(), v.z());
  }
  options.hidden_contacts_known = k.hidden_contacts_known();
  return Status::OK;
}

v1::KnowledgeMode mode_of(Knowledge k) {
  return k == Knowledge::kPartial ? v1::KNOWLEDGE_MODE_PARTIAL : v1::KNOWLEDGE_MODE_FULL;
}

// The time taken does not depend on where the strings differ (the length is not a secret).
bool equal_in_constant_time(const std::string& a, const std::string& b) {
  if (a.size() != b.size()) return false;
  unsigned char diff = 0;
  for (size_t i = 0; i < a.size(); ++i) diff |= static_cast<unsigned char>(a[i] ^ b[i]);
  return diff == 0;
}

}  // namespace

PileService::PileService(const SelectorRegistry& registry, ServiceLimits limits,
                         PhysicsParams physics, std::string token)
    : registry_(registry),
      limits_(limits),
      physics_(physics),
      token_(std::move(token)),
      sessions_(limits.max_sessions, limits.idle_expiry) {}

void PileService::stop() {
  watches_ending_ = true;
  stopping_ = true;
  sessions_.close_all();
}

Status PileService::authorize(const grpc::ServerContext* ctx) const {
  if (token_.empty()) return Status::OK;
  const auto& md = ctx->client_metadata();
  const auto it = md.find("authorization");
  const std::string given = it == md.end() ? "" : std::string(it->second.data(), it->second.size());
  if (!equal_in_constant_time(given, "Bearer " + token_))
    return {StatusCode::UNAUTHENTICATED,
            "this server needs the metadata 'authorization: Bearer <token>'"};
  return Status::OK;
}

template <class Work>
Status PileService::call(const char* name, grpc::ServerContext* ctx, const std::string& session,
                         Work&& work) {
  const auto t0 = Clock::now();
  Status status = authorize(ctx);
  if (status.ok()) {
    try {
      status = work();
    } catch (const std::exception& e) {
      status = Status(StatusCode::INTERNAL, std::string("internal error: ") + e.what());
    }
  }
  const double ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  const auto level = status.ok() ? spdlog::level::info : spdlog::level::warn;
  spdlog::log(level, "rpc={} session={} ms={:.2f} status={}{}{}", name,
              session.empty() ? "-" : quoted(session), ms, static_cast<int>(status.error_code()),
              status.ok() ? "" : " error=", status.error_message());
  return status;
}

Status PileService::with_session(grpc::ServerContext* ctx, const std::string& id,
                                 std::shared_ptr<Session>& session,
                                 std::unique_lock<std::timed_mutex>& lock) {
  if (Status s = sessions_.find(id, session); !s.ok()) return s;
  lock = std::unique_lock(session->busy, std::defer_lock);
  const auto deadline = deadline_of(ctx);
  if (deadline ? !lock.try_lock_until(*deadline) : (lock.lock(), false))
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
  if (Status s = with_session(ctx, id, session, lock); !s.ok()) return s;
  auto obs = observe(session->scene, options);
  if (!obs) return invalid(obs.error());
  out = std::move(obs).value();
  return Status::OK;
}

StopCondition PileService::stop_condition(grpc::ServerContext* ctx) const {
  return StopCondition(deadline_of(ctx), [ctx, this] { return stopping_ || ctx->IsCancelled(); });
}

Status PileService::CreateSession(grpc::ServerContext* ctx, const v1::CreateSessionRequest* req,
                                  v1::CreateSessionResponse* res) {
  return call("CreateSession", ctx, "", [&]() -> Status {
    if (req->backend() == v1::BACKEND_HARDWARE)
      return {StatusCode::UNIMPLEMENTED, "the HARDWARE backend is not available in this server"};
    if (req->backend() != v1::BACKEND_UNSPECIFIED && req->backend() != v1::BACKEND_SIMULATED)
      return invalid("unknown backend " + std::to_string(req->backend()));
    PhysicsParams physics = physics_;
    if (req->has_physics()) {
      if (!req->physics().engine().empty()) physics.engine = req->physics().engine();
      for (const auto& [key, value] : req->physics().params())
        if (auto set = set_physics_param(physics, key, value); !set)
          return invalid("physics: " + set.error());
      if (auto e = physics.invalid_reason(); !e.empty()) return invalid("physics: " + e);
    }
    Scene scene;
    if (req->has_scene()) {
      if (req->scene().objects_size() > limits_.max_boxes)
        return {StatusCode::RESOURCE_EXHAUSTED,
                "the scene has " + std::to_string(req->scene().objects_size()) +
                    " boxes; this server takes at most " + std::to_string(limits_.max_boxes)};
      auto parsed = io::validated_scene(req->scene());
      if (!parsed) return invalid("scene: " + parsed.error());
      scene = std::move(parsed).value();
    } else if (req->has_generator()) {
      PileSpec spec;
      spec.seed = req->generator().seed();
      spec.objects = req->generator().objects();
      if (spec.objects > limits_.max_boxes)
        return {StatusCode::RESOURCE_EXHAUSTED,
                "this server generates at most " + std::to_string(limits_.max_boxes) + " boxes"};
      if (auto e = spec.invalid_reason(); !e.empty()) return invalid("generator: " + e);
      auto made = generate_pile(spec, physics);
      if (!made) return invalid("generator: " + made.error());
      scene = std::move(made->pile);
    } else {
      return invalid("give either a generator spec or a scene");
    }
    std::shared_ptr<Session> session;
    if (Status s = sessions_.add(scene, v1::BACKEND_SIMULATED, physics, session); !s.ok()) return s;
    res->set_session_id(session->id);
    *res->mutable_scene() = io::to_proto(scene);
    return Status::OK;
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
    res->set_mode(mode_of(observation.knowledge));
    *res->mutable_viewpoint() = io::to_proto(observation.viewpoint);
    for (const ObservedBox& b : observation.boxes) {
      v1::ObservedObject* o = res->add_objects();
      *o->mutable_box() = io::to_proto(b.box);
      o->set_visible_vertices(b.visible_vertices);
      for (const Contact& c : b.contacts) *o->add_contacts() = io::to_proto(c);
    }
    for (const Box& b : session->scene.boxes)
      if (!observation.find(b.id)) res->add_hidden(b.id);
    return Status::OK;
  });
}

Status PileService::SelectObject(grpc::ServerContext* ctx, const v1::SelectObjectRequest* req,
                                 v1::SelectObjectResponse* res) {
  return call("SelectObject", ctx, req->session_id(), [&]() -> Status {
    if (!registry_.find(req->selector()))
      return {StatusCode::NOT_FOUND, "no selector named " + quoted(req->selector())};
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
    auto selector = registry_.create(req->selector(), values, {session->physics});
    if (!selector) return invalid(selector.error());
    const StopCondition stop = stop_condition(ctx);
    const Selection selection = (*selector)->rank(observation, stop);
    if (selection.stopped) return stopped_status(stop, "the selection");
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
    if (Status s = with_session(ctx, req->session_id(), session, lock); !s.ok()) return s;
    const int id = req->object_id();
    if (std::find(session->removed.begin(), session->removed.end(), id) != session->removed.end())
      return {StatusCode::FAILED_PRECONDITION,
              "box " + std::to_string(id) + " was already removed"};
    if (!session->scene.find(id))
      return {StatusCode::NOT_FOUND, "the pile has no box " + std::to_string(id)};

    v1::WatchSessionResponse event;
    event.set_kind(v1::SESSION_EVENT_KIND_REMOVING);
    event.set_object_id(id);
    session->publish(event);
    const StopCondition stop = stop_condition(ctx);
    bool stopped = false;
    int checks = 0;
    const auto removal =
        remove_box(session->scene, id, session->physics, [&](const Simulation& sim) {
          if (++checks % 5 == 0 && session->watched()) {  // every 50 ms of simulated time
            v1::WatchSessionResponse poses;
            poses.set_kind(v1::SESSION_EVENT_KIND_POSES);
            poses.set_object_id(id);
            poses.set_sim_time(sim.time());
            *poses.mutable_scene() = io::to_proto(sim.scene());
            session->publish(poses);
          }
          return !(stopped = stop.should_stop());
        });
    if (!removal) return {StatusCode::INTERNAL, removal.error()};
    if (stopped) return stopped_status(stop, "the removal");
    {
      std::lock_guard scene_lock(session->scene_mutex);
      session->scene = removal->after;
      session->removed.push_back(id);
    }
    *res->mutable_result() = io::to_proto(*removal);
    res->set_within_threshold(removal->disturbance.max_dU <= threshold);
    *res->mutable_scene() = io::to_proto(removal->after);
    event.set_kind(v1::SESSION_EVENT_KIND_SETTLED);
    event.set_sim_time(removal->settle_time);
    *event.mutable_scene() = res->scene();
    *event.mutable_result() = res->result();
    session->publish(event);
    session->touch();
    return Status::OK;
  });
}

Status PileService::WatchSession(grpc::ServerContext* ctx, const v1::WatchSessionRequest* req,
                                 grpc::ServerWriter<v1::WatchSessionResponse>* writer) {
  return call("WatchSession", ctx, req->session_id(), [&]() -> Status {
    std::shared_ptr<Session> session;
    if (Status s = sessions_.find(req->session_id(), session); !s.ok()) return s;
    const auto queue = session->watch();
    v1::WatchSessionResponse event;
    event.set_kind(v1::SESSION_EVENT_KIND_WATCHING);
    {
      std::lock_guard lock(session->scene_mutex);
      *event.mutable_scene() = io::to_proto(session->scene);
    }
    if (!writer->Write(event)) return Status::OK;
    while (!ctx->IsCancelled()) {
      if (!queue->pop(event, std::chrono::milliseconds(100))) {
        if (session->closed || watches_ending_) break;
        continue;
      }
      if (!writer->Write(event) || event.kind() == v1::SESSION_EVENT_KIND_CLOSED) return Status::OK;
    }
    if (session->closed || watches_ending_) {
      event.Clear();
      event.set_kind(v1::SESSION_EVENT_KIND_CLOSED);
      writer->Write(event);
    }
    return Status::OK;
  });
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
      info->set_engine(s->physics.engine);
      info->set_idle_seconds(s->idle_seconds());
      std::lock_guard lock(s->scene_mutex);
      info->set_objects(static_cast<int>(s->scene.boxes.size()));
      for (int id : s->removed) info->add_removed(id);
    }
    return Status::OK;
  });
}

}  // namespace adom::server
