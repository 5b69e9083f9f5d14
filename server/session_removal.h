// SPDX-License-Identifier: Apache-2.0
#pragma once
// One removal in a session, as RemoveObject and RunTask's steps make it: watchers hear REMOVING,
// POSES while it settles and SETTLED (or FAILED) on the session's clock, and the session's scene,
// removed list and rest follow. The caller holds the session's busy lock.

#include <functional>

#include "adom/pile.h"
#include "session.h"

namespace adom::server {

struct SessionRemoval {
  PileRemoval removal;
  Scene shown;                // the pile after it as clients see it
  v1::RemoveResult result;    // the truth's account (with input_at_rest), where there is one
  v1::RemoveResult observed;  // hardware: between the perceived observations
};

/// What a failed removal's FAILED event says (the status its call would answer).
using FailureText = std::function<std::string(const Error&)>;

Result<SessionRemoval> remove_from_session(Session& session, int id, const Hold& hold,
                                           const Eigen::Vector3d& approach,
                                           const StopCondition& stop, const FailureText& failure);

/// The session's pile for a task (task.h): observing is the pile's own; every removal goes through
/// remove_from_session, so a task's steps look to watchers and later calls like RemoveObject's.
class SessionPile final : public Pile {
 public:
  SessionPile(Session& session, FailureText failure)
      : session_(session), failure_(std::move(failure)) {}
  const char* backend() const override { return session_.pile->backend(); }
  const PhysicsParams& physics() const override { return session_.pile->physics(); }
  Result<Observation> observe(const ObserveOptions& options) override {
    return session_.pile->observe(options);
  }
  Result<PileRemoval> remove(int id, const Hold& hold, const Eigen::Vector3d& approach,
                             const StopCondition& stop, const PoseSink&) override;
  std::optional<Scene> truth() const override { return session_.pile->truth(); }
  const Frame* frame() const override { return session_.pile->frame(); }
  std::optional<CameraModel> camera() const override { return session_.pile->camera(); }
  std::string unchangeable_reason() const override { return session_.pile->unchangeable_reason(); }

 private:
  Session& session_;
  FailureText failure_;
};

}  // namespace adom::server
