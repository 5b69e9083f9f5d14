// SPDX-License-Identifier: Apache-2.0
// `clear --planner P` and `retrieve --target ID`: a whole task on the server (RunTask), one line
// per step as it is made, on --session or a session of its own (on_a_session).

#include <cstdio>
#include <fstream>
#include <stdexcept>

#include "adom/io/proto.h"
#include "commands.h"

namespace adom::client {
namespace {

v1::RunTaskRequest task_request(const Options& o, const std::string& session, bool retrieve) {
  v1::RunTaskRequest req;
  req.set_session_id(session);
  req.set_planner(o.planner.empty() ? (retrieve ? "retrieve" : "greedy:" + o.selector) : o.planner);
  for (const auto& [k, v] : key_values(o.planner_params, "--planner-param"))
    (*req.mutable_params())[k] = v;
  for (const auto& [k, v] : key_values(o.params, "--param"))
    (*req.mutable_selector_params())[k] = v;
  req.set_task(retrieve ? v1::TASK_KIND_RETRIEVE : v1::TASK_KIND_CLEAR);
  if (retrieve) req.set_target(o.target);
  *req.mutable_knowledge() = knowledge_of(o);
  req.set_max_steps(o.max_steps);
  req.set_views(o.views);
  req.set_stop_when_unsafe(o.stop_when_unsafe);
  req.set_step_seconds(o.step_seconds);
  req.set_hands(o.hands);
  return req;
}

int run_on(Connection& c, const Options& o, const std::string& session, bool retrieve) {
  const v1::RunTaskRequest req = task_request(o, session, retrieve);
  std::printf("session %s: %s with %s\n", session.c_str(), retrieve ? "retrieving" : "clearing",
              req.planner().c_str());
  std::fflush(stdout);
  grpc::ClientContext ctx;
  c.prepare(ctx);
  auto reader = c.stub().RunTask(&ctx, req);
  v1::RunTaskResponse update;
  std::optional<v1::TaskResult> result;
  while (reader->Read(&update)) {
    if (update.has_result()) result = update.result();
    if (!update.has_step()) continue;
    const v1::TaskStep& s = update.step();
    const std::string held = s.has_held() ? " holding box " + std::to_string(s.held()) : "";
    std::printf(
        "step %d: removed box %d%s (%s%s; planned in %.3g s): max dU %.4g J, sum dU %.4g "
        "J%s, %d left\n",
        s.step(), s.removed(), held.c_str(), s.note().c_str(), s.safe() ? "" : ", judged unsafe",
        s.plan_seconds(), s.max_du(), s.sum_du(), s.collapse() ? " (a collapse)" : "",
        s.boxes_left());
    std::fflush(stdout);
  }
  const grpc::Status status = reader->Finish();
  if (!status.ok()) throw CallFailed{"RunTask", status};
  if (!result)
    throw CallFailed{"RunTask", {grpc::StatusCode::INTERNAL, "the server sent no result"}};
  if (!o.task_out.empty()) {
    std::ofstream f(o.task_out);
    f << io::to_json(*result) << "\n";
    if (!f) throw std::runtime_error("cannot write " + o.task_out);
  }
  const bool reached = retrieve ? result->target_removed() : result->cleared();
  std::printf("%s in %d removals: sum dU %.4g J, %d collapses (steps over 1 J)%s%s\n",
              reached ? (retrieve ? "retrieved" : "cleared") : "not done", result->steps_size(),
              result->sum_du(), result->collapses(), reached ? "" : "; ",
              reached ? "" : result->stop_reason().c_str());
  return reached ? 0 : kNotCleared;
}

// A misspelt planner is refused before a pile is generated for it.
void check_planner(Connection& c, const std::string& label) {
  const std::string name = label.substr(0, label.find(':'));
  const auto listed = c.call<v1::ListPlannersRequest, v1::PlannerList>(
      "ListPlanners", {}, &v1::PileService::Stub::ListPlanners);
  std::string known;
  for (const auto& p : listed.planners()) {
    if (p.name() == name) return;
    known += (known.empty() ? "" : ", ") + p.name();
  }
  throw std::invalid_argument("the server has no planner named '" + name + "' (known: " + known +
                              "; plug-ins are loaded by adom-server --plugin-dir)");
}

}  // namespace

int run_task(Connection& c, const Options& o, bool retrieve) {
  if (!o.planner.empty()) check_planner(c, o.planner);
  return on_a_session(c, o,
                      [&](const std::string& session) { return run_on(c, o, session, retrieve); });
}

}  // namespace adom::client
