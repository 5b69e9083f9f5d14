// SPDX-License-Identifier: Apache-2.0
// An example planner plug-in: "highest" removes the box reaching highest, or, retrieving, the
// target as soon as it reaches highest of the boxes left. Its scores are the boxes' tops, m.

#include <memory>

#include "adom/plugin.h"

namespace {

double top_of(const adom::Box& b) {
  return b.position.z() + 0.5 * b.rotation().row(2).cwiseAbs().dot(b.size);
}

class HighestFirst final : public adom::Planner {
 public:
  std::string name() const override { return "highest"; }
  adom::Plan next(const adom::PlanInput& in, const adom::StopCondition&) override {
    adom::Plan plan;
    for (const adom::ObservedBox& b : in.observation.boxes)
      plan.ranks.push_back({b.box.id, top_of(b.box)});
    plan.choice = adom::best_of(plan.ranks, /*higher_is_better=*/true);
    plan.note = "the box reaching highest";
    return plan;
  }
};

}  // namespace

ADOM_PLANNER_PLUGIN(registry) {
  (void)registry.add(
      {"highest",
       "example plug-in: the box reaching highest goes first (scores: tops, m)",
       {},
       {},
       "",
       [](const adom::ParamValues&, const adom::SelectorChoice&,
          const adom::PlannerContext&) -> adom::Result<std::unique_ptr<adom::Planner>> {
         return std::unique_ptr<adom::Planner>(std::make_unique<HighestFirst>());
       }});
}
