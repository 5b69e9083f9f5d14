// SPDX-License-Identifier: Apache-2.0
// Dynamics-Based Algorithm (paper III-B): simulate the observed pile without each candidate; its
// rank is the largest individual |dU| of the other observed boxes; choose the lowest.
//
// Rollouts use the engine and physics of the SelectorContext, so DBA predicts with the model the
// pile itself runs on. They are independent and run in parallel, one Simulation per thread. Two
// optional shortcuts leave the choice unchanged: candidates likely to be safe (carrying nothing,
// high up) run first, and a rollout stops once its running peak |dU| exceeds the best finished
// rank, because the rank is the peak and can only grow. Candidates run in waves of `threads`, and a
// wave is compared only with the waves before it, so which rollouts stop (and the bounds they
// report) does not depend on thread timing.

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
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

    Selection s;
    s.ranks.resize(obs.boxes.size());
    const int threads = p_.threads > 0
                            ? p_.threads
                            : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
    double best = INFINITY;
    std::atomic<bool> stopped{false};
    for (size_t wave = 0; wave < order.size() && !stopped; wave += threads) {
      const size_t end = std::min(order.size(), wave + threads);
      const double bound = p_.shortcuts ? best : INFINITY;
      std::vector<std::jthread> workers;
      for (size_t k = wave; k < end; ++k)
        workers.emplace_back([&, k] {
          s.ranks[order[k]] =
              safe_rollout(observed, obs.boxes[order[k]].box.id, bound, stop, stopped);
        });
      workers.clear();  // joins
      for (size_t k = wave; k < end; ++k)
        if (s.ranks[order[k]].exact) best = std::min(best, s.ranks[order[k]].rank);
    }
    s.stopped = stopped || stop.should_stop();
    if (!s.stopped) s.selected = best_of(s.ranks, /*higher_is_better=*/false, p_.resolution);
    return s;
  }

 private:
  // An exception must not leave a worker thread; a rollout the physics could not integrate
  // ranks as unknown (infinite, inexact) and cannot be chosen.
  Rank safe_rollout(const Scene& observed, int candidate, double bound, const StopCondition& stop,
                    std::atomic<bool>& stopped) const {
    try {
      return rollout(observed, candidate, bound, stop, stopped);
    } catch (const std::exception& e) {
      spdlog::warn("dba: rollout without box {} failed: {}", candidate, e.what());
      return {candidate, INFINITY, false};
    }
  }

  Rank rollout(const Scene& observed, int candidate, double bound, const StopCondition& stop,
               std::atomic<bool>& stopped) const {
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
          beaten = peak > bound && !ranks_tied(peak, bound, p_.resolution);
          return !beaten;
        },
        stop);
    if (out.stopped && !beaten) stopped = true;
    const double final_du = measure_disturbance(observed, out.scene).max_dU;
    const double rank = p_.peak ? std::max(peak, final_du) : final_du;
    return {candidate, rank, !beaten && !out.stopped};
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
