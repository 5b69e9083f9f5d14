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
// With two hands (the task's `hands` 2), a state where no lift is safe also tries holds: each
// candidate lifted while a box it touches is held (highest first), then that box lifted too
// (docs/two-hands.md); states with a safe lift are searched as with one hand.
// When no order is found (none exists, or not within `seconds` or `rollouts`), the step takes the
// removal whose rollout moves the other boxes least. A wall-clock budget depends on the machine;
// a budget of rollouts does not, so with it the oracle's answers repeat bit for bit.
// docs/planners.md.

#include <algorithm>
#include <chrono>
#include <map>
#include <set>
#include <tuple>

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

// One step of an order: lift `id`, with `hold` held meanwhile and lifted after it (0: none).
struct Action {
  int id = 0;
  int hold = 0;
};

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
    if (hands_ != in.hands) {  // what was dead with one hand may live with two
      hands_ = in.hands;
      dead_.clear();
    }
    states_ = 0;
    rollouts_run_ = 0;
    std::vector<Action> path;
    const Found found = dfs(removed_from(truth), truth, path, search);
    plan.states = states_;
    if (stop.should_stop()) {
      plan.stopped = true;
      return plan;
    }
    if (found == Found::kYes) {
      plan.choice = path.front().id;
      plan.hold = path.front().hold;
      plan.collapse_free = true;
      plan.note = "an order of " + std::to_string(path.size()) + " removals without a collapse";
      if (plan.hold) plan.note += ", holding box " + std::to_string(plan.hold) + " first";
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
  Rollout searched_rollout(const Scene& state, Action a, const StopCondition& stop) {
    if (p_.rollouts > 0 && rollouts_run_ >= p_.rollouts) return {false, true, 0.0, {}};
    ++rollouts_run_;
    return rollout(state, a, p_.early_stop, stop);
  }

  Rollout rollout(const Scene& state, Action a, bool early_stop, const StopCondition& stop) const {
    const double bound = early_stop ? kCollapseDU : INFINITY;
    planning::RemovalRollout r =
        a.hold ? planning::held_rollout(state, a.id, a.hold, physics_, bound, stop)
               : planning::removal_rollout(state, a.id, physics_, bound, stop);
    return {!r.stopped && r.peak <= kCollapseDU, r.stopped, r.peak, std::move(r.after)};
  }

  // This step's actions at a state: the lifts, then (two hands, where no lift is safe) holds.
  std::vector<Action> holds(const Scene& state, const std::vector<int>& lifts) const {
    std::vector<Action> out;
    auto observed = observe(state, ObserveOptions{});
    if (!observed) return out;
    for (int id : lifts)
      for (int hold : planning::touching(*observed, id)) out.push_back({id, hold});
    return out;
  }

  Found dfs(const std::vector<int>& removed, const Scene& state, std::vector<Action>& path,
            const StopCondition& stop) {
    if (goal_met(removed)) return Found::kYes;
    if (p_.subset_states && dead_.count(removed)) return Found::kNo;
    ++states_;
    bool undecided = false, any_safe = false;
    const std::vector<int> lifts = candidates(state, stop);
    std::vector<Action> actions;
    for (int id : lifts) actions.push_back({id, 0});
    for (size_t k = 0; k < actions.size(); ++k) {
      const Action a = actions[k];
      if (stop.should_stop()) return Found::kUndecided;
      std::vector<int> next = with_removed(removed, a);
      bool safe = false;
      Scene after;
      if (p_.subset_states) {
        const auto key = std::make_tuple(removed, a.id, a.hold);
        auto it = rollouts_.find(key);
        if (it == rollouts_.end()) {
          const Rollout r = searched_rollout(state, a, stop);
          if (r.stopped) return Found::kUndecided;
          it = rollouts_.emplace(key, r.safe).first;
        }
        safe = it->second;
        if (safe) after = subset(next);
      } else {
        Rollout r = searched_rollout(state, a, stop);
        if (r.stopped) return Found::kUndecided;
        safe = r.safe;
        after = std::move(r.after);
      }
      any_safe |= safe;
      if (safe) {
        const Found f = dfs(next, after, path, stop);
        if (f == Found::kYes) {
          path.insert(path.begin(), a);
          return f;
        }
        undecided |= f == Found::kUndecided;
      }
      // Two hands: once every lift was tried and none was safe, the holds follow.
      if (k + 1 == lifts.size() && hands_ == 2 && !any_safe) {
        const std::vector<Action> held = holds(state, lifts);
        actions.insert(actions.end(), held.begin(), held.end());
      }
    }
    if (undecided) return Found::kUndecided;
    if (p_.subset_states) dead_.insert(removed);
    return Found::kNo;
  }

  static std::vector<int> with_removed(std::vector<int> removed, Action a) {
    for (int id : {a.id, a.hold})
      if (id) removed.insert(std::upper_bound(removed.begin(), removed.end(), id), id);
    return removed;
  }

  Plan least_bad(const Scene& truth, Plan plan, Found found, const StopCondition& stop) const {
    double best = INFINITY;
    const std::vector<int> lifts = candidates(truth, stop);
    for (int id : lifts) {
      const Rollout r = rollout(truth, {id, 0}, false, stop);
      if (r.stopped) {
        plan.stopped = true;
        plan.choice.reset();
        return plan;
      }
      plan.ranks.push_back({id, r.peak, true});
      if (r.peak < best || (r.peak == best && plan.choice && id < *plan.choice))
        best = r.peak, plan.choice = id;
    }
    // Two hands: a hold that is gentler still, each rollout ended once it is no better.
    if (hands_ == 2 && best > kCollapseDU)
      for (const Action a : holds(truth, lifts)) {
        const planning::RemovalRollout r =
            planning::held_rollout(truth, a.id, a.hold, physics_, best, stop);
        if (r.stopped && stop.should_stop()) {
          plan.stopped = true;
          plan.choice.reset();
          return plan;
        }
        if (r.peak < best) best = r.peak, plan.choice = a.id, plan.hold = a.hold;
      }
    plan.safe = best <= kCollapseDU;
    plan.note =
        std::string(found == Found::kNo ? "no order without a collapse exists"
                                        : "no order without a collapse found within its budget") +
        "; took the removal that moves the others least";
    if (plan.hold) plan.note += ", holding box " + std::to_string(plan.hold);
    return plan;
  }

  OracleParams p_;
  PhysicsParams physics_;
  std::unique_ptr<Selector> statics_;
  Goal goal_;
  int states_ = 0;
  int rollouts_run_ = 0;       // of this step's search
  std::optional<Scene> base_;  // the truth the states are subsets of
  int hands_ = 1;
  std::map<std::tuple<std::vector<int>, int, int>, bool> rollouts_;  // (state, lift, hold): safe
  std::set<std::vector<int>> dead_;  // states from which no order exists
};

}  // namespace

void register_oracle(PlannerRegistry& registry) {
  PlannerTraits traits;
  traits.uses_truth = true;
  traits.simulates = true;
  traits.searches = true;
  traits.hands = 2;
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
