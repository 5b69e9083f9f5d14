// SPDX-License-Identifier: Apache-2.0
#pragma once
// adom.v1.PileService over the core library: requests are validated here, at the boundary,
// into the core's plain structs; every failure is a status with a sentence.

#include <atomic>
#include <condition_variable>
#include <functional>
#include <string>

#include "adom/generator.h"
#include "adom/limits.h"
#include "adom/physics.h"
#include "adom/rig_drivers.h"
#include "adom/selector_registry.h"
#include "adom/v1/pile_service.grpc.pb.h"
#include "handler_support.h"
#include "rig_request.h"
#include "session.h"

namespace adom::server {

struct ServiceLimits {
  int max_sessions = 64;
  int max_boxes = kMaxBoxes;  // per pile, at most kMaxBoxes
  int max_watchers = 16384;   // open WatchSession streams, all sessions together
  std::chrono::seconds idle_expiry{600};
  std::chrono::seconds max_idle_expiry{86400};  // the most a CreateSession may ask for
  // How long a stream's write may wait for its client to read before the call is cancelled.
  std::chrono::milliseconds stall{20000};
  RigLimits rig;  // recorded frames' folder and a hardware session's frame budget
};

// The streams are on gRPC's callback API (outbound_stream.h: none holds a thread while its
// client reads, or does not); CreateSessionWatched's work runs on a thread of its own. The other
// calls are synchronous: their work runs on the thread gRPC gives them.
class PileService final
    : public v1::PileService::WithCallbackMethod_WatchSession<
          v1::PileService::WithCallbackMethod_CreateSessionWatched<
              v1::PileService::WithCallbackMethod_RunTask<v1::PileService::Service>>> {
 public:
  PileService(const SelectorRegistry& registry, const RigDrivers& drivers, ServiceLimits limits,
              PhysicsParams physics, std::string token);

  ~PileService();
  /// Ends every watch stream with CLOSED (first step of a shutdown: they never finish on their
  /// own); returns when each has written it or `grace` has passed.
  void stop_watches(std::chrono::milliseconds grace);
  /// Cancels the streams whose client stopped reading (the reaper calls it).
  int cancel_stalled_streams() { return streams_.cancel_stalled(); }
  /// Calls running now (WatchSession streams not counted): a shutdown waits for them.
  int calls_running() const { return calls_running_; }
  /// New calls are answered UNAVAILABLE (the first step of a shutdown).
  void drain() { draining_ = true; }
  /// Makes running selections and removals stop (answering UNAVAILABLE) and closes every session.
  void stop();
  SessionStore& sessions() { return sessions_; }

  grpc::Status CreateSession(grpc::ServerContext*, const v1::CreateSessionRequest*,
                             v1::CreateSessionResponse*) override;
  grpc::ServerWriteReactor<v1::CreateSessionProgress>* CreateSessionWatched(
      grpc::CallbackServerContext*, const v1::CreateSessionRequest*) override;
  grpc::Status Observe(grpc::ServerContext*, const v1::ObserveRequest*,
                       v1::ObserveResponse*) override;
  grpc::ServerWriteReactor<v1::WatchSessionResponse>* WatchSession(
      grpc::CallbackServerContext*, const v1::WatchSessionRequest*) override;
  grpc::Status SelectObject(grpc::ServerContext*, const v1::SelectObjectRequest*,
                            v1::SelectObjectResponse*) override;
  grpc::Status RemoveObject(grpc::ServerContext*, const v1::RemoveObjectRequest*,
                            v1::RemoveObjectResponse*) override;
  grpc::Status ListSelectors(grpc::ServerContext*, const v1::ListSelectorsRequest*,
                             v1::ListSelectorsResponse*) override;
  grpc::ServerWriteReactor<v1::RunTaskResponse>* RunTask(grpc::CallbackServerContext*,
                                                         const v1::RunTaskRequest*) override;
  grpc::Status ListPlanners(grpc::ServerContext*, const v1::ListPlannersRequest*,
                            v1::PlannerList*) override;
  grpc::Status GetScene(grpc::ServerContext*, const v1::GetSceneRequest*,
                        v1::GetSceneResponse*) override;
  grpc::Status CloseSession(grpc::ServerContext*, const v1::CloseSessionRequest*,
                            v1::CloseSessionResponse*) override;
  grpc::Status ListSessions(grpc::ServerContext*, const v1::ListSessionsRequest*,
                            v1::ListSessionsResponse*) override;
  grpc::Status GetServerInfo(grpc::ServerContext*, const v1::GetServerInfoRequest*,
                             v1::GetServerInfoResponse*) override;

 private:
  // Every handler's frame: refuses while draining, checks the token, runs `work` (an exception
  // becomes INTERNAL) and logs one line.
  grpc::Status call(const char* name, grpc::ServerContext* ctx, const std::string& session,
                    const std::function<grpc::Status()>& work, bool needs_token = true);
  // `work` with its exceptions as statuses (bad_alloc: RESOURCE_EXHAUSTED; a diverged
  // simulation: INVALID_ARGUMENT; anything else: INTERNAL).
  static grpc::Status guarded(const std::function<grpc::Status()>& work);
  // How every call starts: UNAVAILABLE while draining (or `shutting_down`), then the token
  // where it is needed.
  grpc::Status admit(const grpc::ServerContextBase* ctx, bool needs_token,
                     bool shutting_down = false) const;
  grpc::Status authorize(const grpc::ServerContextBase* ctx) const;
  // How every call ends: its status contained (adom::contained) and its one log line.
  static grpc::Status finish(const char* name, const std::string& session, Clock::time_point t0,
                             const grpc::Status& status);
  // Finds the session and waits for its lock until `deadline`.
  grpc::Status with_session(std::optional<Clock::time_point> deadline, const std::string& id,
                            std::shared_ptr<Session>& session,
                            std::unique_lock<std::timed_mutex>& lock);
  // Locks the session and observes its pile under `knowledge`.
  grpc::Status observe_session(grpc::ServerContext* ctx, const std::string& id,
                               const v1::Knowledge& knowledge, std::shared_ptr<Session>& session,
                               std::unique_lock<std::timed_mutex>& lock, Observation& out);
  /// Stops on the deadline, the client leaving, shutdown, or `session` being closed.
  StopCondition stop_condition(const CallEnd& end, const Session* session = nullptr) const;
  // Told how far a generation got in the session reserved for it (simulated s, the phase).
  using GenerationSink = std::function<void(const v1::GenerationProgress&)>;
  // Both CreateSession calls: `progress` (may be empty) hears the generation as watchers do.
  grpc::Status create_session(const CallEnd& end, const v1::CreateSessionRequest& req,
                              const GenerationSink& progress, v1::CreateSessionResponse& res);
  // CreateSession's parts: the request's physics and generator spec, and generating the pile of
  // a reserved session (its watchers and `progress` see it settle).
  grpc::Status read_physics(const v1::CreateSessionRequest& req, PhysicsParams& physics) const;
  grpc::Status read_generator(const v1::GeneratorSpec& g, PileSpec& spec,
                              CertifyPolicy& certify) const;
  // RunTask's work: `step` hears each step as it is made; `result` is the task's end.
  using StepSink = std::function<void(const v1::TaskStep&)>;
  grpc::Status run_task(const CallEnd& end, const v1::RunTaskRequest& req, const StepSink& step,
                        v1::TaskResult& result);
  grpc::Status generate_for(const CallEnd& end, const PileSpec& spec, const CertifyPolicy& certify,
                            const PhysicsParams& physics, const GenerationSink& progress,
                            Session& session, Scene& out);

  const SelectorRegistry& registry_;
  const RigDrivers& drivers_;
  const ServiceLimits limits_;
  const PhysicsParams physics_;
  const std::string token_;
  SessionStore sessions_;
  StreamMonitor streams_;
  // CreateSessionWatched's work: one thread a call, all joined before the service goes.
  std::mutex workers_mutex_;
  std::condition_variable workers_idle_;
  int workers_ = 0;
  std::atomic<bool> draining_{false};
  std::atomic<bool> stopping_{false};
  std::atomic<bool> watches_ending_{false};
  std::atomic<int> calls_running_{0};
  std::atomic<int> waiting_for_session_{0};
  std::atomic<int> watchers_{0};
};

}  // namespace adom::server
