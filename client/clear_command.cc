// SPDX-License-Identifier: Apache-2.0
// `clear`: select and remove until the pile is gone or the selector refuses. A session `clear`
// created is closed when it ends, also on an error; a session it was given is left open.

#include <cstdio>
#include <optional>
#include <stdexcept>

#include "commands.h"
#include "lift_attempts.h"

namespace adom::client {
namespace {

using v1::PileService;

const char* how(const LiftAttempt& a) {
  return a.approach ? "along the selector's direction" : "straight up";
}

int clear_session(Connection& c, const Options& o, const std::string& session, bool higher_wins) {
  // A pile no removal can change (recorded frames and an arm that moves nothing) would re-pick
  // what it "removed" until the frames ran out: refused before the first removal, as RunTask is.
  v1::GetSceneRequest scene_req;
  scene_req.set_session_id(session);
  const auto scene = c.call<v1::GetSceneRequest, v1::GetSceneResponse>(
      "GetScene", scene_req, &PileService::Stub::GetScene);
  if (!scene.unchangeable().empty())
    throw CallFailed{"clear",
                     grpc::Status(grpc::StatusCode::FAILED_PRECONDITION, scene.unchangeable())};
  std::printf("session %s: clearing with %s (%s knowledge)\n", session.c_str(), o.selector.c_str(),
              o.knowledge.empty() ? "the session's default" : o.knowledge.c_str());
  double total = 0.0;
  int refusals = 0;
  for (int step = 1; step <= o.max_steps; ++step) {
    const auto sel = c.call<v1::SelectObjectRequest, v1::SelectObjectResponse>(
        "SelectObject", select_request(o, session), &PileService::Stub::SelectObject);
    if (sel.result().observed_size() == 0) {
      std::printf("cleared in %d removals, total sum dU %.4g J, %d refused lifts\n", step - 1,
                  total, refusals);
      return 0;
    }
    if (!sel.result().has_selected()) {
      std::printf("step %d: %s found no safe option among %d boxes; not cleared\n", step,
                  o.selector.c_str(), sel.result().observed_size());
      return kNotCleared;
    }
    // A refused lift (the paper's Fig. 11 DBA case) is an outcome, not a broken call: the
    // policy's next attempt follows (lift_attempts.h).
    std::string refused;
    std::optional<v1::RemoveObjectResponse> rem;
    LiftAttempt done;
    for (const LiftAttempt& a : lift_attempts(sel.result(), higher_wins, o.attempts)) {
      try {
        rem = remove(c, o, session, a.id, a.approach ? &*a.approach : nullptr);
        done = a;
        break;
      } catch (const CallFailed& f) {
        if (f.status.error_code() != grpc::StatusCode::FAILED_PRECONDITION) throw;
        ++refusals;
        refused += "; box " + std::to_string(a.id) + " " + how(a) +
                   " refused: " + f.status.error_message();
      }
    }
    if (!rem) {
      std::printf("step %d: the arm could lift none of the candidates%s; not cleared\n", step,
                  refused.c_str());
      return kNotCleared;
    }
    // Recorded frames have no truth: what the camera measured is all there is.
    const auto& r = rem->has_result() ? rem->result() : rem->observed();
    total += r.sum_du();
    std::printf(
        "step %d: removed box %d (choice %d, %s; selection %.3g s): max dU %.4g J, sum dU %.4g "
        "J%s, %s, %d left%s\n",
        step, done.id, done.choice, how(done), sel.result().seconds(), r.max_du(), r.sum_du(),
        rem->has_result() ? "" : " (observed)",
        rem->within_threshold() ? "within threshold" : "OVER threshold",
        rem->scene().objects_size(), refused.c_str());
    std::fflush(stdout);
    if (!rem->within_threshold() && o.stop_over_threshold) {
      std::printf("stopped: step %d moved a box by %.4g J, over --max-du %g; not cleared\n", step,
                  r.max_du(), o.max_du);
      return kNotCleared;
    }
  }
  std::printf("stopped after %d removals (--max-steps); not cleared\n", o.max_steps);
  return kNotCleared;
}

// Whether the named selector's best rank is its highest; throws when the server has none.
bool higher_wins(Connection& c, const std::string& selector) {
  const auto listed = c.call<v1::ListSelectorsRequest, v1::ListSelectorsResponse>(
      "ListSelectors", {}, &PileService::Stub::ListSelectors);
  std::string known;
  for (const auto& d : listed.selectors()) {
    if (d.name() == selector) return d.higher_wins();
    known += (known.empty() ? "" : ", ") + d.name();
  }
  throw std::invalid_argument("the server has no selector named '" + selector + "' (known: " +
                              known + "; plug-ins are loaded by adom-server --plugin-dir)");
}

}  // namespace

int clear(Connection& c, const Options& o) {
  // A misspelt selector is refused before a pile is generated for it.
  const bool higher = higher_wins(c, o.selector);
  return on_a_session(
      c, o, [&](const std::string& session) { return clear_session(c, o, session, higher); });
}

}  // namespace adom::client
