// SPDX-License-Identifier: Apache-2.0
// `retrieve`: free the target by removing only what rests on it. While something observed rests
// on the target (directly or through others), take the selector's best-ranked of those boxes;
// once nothing does, take the target. A target not (yet) observed: the selector's choice among
// all boxes, since each removal may reveal it. docs/planners.md.

#include "adom/planner.h"
#include "planners/planner_selector.h"
#include "planners/support_graph.h"

namespace adom {
namespace {

class Retrieve final : public Planner {
 public:
  Retrieve(std::unique_ptr<Selector> selector, bool higher_wins)
      : selector_(std::move(selector)), higher_wins_(higher_wins) {}
  std::string name() const override { return "retrieve"; }

  Plan next(const PlanInput& in, const StopCondition& stop) override {
    Plan plan;
    const Observation& obs = in.observation;
    if (obs.boxes.empty()) return plan;
    const std::optional<int> target = in.goal.target;
    if (target && obs.find(*target)) {
      const std::vector<int> above = planning::resting_on(obs, *target);
      if (above.empty()) {
        plan.choice = target;
        plan.note = "nothing observed rests on the target";
        return plan;
      }
      return best_among(obs, above, stop, "of the boxes resting on the target");
    }
    return best_among(obs, planning::observed_ids(obs), stop,
                      target ? "the target is not observed" : "no target");
  }

 private:
  Plan best_among(const Observation& obs, const std::vector<int>& candidates,
                  const StopCondition& stop, const std::string& why) const {
    const Selection s = selector_->rank(obs, stop);
    Plan plan;
    plan.ranks = s.ranks;
    plan.stopped = s.stopped;
    if (s.stopped) return plan;
    std::vector<Rank> ranks;
    for (const Rank& r : s.ranks)
      if (std::find(candidates.begin(), candidates.end(), r.id) != candidates.end())
        ranks.push_back(r);
    // A selector that refuses (every rank 0 for KBA) has no best: its ranks still order.
    plan.choice = best_of(ranks, higher_wins_);
    if (plan.choice && s.selected == plan.choice) plan.direction = s.direction;
    if (plan.choice && (higher_wins_ ? find_rank(ranks, *plan.choice) > 0.0 : true)) {
      plan.note = selector_->name() + "'s best " + why;
      return plan;
    }
    plan.choice = planning::least_loaded(obs, candidates);
    plan.safe = false;
    plan.note = selector_->name() + " found no safe option " + why + "; took the least loaded";
    return plan;
  }

  static double find_rank(const std::vector<Rank>& ranks, int id) {
    for (const Rank& r : ranks)
      if (r.id == id) return r.rank;
    return 0.0;
  }

  std::unique_ptr<Selector> selector_;
  bool higher_wins_;
};

}  // namespace

void register_retrieve(PlannerRegistry& registry) {
  PlannerTraits traits;
  traits.uses_selector = true;
  (void)registry.add(
      {"retrieve",
       "retrieval: removes only the boxes resting on the target (the selector's best of them "
       "first), then the target; the target unseen: the selector's choice",
       traits,
       {},
       // okba, not osea: on the 200 task piles it frees the target as often and disturbs the
       // others less in partial and perceived knowledge (docs/results/tasks).
       "okba",
       [](const ParamValues&, const SelectorChoice& selector,
          const PlannerContext& context) -> Result<std::unique_ptr<Planner>> {
         auto made = planning::make_selector(selector, context);
         if (!made) return Error{made.error()};
         const bool higher = default_registry().find(selector.name)->higher_wins;
         return std::unique_ptr<Planner>(
             std::make_unique<Retrieve>(std::move(made).value(), higher));
       }});
}

}  // namespace adom
