// SPDX-License-Identifier: Apache-2.0
// `create`: a session over CreateSessionWatched, so that a generation that takes a while shows
// how far it got (a rewritten line on a terminal, a line every 5 s otherwise).

#include <unistd.h>

#include <chrono>
#include <cstdio>

#include "commands.h"

namespace adom::client {
namespace {

class GenerationLine {
 public:
  void show(const v1::GenerationProgress& p) {
    const auto now = std::chrono::steady_clock::now();
    if (std::chrono::duration<double>(now - last_).count() < (tty_ ? 0.5 : 5.0)) return;
    last_ = now;
    const double wall = std::chrono::duration<double>(now - start_).count();
    const std::string working =
        p.engine().empty() ? "" : ", " + p.engine() + " " + p.phase() + " now";
    const std::string left = p.left().empty() ? "" : "; " + p.left();
    std::fprintf(stderr, "%sgenerating the pile of session %s: %.1f s simulated in %.0f s%s%s%s",
                 tty_ ? "\r" : "", p.session_id().c_str(), p.sim_time(), wall, working.c_str(),
                 left.c_str(), tty_ ? "\033[K" : "\n");
    shown_ = true;
  }
  ~GenerationLine() {
    if (shown_ && tty_) std::fprintf(stderr, "\r\033[K");
  }

 private:
  const bool tty_ = isatty(STDERR_FILENO) != 0;
  const std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  std::chrono::steady_clock::time_point last_ = start_;
  bool shown_ = false;
};

}  // namespace

std::string create(Connection& c, const Options& o) {
  const v1::CreateSessionRequest req = create_request(o);
  const auto t0 = std::chrono::steady_clock::now();
  grpc::ClientContext ctx;
  c.prepare(ctx);
  auto reader = c.stub().CreateSessionWatched(&ctx, req);
  v1::CreateSessionProgress update;
  v1::CreateSessionResponse created;
  {
    GenerationLine line;
    while (reader->Read(&update)) {
      if (update.has_generating()) line.show(update.generating());
      if (update.has_created()) created = update.created();
    }
  }
  const grpc::Status s = reader->Finish();
  if (s.error_code() == grpc::StatusCode::UNIMPLEMENTED)  // a server older than the streaming call
    created = c.call<v1::CreateSessionRequest, v1::CreateSessionResponse>(
        "CreateSession", req, &v1::PileService::Stub::CreateSession);
  else if (!s.ok())
    throw CallFailed{"CreateSession", s};
  if (created.session_id().empty())
    throw CallFailed{"CreateSession",
                     {grpc::StatusCode::INTERNAL, "the server ended the call without a session"}};
  // As adom warns of a scene that does not stand (--strict had the server refuse it).
  if (created.has_input_at_rest() && !created.input_at_rest())
    std::fprintf(stderr,
                 "warning: %s; what follows counts that motion too (--strict refuses such a "
                 "scene)\n",
                 created.input_problem().c_str());
  // A generation the user waited for should not be lost to an expiry nobody mentioned.
  const double waited =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (waited > 30.0 && created.idle_expiry_seconds() > 0)
    std::fprintf(stderr,
                 "adom-client: session %s is closed after %.0f s without a call (create "
                 "--idle-expiry asks for longer)\n",
                 created.session_id().c_str(), created.idle_expiry_seconds());
  return created.session_id();
}

}  // namespace adom::client
