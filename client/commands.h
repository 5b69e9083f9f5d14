// SPDX-License-Identifier: Apache-2.0
#pragma once
// adom-client's subcommands, each over one Connection. They print their answer to stdout and
// return the exit code; a failed call throws CallFailed.

#include <functional>
#include <string>

#include "connection.h"
#include "requests.h"

namespace adom::client {

/// A new session (its generation's progress on stderr once it passes a few seconds); its id.
std::string create(Connection& c, const Options& o);
void close_session(Connection& c, const std::string& session);
/// `work` on --session, or on a session made for it (create) and closed when it ends, also on an
/// error (the first failure is the one reported). Returns its exit code.
int on_a_session(Connection& c, const Options& o,
                 const std::function<int(const std::string&)>& work);
v1::RemoveObjectResponse remove(Connection& c, const Options& o, const std::string& session, int id,
                                const v1::Vec3* approach = nullptr);

/// `clear`'s exit code when the pile was not cleared (the selector refused, the arm could lift
/// none of the candidates, or --max-steps ran out).
inline constexpr int kNotCleared = 3;
/// Select and remove until the pile is gone; when the arm refuses a lift, the next attempt of
/// the recovery policy (lift_attempts.h). 0 when cleared, else kNotCleared.
int clear(Connection& c, const Options& o);
/// A task on the server (RunTask): clear with --planner, or retrieve --target. 0 when its goal
/// was reached, else kNotCleared.
int run_task(Connection& c, const Options& o, bool retrieve);
/// The session's events, one line each, until it closes.
int watch(Connection& c, const Options& o);
/// The session's pile as adom view's 3-D page (with a selector's ranks when one is named).
int view(Connection& c, const Options& o);
/// The gRPC health service: 0 when SERVING.
int health(Connection& c);

}  // namespace adom::client
