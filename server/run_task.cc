// SPDX-License-Identifier: Apache-2.0
// RunTask and ListPlanners: a whole task on a session's pile, each step streamed as it is made.
// The stream is on the callback API (a client that stops reading holds no thread,
// outbound_stream.h) and the work on a thread of its own, as CreateSessionWatched's.

#include <spdlog/spdlog.h>

#include <thread>

#include "adom/io/task_proto.h"
#include "adom/task.h"
#include "pile_service.h"
#include "session_removal.h"
#include "status.h"

namespace adom::server {
namespace {

using grpc::Status;
using grpc::StatusCode;

Status read_options(const v1::RunTaskRequest& req, TaskOptions& o) {
  o.goal.task = io::task_from_proto(req.task());
  if (req.task() != v1::TASK_KIND_UNSPECIFIED && req.task() != v1::TASK_KIND_CLEAR &&
      req.task() != v1::TASK_KIND_RETRIEVE)
    return invalid("unknown task " + std::to_string(req.task()));
  if (req.has_target()) o.goal.target = req.target();
  if (Status s = read_knowledge(req.knowledge(), o.observe); !s.ok()) return s;
  o.views = req.views() == 0 ? 1 : req.views();
  o.max_steps = req.max_steps() == 0 ? 200 : req.max_steps();
  o.stop_when_unsafe = req.stop_when_unsafe();
  o.hands = req.hands() == 0 ? 1 : req.hands();
  if (!(req.step_seconds() >= 0.0 && req.step_seconds() <= 86400.0))
    return invalid("step_seconds must be in [0, 86400]");
  return Status::OK;
}

}  // namespace

Status PileService::ListPlanners(grpc::ServerContext* ctx, const v1::ListPlannersRequest*,
                                 v1::PlannerList* res) {
  return call("ListPlanners", ctx, "", [&] {
    *res = io::to_proto(default_planner_registry().list());
    return Status::OK;
  });
}

Status PileService::run_task(const CallEnd& end, const v1::RunTaskRequest& req,
                             const StepSink& step_sink, v1::TaskResult& result) {
  TaskOptions options;
  if (Status s = read_options(req, options); !s.ok()) return s;
  auto choice = planner_choice_from_string(req.planner().empty() ? "greedy" : req.planner());
  if (!choice) return invalid(choice.error());
  for (const auto& [k, v] : req.params()) choice->params[k] = v;
  for (const auto& [k, v] : req.selector_params()) choice->selector.params[k] = v;
  std::shared_ptr<Session> session;
  std::unique_lock<std::timed_mutex> lock;
  if (Status s = with_session(end.deadline, req.session_id(), session, lock); !s.ok()) return s;
  if (session->backend == v1::BACKEND_HARDWARE &&
      req.knowledge().mode() == v1::KNOWLEDGE_MODE_UNSPECIFIED)
    options.observe.knowledge = Knowledge::kPerceived;  // the session's default, as Observe's
  options.observe.unknown.stop = stop_condition(end, session.get());
  auto planner = default_planner_registry().create(*choice, {session->pile->physics()});
  if (!planner) return invalid(planner.error());
  const PlannerTraits traits = default_planner_registry().find(choice->name)->traits;
  if (traits.uses_truth && !session->pile->truth())
    return {StatusCode::FAILED_PRECONDITION,
            "planner '" + choice->name + "' reads the truth, which a hardware session has not"};
  const StopCondition whole = stop_condition(end, session.get());
  // A step's own bound: the stop condition is renewed before every step.
  const double step_seconds = req.step_seconds();
  auto step_end = std::make_shared<std::optional<Clock::time_point>>();
  const auto renew = [&] {
    if (step_seconds > 0)
      *step_end = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                     std::chrono::duration<double>(step_seconds));
  };
  renew();
  const StopCondition stop(std::nullopt, [&whole, step_end] {
    return whole.should_stop() || (*step_end && Clock::now() >= **step_end);
  });
  const auto failure = [&](const Error& e) {
    return (stop.should_stop() ? stopped_status(whole, "the removal", stopping_, session.get())
                               : status_of(e))
        .error_message();
  };
  SessionPile pile(*session, failure);
  std::optional<Scene> before = pile.truth();
  if (auto e = invalid_task_reason(pile, options); !e.empty()) return invalid(e);
  auto outcome = adom::run_task(pile, **planner, traits, options, stop, [&](const TaskStep& t) {
    v1::TaskStep m = io::to_proto(t);
    if (!req.scenes()) m.clear_after();
    step_sink(m);
    renew();
    return true;
  });
  session->touch();
  if (!outcome) return status_of(outcome.failure());
  if (outcome->stopped && !whole.should_stop())
    outcome->stop_reason =
        "a step took longer than step_seconds (" + std::to_string(step_seconds) + " s)";
  else if (outcome->stopped)
    return stopped_status(whole, "the task", stopping_, session.get());
  io::TaskHeader header{choice->label(), traits, options.goal, options.observe.knowledge, before};
  result = io::to_proto(header, *outcome);
  if (!req.scenes())
    for (v1::TaskStep& s : *result.mutable_steps()) s.clear_after();
  return Status::OK;
}

grpc::ServerWriteReactor<v1::RunTaskResponse>* PileService::RunTask(
    grpc::CallbackServerContext* ctx, const v1::RunTaskRequest* req) {
  using Stream = OutboundStream<v1::RunTaskResponse>;
  const auto t0 = Clock::now();
  // A step is never dropped: a client that reads too slowly is cut off by the stall bound.
  auto stream = Stream::open(
      ctx, &streams_, [](const v1::RunTaskResponse&) { return false; }, [](const Status&, bool) {});
  if (Status s = admit(ctx, /*needs_token=*/true); !s.ok()) {
    stream->end(finish("RunTask", req->session_id(), t0, s));
    return stream.get();
  }
  ++calls_running_;
  {
    std::lock_guard lock(workers_mutex_);
    ++workers_;
  }
  std::thread([this, stream, t0, req = *req, deadline = deadline_of(ctx)] {
    const CallEnd end{deadline, [stream] { return stream->gone(); }};
    v1::RunTaskResponse last;
    const Status status = guarded([&] {
      return run_task(
          end, req,
          [&stream](const v1::TaskStep& step) {
            v1::RunTaskResponse m;
            *m.mutable_step() = step;
            stream->send(m);
          },
          *last.mutable_result());
    });
    --calls_running_;
    const Status answer = finish("RunTask", req.session_id(), t0, status);
    if (answer.ok())
      stream->send(last, /*last=*/true);
    else
      stream->end(answer);
    std::lock_guard lock(workers_mutex_);
    if (--workers_ == 0) workers_idle_.notify_all();
  }).detach();
  return stream.get();
}

}  // namespace adom::server
