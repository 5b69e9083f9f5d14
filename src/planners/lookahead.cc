// SPDX-License-Identifier: Apache-2.0
// `lookahead`: a beam search over removal orders on what is observed, never the truth. A state is
// the set of observed boxes removed so far: while every removal is safe the others stay where they
// were, so the state's observation is the first one without those boxes. Each state is scored
// once by the selector (its ranks of every remaining box: an unheld load in N for sea/osea, a
// predicted disturbance in J for dba); a move is safe when its rank is exact and at most
// `safe_rank`. An order is worse the more unsafe moves it predicts, then (retrieval) the more
// removals it needs, then, move by move, the further down the selector's own preference its moves
// are, then the more its unsafe moves' ranks sum to. The `width` best orders of each length are
// extended, `depth` removals deep, or until nothing observed is left to move; an order ending in a
// state with no safe move counts one more unsafe move (a dead end).
//
// Statics cannot see a pile tip over, so with `verify` (on measured poses, not perceived ones) the
// moves of the best order that the selector calls safe are simulated on the observed boxes (a
// rollout in the pile's engine, as DBA does, ended once a box has moved kCollapseDU); a move the
// rollout finds unsafe is marked so and the search runs again on the same scores, until the best
// order's moves all verify. The first move of the best order is the choice, unless (`now`, with
// rollouts) the order puts off an unsafe removal that moves the others `now` times less if made
// at once; the task asks again after it, on the new observation. With two hands (the task's
// `hands` 2), where no first move is safe (simulated, where rollouts run), held removals are
// simulated on the observed boxes (the lifted box in the selector's preference, each box it
// touches held, highest first; `holds` of them at most) and the first that moves no box 1 J is
// taken (docs/two-hands.md).
// docs/planners.md.

#include <algorithm>
#include <map>
#include <tuple>

#include "adom/planner.h"
#include "adom/task.h"
#include "planners/planner_selector.h"
#include "planners/removal_rollout.h"
#include "planners/support_graph.h"

namespace adom {
namespace {

struct LookaheadParams {
  int depth = 3;
  int width = 4;
  double safe_rank = 1.0;
  int verify = 1;   // 0: never, 1: where the observed poses are measured exactly, 2: always
  double now = 10;  // with rollouts: take now a deferred unsafe removal this many times gentler
  int holds = 16;   // two hands: held removals simulated at most a step
};

using Ids = std::vector<int>;

struct Order {
  Ids moves;    // in removal order
  Ids removed;  // the same ids, ascending: the state
  int unsafe = 0;
  double unsafe_cost = 0.0;  // the unsafe moves' ranks, summed
  Ids positions;             // each move's place in its state's preference order (0: first)
  bool done = false;         // the goal is met
  int estimate = 0;          // retrieval: removals this order needs at least
};

// Orders compare by this, lowest best. Among orders as safe as each other the selector's own
// preference decides, move by move, so that lookahead chooses as its selector does until that
// choice leads to an unsafe move within its depth.
auto key(const Order& o) {
  return std::tie(o.unsafe, o.estimate, o.positions, o.unsafe_cost, o.moves);
}

Ids with(Ids ids, int id) {
  ids.insert(std::upper_bound(ids.begin(), ids.end(), id), id);
  return ids;
}

class Lookahead final : public Planner {
 public:
  Lookahead(std::unique_ptr<Selector> selector, LookaheadParams p, PhysicsParams physics)
      : selector_(std::move(selector)), p_(p), physics_(std::move(physics)) {}
  std::string name() const override { return "lookahead"; }

  Plan next(const PlanInput& in, const StopCondition& stop) override {
    states_.clear();
    verified_.clear();
    Plan plan;
    if (in.observation.boxes.empty()) return plan;
    first_ = &in.observation;
    goal_ = in.goal;
    // Perceived poses are off by millimetres, and boxes that overlap or float a little spring
    // apart or drop in a rollout (DBA's perceived rows, docs/results): there rollouts would call
    // every move unsafe, so by default only measured poses are simulated.
    const bool simulate =
        p_.verify == 2 || (p_.verify == 1 && in.observation.knowledge != Knowledge::kPerceived);
    std::optional<Order> best;
    std::map<int, double> root_peaks;  // the first move's rollouts, once simulated
    // Each round verifies the best order, or marks one more move by its rollout: bounded.
    for (;;) {
      best = search(stop);
      if (stop.should_stop()) return stopped(plan);
      if (!best) {  // no observed box the goal lets it move: say so, as a choice of nothing
        plan.note = "no observed box to move towards the goal";
        return plan;
      }
      if (!simulate) break;
      if (!verify(*best, stop)) {
        if (stop.should_stop()) return stopped(plan);
        continue;
      }
      // Statics may call a move unsafe that stands when simulated: before an unsafe first move
      // is taken, every first move is simulated and the search runs again on what they showed.
      if (!root_peaks.empty() ||
          safe(*state({}, stop), *find_rank(*state({}, stop), best->moves.front())))
        break;
      root_peaks = simulate_first_moves(stop);
      if (stop.should_stop()) return stopped(plan);
    }
    const State& root = *state({}, stop);
    plan.ranks = root.selection.ranks;
    plan.states = static_cast<int>(states_.size());
    plan.choice = best->moves.front();
    plan.safe = safe(root, *find_rank(root, *plan.choice));
    plan.note = "best of the orders " + std::to_string(best->moves.size()) +
                " removals deep: " + std::to_string(best->unsafe) + " unsafe predicted";
    if (!plan.safe && !root_peaks.empty()) {
      // No first move is safe even simulated: the one that moved the others least, as DBA would.
      plan.choice = std::min_element(root_peaks.begin(), root_peaks.end(), [](auto& a, auto& b) {
                      return a.second < b.second;
                    })->first;
      plan.note = "no safe removal, simulated: took the one that moves the others least";
    }
    if (simulate && p_.now > 0.0 && plan.safe) {
      if (const auto deferred = gentler_now(*best, stop)) {
        plan.choice = deferred->first;
        plan.safe = deferred->second <= kCollapseDU;
        plan.note =
            "the best order defers an unsafe removal: taken now, where it moves the "
            "others far less";
      }
      if (stop.should_stop()) return stopped(plan);
    }
    if (best->done && best->unsafe == 0) plan.collapse_free = true;
    // A hold is simulated on perceived poses too: they may spring apart and make a hold look
    // unsafe (then the lift goes ahead as with one hand), not make an unsafe one look safe.
    if (in.hands == 2 && !plan.safe) {
      if (const auto held = safe_hold(stop)) {
        plan.choice = held->first;
        plan.hold = held->second;
        plan.safe = true;
        plan.note = "no safe lift, simulated: holding box " + std::to_string(plan.hold) +
                    " while it comes off moves no box 1 J";
      }
      if (stop.should_stop()) return stopped(plan);
    }
    return plan;
  }

 private:
  struct State {
    Ids removed;
    Observation observation;
    Selection selection;
  };

  std::optional<Order> search(const StopCondition& stop) {
    std::vector<Order> beam{Order{}};
    std::vector<Order> ended;  // goal met
    for (int d = 0; d < p_.depth && !beam.empty(); ++d) {
      std::map<Ids, Order> children;
      for (const Order& o : beam) {
        const State* s = state(o.removed, stop);
        if (!s) return std::nullopt;
        const Ids preference = preference_of(*s);
        bool extended = false;
        for (const Rank& r : s->selection.ranks) {
          if (!relevant(*s, r.id)) continue;
          extended = true;
          const int place = static_cast<int>(std::find(preference.begin(), preference.end(), r.id) -
                                             preference.begin());
          Order c = extend(o, *s, r, place);
          auto [it, fresh] = children.try_emplace(c.removed, c);
          if (!fresh && key(c) < key(it->second)) it->second = c;
        }
        // Nothing seen is left to move (a retrieval whose target is out of sight behind what
        // was seen): the order is as deep as observation lets a search go, a leaf, not lost.
        if (!extended && !o.moves.empty()) ended.push_back(o);
      }
      std::vector<Order> sorted;
      for (auto& [removed, o] : children) sorted.push_back(std::move(o));
      std::sort(sorted.begin(), sorted.end(),
                [&](const Order& a, const Order& b) { return key(a) < key(b); });
      beam.clear();
      for (Order& o : sorted) {
        if (o.done)
          ended.push_back(std::move(o));
        else if (static_cast<int>(beam.size()) < p_.width)
          beam.push_back(std::move(o));
      }
    }
    for (Order& o : beam) {  // a dead end costs one more unsafe removal at least
      const State* s = state(o.removed, stop);
      if (!s) return std::nullopt;
      const bool any_safe =
          std::any_of(s->selection.ranks.begin(), s->selection.ranks.end(),
                      [&](const Rank& r) { return relevant(*s, r.id) && safe(*s, r); });
      if (!any_safe && !s->observation.boxes.empty()) ++o.unsafe;
    }
    ended.insert(ended.end(), beam.begin(), beam.end());
    if (ended.empty()) return std::nullopt;
    return *std::min_element(ended.begin(), ended.end(),
                             [&](const Order& a, const Order& b) { return key(a) < key(b); });
  }

  // Simulates the best order's moves the selector calls safe, in order; false when one is not.
  bool verify(const Order& order, const StopCondition& stop) {
    Ids removed;
    for (int id : order.moves) {
      const State* s = state(removed, stop);
      if (!s) return false;
      if (!verified_.count({removed, id}) && safe(*s, *find_rank(*s, id))) {
        const bool ok = rollout_safe(*s, id, stop);
        if (stop.should_stop()) return false;
        verified_[{removed, id}] = ok;
        if (!ok) return false;
      }
      removed = with(removed, id);
    }
    return true;
  }

  // The best order's first unsafe move, if it is not its first: the box and its peak were it
  // removed now, when that is `now` times below its peak where the order puts it. Safe moves
  // before it leave that box in the pile, so it comes off later at the latter price (pile 142 of
  // the task results: 2.4 J now, 530 J after two safe removals). The margin is there because a
  // box taken early changes what comes after, which neither peak sees (docs/planners.md).
  std::optional<std::pair<int, double>> gentler_now(const Order& best, const StopCondition& stop) {
    Ids removed;
    for (int id : best.moves) {
      const State* s = state(removed, stop);
      if (!s) return std::nullopt;
      if (!safe(*s, *find_rank(*s, id))) {
        if (removed.empty()) return std::nullopt;
        const double later = rollout_peak(*s, id, INFINITY, stop);
        if (stop.should_stop() || later <= kCollapseDU) return std::nullopt;
        const double now = rollout_peak(*state({}, stop), id, later, stop);
        if (stop.should_stop() || now * p_.now >= later) return std::nullopt;
        return std::pair{id, now};
      }
      removed = with(removed, id);
    }
    return std::nullopt;
  }

  // The first held removal from the first state whose rollout (the box held, the other lifted,
  // then the held one lifted) moves no box more than kCollapseDU: (lifted, held).
  std::optional<std::pair<int, int>> safe_hold(const StopCondition& stop) const {
    const State& root = states_.at({});
    const Scene scene = root.observation.as_scene();
    int tried = 0;
    for (int id : preference_of(root)) {
      if (!relevant(root, id)) continue;
      for (int hold : planning::touching(root.observation, id)) {
        if (tried++ >= p_.holds) return std::nullopt;
        const double peak =
            planning::held_rollout(scene, id, hold, physics_, kCollapseDU, stop).peak;
        if (stop.should_stop()) return std::nullopt;
        if (peak <= kCollapseDU) return std::pair{id, hold};
      }
    }
    return std::nullopt;
  }

  bool rollout_safe(const State& s, int id, const StopCondition& stop) const {
    return rollout_peak(s, id, kCollapseDU, stop) <= kCollapseDU;
  }

  // The largest dU of another observed box while the state settles without `id`; the rollout
  // ends once it passes `bound` (then it is a lower bound above `bound`).
  double rollout_peak(const State& s, int id, double bound, const StopCondition& stop) const {
    return planning::removal_rollout(s.observation.as_scene(), id, physics_, bound, stop).peak;
  }

  // Every relevant first move simulated (each rollout ends once it is worse than both 1 J and the
  // best so far): their peaks, and each one's safety recorded for the search.
  std::map<int, double> simulate_first_moves(const StopCondition& stop) {
    const State& root = *state({}, stop);
    std::map<int, double> peaks;
    double best = INFINITY;
    for (int id : preference_of(root)) {
      if (!relevant(root, id)) continue;
      const double peak = rollout_peak(root, id, std::max(kCollapseDU, best), stop);
      if (stop.should_stop()) return peaks;
      peaks[id] = peak;
      best = std::min(best, peak);
      verified_[{Ids{}, id}] = peak <= kCollapseDU;
    }
    return peaks;
  }

  const State* state(const Ids& removed, const StopCondition& stop) {
    auto it = states_.find(removed);
    if (it == states_.end()) {
      State s{removed, planning::without_boxes(*first_, removed), {}};
      s.selection = selector_->rank(s.observation, stop);
      if (s.selection.stopped) return nullptr;
      it = states_.emplace(removed, std::move(s)).first;
    }
    return &it->second;
  }

  // A simulated move is what its rollout showed; any other, what the selector predicts.
  bool safe(const State& s, const Rank& r) const {
    auto v = verified_.find({s.removed, r.id});
    if (v != verified_.end()) return v->second;
    return r.exact && r.rank <= p_.safe_rank;
  }

  static const Rank* find_rank(const State& s, int id) {
    for (const Rank& r : s.selection.ranks)
      if (r.id == id) return &r;
    return nullptr;
  }

  // The selector's order of preference, the order best_of picks in: safe first; among safe ranks
  // (all within the safe bound, so tied) the occlusion tier, its tie-break (the area of free
  // directions for sea, the unseen mass for okba), the rank, the id; among unsafe ones the tier,
  // the rank, the tie-break, the id.
  Ids preference_of(const State& s) const {
    std::vector<Rank> ranks = s.selection.ranks;
    std::sort(ranks.begin(), ranks.end(), [&](const Rank& a, const Rank& b) {
      const bool sa = safe(s, a), sb = safe(s, b);
      if (sa != sb) return sa;
      if (!sa)
        return std::tie(a.tier, a.rank, a.tie_break, a.id) <
               std::tie(b.tier, b.rank, b.tie_break, b.id);
      return std::tie(a.tier, a.tie_break, a.rank, a.id) <
             std::tie(b.tier, b.tie_break, b.rank, b.id);
    });
    Ids ids;
    for (const Rank& r : ranks) ids.push_back(r.id);
    return ids;
  }

  // Retrieval moves only what rests on an observed target, or the target once nothing does.
  bool relevant(const State& s, int id) const {
    if (goal_.task != Task::kRetrieve || !goal_.target || !s.observation.find(*goal_.target))
      return true;
    const Ids above = planning::resting_on(s.observation, *goal_.target);
    if (above.empty()) return id == *goal_.target;
    return std::find(above.begin(), above.end(), id) != above.end();
  }

  Order extend(const Order& o, const State& s, const Rank& r, int place) const {
    Order c = o;
    c.moves.push_back(r.id);
    c.removed = with(c.removed, r.id);
    c.positions.push_back(place);
    if (!safe(s, r)) {
      ++c.unsafe;
      c.unsafe_cost += r.exact ? r.rank : std::max(r.rank, p_.safe_rank);
    }
    const bool retrieve = goal_.task == Task::kRetrieve && goal_.target;
    c.done = retrieve ? r.id == *goal_.target : c.removed.size() == first_->boxes.size();
    c.estimate = static_cast<int>(c.moves.size());
    if (retrieve && !c.done && first_->find(*goal_.target))
      c.estimate +=
          1 + static_cast<int>(
                  planning::resting_on(planning::without_boxes(*first_, c.removed), *goal_.target)
                      .size());
    return c;
  }

  static Plan stopped(Plan plan) {
    plan.stopped = true;
    plan.choice.reset();
    return plan;
  }

  std::unique_ptr<Selector> selector_;
  LookaheadParams p_;
  PhysicsParams physics_;
  // Of the current call:
  const Observation* first_ = nullptr;
  Goal goal_;
  std::map<Ids, State> states_;                   // removed ids -> the scored state
  std::map<std::pair<Ids, int>, bool> verified_;  // (state, move) -> its rollout was safe
};

}  // namespace

void register_lookahead(PlannerRegistry& registry) {
  PlannerTraits traits;
  traits.uses_selector = true;
  traits.searches = true;
  traits.simulates = true;
  traits.hands = 2;
  (void)registry.add(
      {"lookahead",
       "beam search over removal orders on the observed boxes, each state scored by the selector "
       "(sea/osea: statics, dba: rollouts) and the best order's moves checked by rollouts on the "
       "observed boxes; fewest unsafe removals first, then the selector's preference",
       traits,
       {{"depth", "removals looked ahead", 3, 1, 12, ParamType::kInteger},
        {"width", "orders kept at each depth", 4, 1, 64, ParamType::kInteger},
        {"safe_rank", "a move is safe when its rank (J or N) is at most this", 1.0, 0.0, 1e6},
        {"verify",
         "simulate the best order's moves on the observed boxes and search again when one moves "
         "a box more than 1 J: 0 never (the selector's scores only), 1 unless the poses are "
         "perceived, 2 always",
         1, 0, 2, ParamType::kInteger},
        {"now",
         "with rollouts, when the best order defers an unsafe removal behind safe ones, simulate "
         "that removal now and where the order puts it, and take it now if it moves the others "
         "this many times less (0: never)",
         10, 0, 1e6},
        {"holds",
         "with two hands (a task's hands 2), held removals simulated at most a step where no "
         "lift is safe",
         16, 0, 1000, ParamType::kInteger}},
       "osea",
       [](const ParamValues& p, const SelectorChoice& choice,
          const PlannerContext& context) -> Result<std::unique_ptr<Planner>> {
         const SelectorInfo* info = default_registry().find(choice.name);
         if (info->higher_wins || (info->rank_unit != "J" && info->rank_unit != "N"))
           return Error{
               "planner 'lookahead' scores states with a selector whose lowest rank wins "
               "and is a disturbance (J) or an unheld load (N), such as dba, sea or osea; "
               "'" +
               choice.name + "' ranks in " +
               (info->rank_unit.empty() ? "no unit" : info->rank_unit)};
         SelectorChoice selector = choice;
         // Every rank must be exact for a move's safety to be known: DBA's shortcut bounds are not.
         for (const ParamSpec& s : info->params)
           if (s.name == "shortcuts" && !selector.params.count("shortcuts"))
             selector.params["shortcuts"] = 0;
         auto made = planning::make_selector(selector, context);
         if (!made) return Error{made.error()};
         return std::unique_ptr<Planner>(std::make_unique<Lookahead>(
             std::move(made).value(),
             LookaheadParams{static_cast<int>(p.at("depth")), static_cast<int>(p.at("width")),
                             p.at("safe_rank"), static_cast<int>(p.at("verify")), p.at("now"),
                             static_cast<int>(p.at("holds"))},
             context.physics));
       }});
}

}  // namespace adom
