// SPDX-License-Identifier: Apache-2.0
// `greedy`: each step, the selector's choice on what is observed now (the clear loop the paper's
// one-step selectors imply). When the selector refuses while boxes remain, the least loaded box
// is taken and the step says so: a refusal is not an answer while a box can be removed.

#include "adom/planner.h"
#include "planners/planner_selector.h"
#include "planners/support_graph.h"

namespace adom {
namespace {

class Greedy final : public Planner {
 public:
  explicit Greedy(std::unique_ptr<Selector> selector) : selector_(std::move(selector)) {}
  std::string name() const override { return "greedy"; }

  Plan next(const PlanInput& in, const StopCondition& stop) override {
    const Selection s = selector_->rank(in.observation, stop);
    Plan plan;
    plan.ranks = s.ranks;
    plan.direction = s.direction;
    plan.stopped = s.stopped;
    if (s.stopped || in.observation.boxes.empty()) return plan;
    if (s.selected) {
      plan.choice = s.selected;
      plan.note = selector_->name() + "'s choice";
      return plan;
    }
    plan.choice = planning::least_loaded(in.observation, planning::observed_ids(in.observation));
    plan.direction.reset();
    plan.safe = false;
    plan.note = selector_->name() + " found no safe option among " +
                std::to_string(in.observation.boxes.size()) + " boxes; took the least loaded";
    return plan;
  }

 private:
  std::unique_ptr<Selector> selector_;
};

}  // namespace

void register_greedy(PlannerRegistry& registry) {
  PlannerTraits traits;
  traits.uses_selector = true;
  (void)registry.add(
      {"greedy",
       "each step, the selector's choice on the current observation (one removal deep); when it "
       "refuses, the least loaded box",
       traits,
       {},
       "kba",
       [](const ParamValues&, const SelectorChoice& selector,
          const PlannerContext& context) -> Result<std::unique_ptr<Planner>> {
         auto made = planning::make_selector(selector, context);
         if (!made) return Error{made.error()};
         return std::unique_ptr<Planner>(std::make_unique<Greedy>(std::move(made).value()));
       }});
}

}  // namespace adom
