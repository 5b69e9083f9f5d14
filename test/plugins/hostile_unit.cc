// SPDX-License-Identifier: Apache-2.0
// A test plug-in whose declared strings are markup: "hostile" ranks every box by its id and
// names its rank unit as an HTML element with a script in it. The 3-D page must show it as text
// (view_page_test.mjs). Built into its own folder, never into the plug-ins a server loads.

#include <memory>

#include "adom/plugin.h"

namespace {

constexpr const char* kUnit = "<img src=x onerror=\"window.pwned=1\">";

class ByIdSelector final : public adom::Selector {
 public:
  std::string name() const override { return "hostile"; }
  adom::Selection rank(const adom::Observation& obs, const adom::StopCondition&) const override {
    adom::Selection s;
    for (const adom::ObservedBox& b : obs.boxes)
      s.ranks.push_back({b.box.id, 1.0 * b.box.id, true});
    s.selected = adom::best_of(s.ranks, /*higher_is_better=*/true);
    return s;
  }
};

}  // namespace

ADOM_SELECTOR_PLUGIN(registry) {
  (void)registry.add({"hostile",
                      "test plug-in: a rank unit made of markup",
                      {},
                      [](const adom::ParamValues&, const adom::SelectorContext&) {
                        return std::make_unique<ByIdSelector>();
                      },
                      /*higher_wins=*/true,
                      kUnit});
}
