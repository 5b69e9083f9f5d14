// SPDX-License-Identifier: Apache-2.0
// `clear`: select and remove until the pile is gone or the selector refuses. A session `clear`
// created is closed when it ends, also on an error; a session it was given is left open.

#include <cstdio>
#include <stdexcept>

#include "commands.h"

namespace adom::client {
namespace {

using v1::PileService;

int clear_session(Connection& c, const Options& o, const std::string& session) {
  std::printf("session %s: clearing with %s (%s knowledge)\n", session.c_str(), o.selector.c_str(),
              o.knowledge.empty() ? "the session's default" : o.knowledge.c_str());
  double total = 0.0;
  for (int step = 1; step <= o.max_steps; ++step) {
    const auto sel = c.call<v1::SelectObjectRequest, v1::SelectObjectResponse>(
        "SelectObject", select_request(o, session), &PileService::Stub::SelectObject);
    if (sel.result().observed_size() == 0) {
      std::printf("cleared in %d removals, total sum dU %.4g J\n", step - 1, total);
      return 0;
    }
    if (!sel.result().has_selected()) {
      std::printf("step %d: %s found no safe option among %d boxes; stopping\n", step,
                  o.selector.c_str(), sel.result().observed_size());
      return 0;
    }
    const int id = sel.result().selected();
    // The arm leaves along the selector's direction where it suggests one (KBA).
    v1::RemoveObjectResponse rem;
    try {
      rem = remove(c, o, session, id,
                   sel.result().has_direction() ? &sel.result().direction() : nullptr);
    } catch (const CallFailed& f) {
      if (f.status.error_code() != grpc::StatusCode::FAILED_PRECONDITION) throw;
      // A grasp failure (the paper's Fig. 11 DBA case): an outcome, not a broken call.
      std::printf("step %d: the arm could not remove box %d: %s; stopping\n", step, id,
                  f.status.error_message().c_str());
      return 0;
    }
    // Recorded frames have no truth: what the camera measured is all there is.
    const auto& r = rem.has_result() ? rem.result() : rem.observed();
    total += r.sum_du();
    std::printf(
        "step %d: removed box %d (selection %.3g s): max dU %.4g J, sum dU %.4g J%s, %s, %d left\n",
        step, id, sel.result().seconds(), r.max_du(), r.sum_du(),
        rem.has_result() ? "" : " (observed)",
        rem.within_threshold() ? "within threshold" : "OVER threshold", rem.scene().objects_size());
    std::fflush(stdout);
  }
  return 0;
}

}  // namespace

int clear(Connection& c, const Options& o) {
  if (!o.session.empty()) return clear_session(c, o, o.session);
  // A misspelt selector is refused before a pile is generated for it.
  const auto listed = c.call<v1::ListSelectorsRequest, v1::ListSelectorsResponse>(
      "ListSelectors", {}, &PileService::Stub::ListSelectors);
  bool found = false;
  std::string known;
  for (const auto& d : listed.selectors()) {
    found = found || d.name() == o.selector;
    known += (known.empty() ? "" : ", ") + d.name();
  }
  if (!found)
    throw std::invalid_argument("the server has no selector named '" + o.selector + "' (known: " +
                                known + "; plug-ins are loaded by adom-server --plugin-dir)");
  const std::string session = create(c, o);
  try {
    const int code = clear_session(c, o, session);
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

}  // namespace adom::client
