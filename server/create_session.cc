// SPDX-License-Identifier: Apache-2.0
// CreateSession: a pile from a scene, a generator (in a session reserved while it is generated,
// so that it can be watched) or a rig, and the session that holds it.

#include <spdlog/spdlog.h>

#include <thread>

#include "adom/generator.h"
#include "adom/input_check.h"
#include "adom/io/proto.h"
#include "handler_support.h"
#include "pile_service.h"
#include "rig_request.h"
#include "status.h"

namespace adom::server {

using grpc::Status;
using grpc::StatusCode;

Status PileService::read_physics(const v1::CreateSessionRequest& req,
                                 PhysicsParams& physics) const {
  physics = physics_;
  if (!req.has_physics()) return Status::OK;
  if (!req.physics().engine().empty()) physics.engine = req.physics().engine();
  for (const auto& [key, value] : req.physics().params())
    if (auto set = set_physics_param(physics, key, value); !set)
      return invalid("physics: " + set.error());
  if (auto e = physics.invalid_reason(); !e.empty()) return invalid("physics: " + e);
  return Status::OK;
}

Status PileService::read_generator(const v1::GeneratorSpec& g, PileSpec& spec,
                                   CertifyPolicy& certify) const {
  certify.other_engines =
      certify_engines_named({g.certify_engines().begin(), g.certify_engines().end()});
  certify.drop_engine = g.drop_engine();
  certify.other_creep = g.has_certify_creep() ? g.certify_creep() : kDefaultCertifyCreep;
  if (auto e = certify.invalid_reason(); !e.empty()) return invalid("generator: " + e);
  spec.seed = g.seed();
  spec.objects = g.objects();
  // objects 0 draws the count, up to max_objects: the limit holds for every draw.
  if ((spec.objects == 0 ? spec.max_objects : spec.objects) > limits_.max_boxes)
    return {
        StatusCode::RESOURCE_EXHAUSTED,
        "this server generates at most " + std::to_string(limits_.max_boxes) + " boxes" +
            (spec.objects == 0 ? " (objects 0 draws up to " + std::to_string(spec.max_objects) + ")"
                               : "")};
  if (auto e = spec.invalid_reason(); !e.empty()) return invalid("generator: " + e);
  return Status::OK;
}

Status PileService::generate_for(const CallEnd& end, const PileSpec& spec,
                                 const CertifyPolicy& certify, const PhysicsParams& physics,
                                 const GenerationSink& progress, Session& session, Scene& out) {
  // Watchers see the pile settle: poses every 50 ms of simulated time.
  GenerationClock clock;
  double next_event = 0.0;
  const StopCondition stop = stop_condition(end, &session);
  const double started = session.sim_clock;
  v1::GenerationProgress told;
  told.set_session_id(session.id);
  const auto phase_started = [&](const std::string& phase, const std::string& engine) {
    told.set_phase(phase);
    told.set_engine(engine);
    told.set_left(generation_left(phase, physics, certify));
  };
  const auto monitor = [&](const Simulation& sim) {
    const double simulated = clock(sim);
    if (simulated < next_event) return true;
    next_event = simulated + 0.05;
    told.set_sim_time(simulated);
    if (progress) progress(told);
    if (session.watched()) {
      v1::WatchSessionResponse poses;
      poses.set_kind(v1::SESSION_EVENT_KIND_GENERATING);
      *poses.mutable_scene() = io::to_proto(sim.scene());
      session.publish(poses, started + simulated);
    }
    return true;
  };
  auto made = generate_pile(spec, physics, certify, monitor, stop, phase_started);
  if (!made && stop.should_stop())
    return stopped_status(stop, "generating the pile", stopping_, &session);
  if (!made) return invalid("generator: " + made.error());
  spdlog::info("session {}: {} boxes generated from seed {} ({} redraws): {}", session.id,
               made->pile.boxes.size(), spec.seed, made->redraws, describe_phases(made->phases));
  session.advance_clock(started + simulated_time(made->phases));
  out = std::move(made->pile);
  return Status::OK;
}

namespace {

// The session's engine configuration is built once, on the pile it will simulate, so that what
// cannot be built is refused now with a sentence instead of failing the first removal.
Status engine_builds(const Scene& scene, const PhysicsParams& physics) {
  auto sim = start_simulation(scene, physics);
  if (!sim) return invalid("physics: " + sim.error());
  return Status::OK;
}

}  // namespace

Status PileService::CreateSession(grpc::ServerContext* ctx, const v1::CreateSessionRequest* req,
                                  v1::CreateSessionResponse* res) {
  return call("CreateSession", ctx, "",
              [&] { return create_session(call_end(ctx), *req, {}, *res); });
}

namespace {

// The session a watched creation made, closed again when its client never got the answer that
// names it (the client left, or never read and was cancelled): nobody could use or close it.
class Delivery {
 public:
  void made(const std::string& id, SessionStore& store) {
    std::lock_guard lock(mutex_);
    session_ = id;
    if (ended_ && !delivered_) (void)store.close(id);
  }
  void ended(bool delivered, SessionStore& store) {
    std::lock_guard lock(mutex_);
    ended_ = true;
    delivered_ = delivered;
    if (!delivered && !session_.empty()) (void)store.close(session_);
  }

 private:
  std::mutex mutex_;
  std::string session_;
  bool ended_ = false, delivered_ = false;
};

}  // namespace

grpc::ServerWriteReactor<v1::CreateSessionProgress>* PileService::CreateSessionWatched(
    grpc::CallbackServerContext* ctx, const v1::CreateSessionRequest* req) {
  using Stream = OutboundStream<v1::CreateSessionProgress>;
  const auto t0 = Clock::now();
  auto delivery = std::make_shared<Delivery>();
  auto stream = Stream::open(
      ctx, &streams_, [](const v1::CreateSessionProgress& p) { return p.has_generating(); },
      [this, delivery](const Status&, bool delivered) { delivery->ended(delivered, sessions_); });
  if (Status s = admit(ctx, /*needs_token=*/true); !s.ok()) {
    stream->end(finish("CreateSessionWatched", "", t0, s));
    return stream.get();
  }
  // The work runs on a thread of its own and asks the stream, not the context, whether the
  // client left: the context goes when the stream ends, which a stalled client makes happen.
  ++calls_running_;
  {
    std::lock_guard lock(workers_mutex_);
    ++workers_;
  }
  std::thread([this, stream, delivery, t0, req = *req, deadline = deadline_of(ctx)] {
    const CallEnd end{deadline, [stream] { return stream->gone(); }};
    const auto progress = [&stream](const v1::GenerationProgress& generating) {
      v1::CreateSessionProgress p;
      *p.mutable_generating() = generating;
      stream->send(p);
    };
    v1::CreateSessionProgress last;
    const Status status =
        guarded([&] { return create_session(end, req, progress, *last.mutable_created()); });
    --calls_running_;
    const Status answer = finish("CreateSessionWatched", last.created().session_id(), t0, status);
    if (answer.ok()) {
      delivery->made(last.created().session_id(), sessions_);
      stream->send(last, /*last=*/true);
    } else {
      stream->end(answer);
    }
    std::lock_guard lock(workers_mutex_);
    if (--workers_ == 0) workers_idle_.notify_all();
  }).detach();
  return stream.get();
}

Status PileService::create_session(const CallEnd& end, const v1::CreateSessionRequest& req,
                                   const GenerationSink& progress, v1::CreateSessionResponse& res) {
  const bool hardware = req.backend() == v1::BACKEND_HARDWARE;
  const v1::Backend backend = hardware ? v1::BACKEND_HARDWARE : v1::BACKEND_SIMULATED;
  if (!hardware && req.backend() != v1::BACKEND_UNSPECIFIED &&
      req.backend() != v1::BACKEND_SIMULATED)
    return invalid("unknown backend " + std::to_string(req.backend()));
  if (!hardware && req.has_rig()) return invalid("a rig is for BACKEND_HARDWARE sessions only");
  PhysicsParams physics;
  if (Status s = read_physics(req, physics); !s.ok()) return s;
  const double most = static_cast<double>(limits_.max_idle_expiry.count());
  if (req.idle_expiry_seconds() != 0.0 &&
      !(req.idle_expiry_seconds() >= 1.0 && req.idle_expiry_seconds() <= most))
    return invalid("idle_expiry_seconds must be in [1, " +
                   std::to_string(limits_.max_idle_expiry.count()) +
                   "] (this server's --max-idle-expiry), or 0 for its --idle-expiry");
  const long life = req.idle_expiry_seconds() != 0.0
                        ? static_cast<long>(req.idle_expiry_seconds())
                        : static_cast<long>(limits_.idle_expiry.count());
  res.set_idle_expiry_seconds(static_cast<double>(life));
  std::optional<Scene> scene;
  std::optional<bool> at_rest;  // a given scene's check; a generated pile is certified
  // A generated pile's session exists (listed, watchable, busy) while it is generated; it is
  // closed again if the generation fails or is stopped, so nothing is left behind.
  std::shared_ptr<Session> reserved;
  std::unique_lock<std::timed_mutex> busy;
  auto fail = [&](Status s) {
    if (reserved) (void)sessions_.close(reserved->id);
    return s;
  };
  if (req.has_scene()) {
    if (req.scene().objects_size() > limits_.max_boxes)
      return {StatusCode::RESOURCE_EXHAUSTED,
              "the scene has " + std::to_string(req.scene().objects_size()) +
                  " boxes; this server takes at most " + std::to_string(limits_.max_boxes)};
    auto parsed = io::validated_scene(req.scene());
    if (!parsed) return invalid("scene: " + parsed.error());
    scene = std::move(parsed).value();
    if (Status s = engine_builds(*scene, physics); !s.ok()) return s;
    // A scene that does not stand would charge its own motion to the first removal.
    const StopCondition stop = stop_condition(end);
    const InputCheck check = check_input(*scene, physics, stop);
    if (check.certificate->stopped)
      return stopped_status(stop, "checking the scene", stopping_, nullptr);
    if (!check.at_rest() && req.strict()) return invalid(check.problem());
    res.set_input_at_rest(check.at_rest());
    res.set_input_problem(check.problem());
    at_rest = check.at_rest();
  } else if (req.has_generator()) {
    PileSpec spec;
    CertifyPolicy certify;
    if (Status s = read_generator(req.generator(), spec, certify); !s.ok()) return s;
    // generate_pile refuses engines (the drop engine's and the session's) that cannot model the
    // pile before it simulates anything; the session reserved meanwhile is closed again.
    if (Status s = sessions_.reserve(backend, physics.engine, reserved); !s.ok()) return s;
    busy = std::unique_lock(reserved->busy, std::adopt_lock);
    reserved->idle_expiry = life;
    scene.emplace();
    at_rest = true;
    if (Status s = generate_for(end, spec, certify, physics, progress, *reserved, *scene); !s.ok())
      return fail(s);
  } else if (!hardware || req.rig().has_simulated()) {
    return invalid("give either a generator spec or a scene");
  }
  std::unique_ptr<Pile> pile;
  Scene shown;
  if (hardware) {
    auto made = rig_pile(req.rig(), scene, physics, limits_.rig, drivers_, stop_condition(end));
    if (!made) return fail(status_of(made.failure()));
    pile = std::move(made).value();
    if (scene) {
      shown = *scene;
    } else {
      ObserveOptions perceived;
      perceived.knowledge = Knowledge::kPerceived;
      auto seen = pile->observe(perceived);
      if (!seen) return fail(status_of(seen.failure()));
      shown = seen->as_scene();
    }
  } else {
    shown = *scene;
    pile = simulated_pile(*scene, physics);
  }
  std::shared_ptr<Session> session = reserved;
  if (session) {
    session->pile = std::move(pile);
    session->pile_at_rest = at_rest;
    {
      std::lock_guard lock(session->scene_mutex);
      session->scene = shown;
      session->unchangeable = session->pile->unchangeable_reason();
    }
    session->generating = false;
    v1::WatchSessionResponse ready;
    ready.set_kind(v1::SESSION_EVENT_KIND_GENERATED);
    *ready.mutable_scene() = io::to_proto(shown);
    ready.set_idle_expiry_seconds(static_cast<double>(life));
    session->publish(ready);
    session->touch();
  } else if (Status s = sessions_.add(std::move(pile), shown, backend, session); !s.ok()) {
    return s;
  } else {
    std::lock_guard lock(session->busy);  // listed already: a removal may be waiting for it
    session->pile_at_rest = at_rest;
    session->idle_expiry = life;
  }
  res.set_session_id(session->id);
  *res.mutable_scene() = io::to_proto(shown);
  return Status::OK;
}

}  // namespace adom::server
