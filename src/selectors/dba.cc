// SPDX-License-Identifier: Apache-2.0
// Dynamics-Based Algorithm (paper III-B): simulate the observed pile without each candidate; its
// rank is the largest individual |dU| of the other observed boxes; choose the lowest.
//
// Rollouts use the engine and physics of the SelectorContext, so DBA predicts with the model the
// pile itself runs on. Two optional shortcuts leave the choice unchanged: candidates likely to be
// safe (carrying nothing, high up) run first, and a rollout stops once its running peak |dU|
// exceeds the best rank of the candidates before it, because the rank is the peak and can only
// grow.
//
// The rollouts are independent and run in parallel, each thread taking the next candidate. The
// answer is the serial one whatever the threads and their timing: a rollout records its running
// peak at every check and stops only when it exceeds a bound no lower than the serial one (the
// best finished rank among the candidates before it), so it runs at least as far as the serial
// rollout would; afterwards the serial bounds are replayed in order over the recorded peaks.

#include <spdlog/spdlog.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <mutex>
#include <thread>

#include "adom/metrics.h"
#include "adom/physics.h"
#include "adom/selector_registry.h"

namespace adom {
namespace {

struct DbaParams {
  double horizon;  // s
  int threads;
  bool shortcuts;
  bool peak;          // rank by the peak |dU| during the rollout (else the final one)
  double resolution;  // J; ranks closer than this are tied
};

int carried_count(const ObservedBox& b) {
  return static_cast<int>(std::count_if(b.contacts.begin(), b.contacts.end(), [](const Contact& c) {
    return c.other > 0 && c.normal.z() > 0.5;
  }));
}

class Dba final : public Selector {
 public:
  Dba(DbaParams p, PhysicsParams physics) : p_(p), physics_(std::move(physics)) {
    physics_.rest.max_time = p_.horizon;
  }
  std::string name() const override { return "dba"; }

  Selection rank(const Observation& obs, const StopCondition& stop) const override {
    const Scene observed = obs.as_scene();
    std::vector<size_t> order(obs.boxes.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = i;
    if (p_.shortcuts)
      std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
        const int ca = carried_count(obs.boxes[a]), cb = carried_count(obs.boxes[b]);
        return ca != cb ? ca < cb : obs.boxes[a].box.position.z() > obs.boxes[b].box.position.z();
      });

    std::vector<Rollout> rollouts(order.size());
    Finished finished(order.size());
    std::atomic<size_t> next{0};
    std::atomic<bool> stopped{false};
    const int threads = std::min<int>(
        static_cast<int>(order.size()),
        p_.threads > 0 ? p_.threads
                       : std::max(1, static_cast<int>(std::thread::hardware_concurrency())));
    {
      std::vector<std::jthread> workers;
      for (int t = 0; t < threads; ++t)
        workers.emplace_back([&] {
          for (size_t k = next++; k < order.size() && !stopped; k = next++) {
            rollouts[k] =
                safe_rollout(observed, obs.boxes[order[k]].box.id, k, finished, stop, stopped);
            if (rollouts[k].complete) finished.set(k, rollouts[k].rank);
          }
        });
    }  // joins

    Selection s;
    s.ranks.resize(obs.boxes.size());
    double best = INFINITY;  // the serial bound: the best exact rank so far, in order
    for (size_t k = 0; k < order.size(); ++k) {
      const Rollout& r = rollouts[k];
      Rank& rank = s.ranks[order[k]];
      rank = {obs.boxes[order[k]].box.id, INFINITY, false};
      const auto beaten =
          std::find_if(r.peaks.begin(), r.peaks.end(), [&](double p) { return beats(p, best); });
      if (p_.shortcuts && beaten != r.peaks.end()) {
        rank.rank = *beaten;  // where the serial rollout stopped: a lower bound
      } else if (r.complete) {
        rank.rank = r.rank;
        rank.exact = true;
        if (p_.shortcuts) best = std::min(best, r.rank);
      }
    }
    s.stopped = stopped || stop.should_stop();
    if (!s.stopped) s.selected = best_of(s.ranks, /*higher_is_better=*/false, p_.resolution);
    return s;
  }

 private:
  // One candidate's rollout as far as it ran.
  struct Rollout {
    std::vector<double> peaks;  // the running peak |dU| at every check
    double rank = INFINITY;     // the peak including the final state, when complete
    bool complete = false;      // ran to rest or to the horizon
  };

  // The ranks of the rollouts that ran to their end, by position in the candidates' order.
  class Finished {
   public:
    explicit Finished(size_t n) : ranks_(n, INFINITY) {}
    void set(size_t k, double rank) {
      std::lock_guard lock(mutex_);
      ranks_[k] = rank;
    }
    // Each rank here is the serial one or, for a candidate the serial run stops, above that
    // candidate's serial bound; so this is never below candidate k's serial bound.
    double bound_before(size_t k) const {
      std::lock_guard lock(mutex_);
      double bound = INFINITY;
      for (size_t j = 0; j < k; ++j) bound = std::min(bound, ranks_[j]);
      return bound;
    }

   private:
    mutable std::mutex mutex_;
    std::vector<double> ranks_;
  };

  bool beats(double peak, double bound) const {
    return peak > bound && !ranks_tied(peak, bound, p_.resolution);
  }

  // An exception must not leave a worker thread; a rollout the physics could not integrate
  // keeps the peaks it reached and is not complete (so it ranks as unknown unless the serial run
  // would have stopped it before).
  Rollout safe_rollout(const Scene& observed, int candidate, size_t k, const Finished& finished,
                       const StopCondition& stop, std::atomic<bool>& stopped) const {
    Rollout r;
    try {
      rollout(observed, candidate, k, finished, stop, stopped, r);
    } catch (const std::exception& e) {
      spdlog::warn("dba: rollout without box {} failed: {}", candidate, e.what());
    }
    return r;
  }

  void rollout(const Scene& observed, int candidate, size_t k, const Finished& finished,
               const StopCondition& stop, std::atomic<bool>& stopped, Rollout& r) const {
    double peak = 0.0;
    bool beaten = false;
    // The call's stop reaches into the engine; the other workers' stop (one saw it fire) is
    // read at every check.
    const SettleOutcome out = settle(
        without_box(observed, candidate), physics_,
        [&](const Simulation& sim) {
          if (stopped) return false;
          if (!p_.peak) return true;
          peak = std::max(peak, measure_disturbance(observed, sim.scene()).max_dU);
          r.peaks.push_back(peak);
          beaten = p_.shortcuts && beats(peak, finished.bound_before(k));
          return !beaten;
        },
        stop);
    if (out.stopped && !beaten) stopped = true;
    if (out.stopped) return;
    const double final_du = measure_disturbance(observed, out.scene).max_dU;
    r.rank = p_.peak ? std::max(peak, final_du) : final_du;
    r.complete = true;
  }

  DbaParams p_;
  PhysicsParams physics_;  // the context's engine and settings; max_time is the horizon
};

}  // namespace

void register_dba(SelectorRegistry& registry) {
  (void)registry.add(
      {"dba",
       "Dynamics-Based: simulate the observed pile without each candidate; rank: the largest "
       "individual |dU| of the other observed boxes (J); the lowest wins",
       {{"horizon", "simulated seconds per rollout (it stops earlier at rest)", 1.0, 0.05, 20.0},
        {"threads", "parallel rollouts (0: one per core)", 0, 0, 64, ParamType::kInteger},
        {"shortcuts", "1: order candidates and stop hopeless rollouts (same choice), 0: off", 1, 0,
         1, ParamType::kBoolean},
        {"peak",
         "1: rank by the peak |dU| during the rollout, 0: by the final |dU| (no early stop)", 1, 0,
         1, ParamType::kBoolean},
        {"resolution", "J; ranks closer than this are tied (the lowest id wins): integration noise",
         1e-3, 0, 1e3}},
       [](const ParamValues& p, const SelectorContext& context) {
         return std::make_unique<Dba>(DbaParams{p.at("horizon"), static_cast<int>(p.at("threads")),
                                                p.at("shortcuts") != 0.0 && p.at("peak") != 0.0,
                                                p.at("peak") != 0.0, p.at("resolution")},
                                      context.physics);
       },
       false,
       "J"});
}

}  // namespace adom
