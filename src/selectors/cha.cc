// SPDX-License-Identifier: Apache-2.0
// Centroid-Height Algorithm (paper III-A): remove the observed box whose centroid is highest.

#include "adom/selector_registry.h"

namespace adom {
namespace {

class Cha final : public Selector {
 public:
  std::string name() const override { return "cha"; }
  Selection rank(const Observation& obs, const StopCondition&) const override {
    Selection s;
    for (const ObservedBox& b : obs.boxes) s.ranks.push_back({b.box.id, b.box.position.z(), true});
    s.selected = best_of(s.ranks, /*higher_is_better=*/true);
    return s;
  }
};

}  // namespace

void register_cha(SelectorRegistry& registry) {
  (void)registry.add(
      {"cha",
       "Centroid-Height: the box with the highest centroid (rank: z, m)",
       {},
       [](const ParamValues&, const SelectorContext&) { return std::make_unique<Cha>(); },
       true,
       "m"});
}

}  // namespace adom
