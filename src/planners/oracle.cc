// SPDX-License-Identifier: Apache-2.0
// `oracle`: searches removal orders with the truth and the truth engine, so it is no robot's
// planner but the floor of what a planner could do (its traits say it reads the truth). A
// depth-first search for an order in which no removal moves a box by more than kCollapseDU: each
// candidate's removal is simulated from the state (a rollout that ends early once a box has moved
// that much, `early_stop`), the candidates tried in the statics' order (sea's rank on the true
// state, then the highest first). With `subset_states`, a state is the set of boxes removed so
// far, posed as in the first truth (a safe removal leaves the others where they were), and states
// from which no order exists are remembered; without, every state is the pile the rollouts
// actually left (plain re-simulation, exponentially slower; the test compares their verdicts).
// Retrieval searches only the boxes resting on the target, and the target once nothing does.
// When no order is found (none exists, or not within `seconds` or `rollouts`), the step takes the
// removal whose rollout moves the other boxes least. A wall-clock budget depends on the machine;
// a budget of rollouts does not, so with it the oracle's answers repeat bit for bit.
// docs/planners.md.

#include <algorithm>
#include <chrono>
#include <map>
#include <set>

#include "adom/observation.h"
#include "adom/planner.h"
#include "adom/selector_registry.h"
#include "adom/task.h"
#include "planners/removal_rollout.h"
#include "planners/support_graph.h"

namespace adom {
namespace {

struct OracleParams {
  double seconds = 20.0;
  int rollouts = 0;  // the search's rollouts a step at most; 0: no bound but `seconds`
  bool subset_states = true;
  bool early_stop = true;
};

enum class Found { kYes, kNo, kUndecided };

class Oracle final : public Planner {
 public:
  Oracle(OracleParams p, PhysicsParams physics, std::unique_ptr<Selector> statics)
      : p_(p), physics_(std::move(physics)), statics_(std::move(statics)) {}
  std::string name() const override { return "oracle"; }

  Plan next(const PlanInput& in, const StopCondition& stop) override {
    Plan plan;
    if (!in.truth || in.truth->boxes.empty()) return plan;
    const Scene& truth = *in.truth;
    if (!p_.subset_states || !base_ || !same_poses(truth)) {
      base_ = truth;
      rollouts_.clear();
      dead_.clear();
    }
    const auto deadline = std::chrono::steady_clock::now() +
                          std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                              std::chrono::duration<double>(p_.seconds));
    const StopCondition search(deadline, [&] { return stop.should_stop(); });
    goal_ = in.goal;
    states_ = 0;
    rollouts_run_ = 0;
    std::vector<int> path;
    const Found found = dfs(removed_from(truth), truth, path, search);
    plan.states = states_;
    if (stop.should_stop()) {
      plan.stopped = true;
      return plan;
    }
    if (found == Found::kYes) {
      plan.choice = path.front();
      plan.collapse_free = true;
      plan.note = "an order of " + std::to_string(path.size()) + " removals without a collapse";
      return plan;
    }
    if (found == Found::kNo) plan.collapse_free = false;
    return least_bad(truth, std::move(plan), found, stop);
  }

 private:
  struct Rollout {
    bool safe = false;
    bool stopped = false;
    double peak = 0.0;  // the largest dU of another box during the rollout (as far as it ran)
    Scene after;
  };

  // Reads `truth`'s boxes as the base's minus those removed: the search's states stay valid.
  bool same_poses(const Scene& truth) const {
    for (const Box& b : truth.boxes) {
      const Box* was = base_->find(b.id);
      if (!was || (was->position - b.position).norm() > 5e-3) return false;
    }
    return true;
  }

  std::vector<int> removed_from(const Scene& truth) const {
    std::vector<int> removed;
    for (const Box& b : base_->boxes)
      if (!truth.find(b.id)) removed.push_back(b.id);
    return removed;
  }

  Scene subset(const std::vector<int>& removed) const {
    Scene s = *base_;
    std::erase_if(s.boxes, [&](const Box& b) {
      return std::binary_search(removed.begin(), removed.end(), b.id);
    });
    return s;
  }

  bool goal_met(const std::vector<int>& removed) const {
    if (goal_.task == Task::kRetrieve && goal_.target)
      return std::binary_search(removed.begin(), removed.end(), *goal_.target);
    return removed.size() == base_->boxes.size();
  }

  // The candidates in the order the search tries them: the statics' rank, then the highest.
  std::vector<int> candidates(const Scene& state, const StopCondition& stop) const {
    ObserveOptions full;
    auto observed = observe(state, full);
    std::vector<int> ids;
    if (!observed) return ids;
    const Selection s = statics_->rank(*observed, stop);
    std::vector<Rank> ranks = s.ranks;
    std::sort(ranks.begin(), ranks.end(), [&](const Rank& a, const Rank& b) {
      if (a.rank != b.rank) return a.rank < b.rank;
      return observed->find(a.id)->box.position.z() > observed->find(b.id)->box.position.z();
    });
    std::vector<int> allowed = planning::observed_ids(*observed);
    if (goal_.task == Task::kRetrieve && goal_.target && state.find(*goal_.target)) {
      allowed = planning::resting_on(*observed, *goal_.target);
      if (allowed.empty()) allowed = {*goal_.target};
    }
    for (const Rank& r : ranks)
      if (std::find(allowed.begin(), allowed.end(), r.id) != allowed.end()) ids.push_back(r.id);
    return ids;
  }

  // A rollout of the search, counted against its budget: none left is a stop, as time out is.
  Rollout searched_rollout(const Scene& state, int id, const StopCondition& stop) {
    if (p_.rollouts > 0 && rollouts_run_ >= p_.rollouts) return {false, true, 0.0, {}};
    ++rollouts_run_;
    return rollout(state, id, p_.early_stop, stop);
  }

  Rollout rollout(const Scene& state, int id, bool early_stop, const StopCondition& stop) const {
    planning::RemovalRollout r =
        planning::removal_rollout(state, id, physics_, early_stop ? kCollapseDU : INFINITY, stop);
    return {!r.stopped && r.peak <= kCollapseDU, r.stopped, r.peak, std::move(r.after)};
  }

  Found dfs(const std::vector<int>& removed, const Scene& state, std::vector<int>& path,
            const StopCondition& stop) {
    if (goal_met(removed)) return Found::kYes;
    if (p_.subset_states && dead_.count(removed)) return Found::kNo;
    ++states_;
    bool undecided = false;
    for (int id : candidates(state, stop)) {
      if (stop.should_stop()) return Found::kUndecided;
      std::vector<int> next = removed;
      next.insert(std::upper_bound(next.begin(), next.end(), id), id);
      bool safe = false;
      Scene after;
      if (p_.subset_states) {
        auto it = rollouts_.find({removed, id});
        if (it == rollouts_.end()) {
          const Rollout r = searched_rollout(state, id, stop);
          if (r.stopped) return Found::kUndecided;
          it = rollouts_.emplace(std::make_pair(removed, id), r.safe).first;
        }
        safe = it->second;
        if (safe) after = subset(next);
      } else {
        Rollout r = searched_rollout(state, id, stop);
        if (r.stopped) return Found::kUndecided;
        safe = r.safe;
        after = std::move(r.after);
      }
      if (!safe) continue;
      const Found f = dfs(next, after, path, stop);
      if (f == Found::kYes) {
        path.insert(path.begin(), id);
        return f;
      }
      undecided |= f == Found::kUndecided;
    }
    if (undecided) return Found::kUndecided;
    if (p_.subset_states) dead_.insert(removed);
    return Found::kNo;
  }

  Plan least_bad(const Scene& truth, Plan plan, Found found, const StopCondition& stop) const {
    double best = INFINITY;
    for (int id : candidates(truth, stop)) {
      const Rollout r = rollout(truth, id, false, stop);
      if (r.stopped) {
        plan.stopped = true;
        plan.choice.reset();
        return plan;
      }
      plan.ranks.push_back({id, r.peak, true});
      if (r.peak < best || (r.peak == best && plan.choice && id < *plan.choice))
        best = r.peak, plan.choice = id;
    }
    plan.safe = best <= kCollapseDU;
    plan.note =
        std::string(found == Found::kNo ? "no order without a collapse exists"
                                        : "no order without a collapse found within its budget") +
        "; took the removal that moves the others least";
    return plan;
  }

  OracleParams p_;
  PhysicsParams physics_;
  std::unique_ptr<Selector> statics_;
  Goal goal_;
  int states_ = 0;
  int rollouts_run_ = 0;       // of this step's search
  std::optional<Scene> base_;  // the truth the states are subsets of
  std::map<std::pair<std::vector<int>, int>, bool> rollouts_;  // (state, removal) -> safe
  std::set<std::vector<int>> dead_;                            // states from which no order exists
};

}  // namespace

void register_oracle(PlannerRegistry& registry) {
  PlannerTraits traits;
  traits.uses_truth = true;
  traits.simulates = true;
  traits.searches = true;
  (void)registry.add(
      {"oracle",
       "reads the truth: depth-first search, in the truth engine, for an order in which no "
       "removal moves a box by more than 1 J; none found, the gentlest removal (a floor, not a "
       "robot's planner)",
       traits,
       {{"seconds", "search time per step before it is called undecided", 20.0, 0.01, 3600.0},
        {"rollouts",
         "search rollouts per step before it is called undecided (0: no bound but seconds; a "
         "bound here repeats on every machine, a time does not)",
         0, 0, 1e7, ParamType::kInteger},
        {"subset_states",
         "1: a state is the set of boxes removed, posed as first seen, dead states remembered; 0: "
         "re-simulate every order from the pile its rollouts left",
         1, 0, 1, ParamType::kBoolean},
        {"early_stop", "1: a rollout ends once a box has moved more than 1 J (same verdicts)", 1, 0,
         1, ParamType::kBoolean}},
       "",
       [](const ParamValues& p, const SelectorChoice&,
          const PlannerContext& context) -> Result<std::unique_ptr<Planner>> {
         auto statics = default_registry().create("sea", {}, {context.physics});
         if (!statics) return Error{statics.error()};
         return std::unique_ptr<Planner>(std::make_unique<Oracle>(
             OracleParams{p.at("seconds"), static_cast<int>(p.at("rollouts")),
                          p.at("subset_states") != 0.0, p.at("early_stop") != 0.0},
             context.physics, std::move(statics).value()));
       }});
}

}  // namespace adom
