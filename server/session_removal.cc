// SPDX-License-Identifier: Apache-2.0
#include "session_removal.h"

#include <algorithm>

#include "adom/io/proto.h"

namespace adom::server {

Result<SessionRemoval> remove_from_session(Session& session, int id, const Hold& hold,
                                           const Eigen::Vector3d& approach,
                                           const StopCondition& stop, const FailureText& failure) {
  const auto removed = [&](int box) {
    return std::find(session.removed.begin(), session.removed.end(), box) != session.removed.end();
  };
  if (removed(id))
    return Error{"box " + std::to_string(id) + " was already removed",
                 ErrorCode::kFailedPrecondition};
  if (hold.id > 0 && removed(hold.id))
    return Error{"box " + std::to_string(hold.id) + " was already removed: it cannot be held",
                 ErrorCode::kInvalidArgument};
  // Watchers hear how it starts and how it ends, failures too, on the session's one clock: it
  // moves on with the removal's poses, and a failed removal's time is not given back.
  const double started = session.sim_clock;
  v1::WatchSessionResponse event;
  event.set_kind(v1::SESSION_EVENT_KIND_REMOVING);
  event.set_object_id(id);
  if (hold.id != 0) event.set_held_object_id(hold.id);
  {
    std::lock_guard scene_lock(session.scene_mutex);
    *event.mutable_scene() = io::to_proto(session.scene);
  }
  session.publish(event);
  event.clear_scene();
  auto removal = session.pile->remove(id, hold, approach, stop, [&](const PilePoses& p) {
    if (!session.watched()) return (void)session.advance_clock(started + p.sim_time);
    v1::WatchSessionResponse poses;
    poses.set_kind(v1::SESSION_EVENT_KIND_POSES);
    poses.set_object_id(p.removing);
    *poses.mutable_scene() = io::to_proto(p.scene);
    session.publish(poses, started + p.sim_time);
  });
  session.touch();
  if (!removal) {
    event.set_kind(v1::SESSION_EVENT_KIND_FAILED);
    event.set_error(failure(removal.failure()));
    session.publish(event);
    return removal.failure();
  }
  SessionRemoval out{std::move(removal).value(), {}, {}, {}};
  const auto truth = session.pile->truth();
  if (truth) {
    out.shown = *truth;
  } else {
    ObserveOptions perceived;
    perceived.knowledge = Knowledge::kPerceived;
    auto seen = session.pile->observe(perceived);
    if (seen) out.shown = seen->as_scene();
  }
  {
    std::lock_guard scene_lock(session.scene_mutex);
    session.scene = out.shown;
    session.removed.push_back(id);
    if (out.removal.held != 0 && !out.removal.released) session.removed.push_back(out.removal.held);
  }
  if (const auto& t = out.removal.truth) {
    out.result = io::to_proto(*t);
    if (session.pile_at_rest) out.result.set_input_at_rest(*session.pile_at_rest);
    session.pile_at_rest = t->rest;
    session.advance_clock(started + simulated_time(t->phases));
  }
  if (out.removal.observed) out.observed = io::to_proto(id, *out.removal.observed);
  event.set_kind(v1::SESSION_EVENT_KIND_SETTLED);
  *event.mutable_scene() = io::to_proto(out.shown);
  *event.mutable_result() = out.removal.truth ? out.result : out.observed;
  session.publish(event);
  session.touch();
  return out;
}

Result<PileRemoval> SessionPile::remove(int id, const Hold& hold, const Eigen::Vector3d& approach,
                                        const StopCondition& stop, const PoseSink&) {
  auto done = remove_from_session(session_, id, hold, approach, stop, failure_);
  if (!done) return done.failure();
  return std::move(done).value().removal;
}

}  // namespace adom::server
