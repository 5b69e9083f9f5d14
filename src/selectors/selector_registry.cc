// SPDX-License-Identifier: Apache-2.0
#include "adom/selector_registry.h"

#include "adom/quote.h"

#include <algorithm>
#include <cmath>

namespace adom {

bool ranks_tied(double a, double b, double resolution) {
  return std::abs(a - b) <= std::max(resolution, 1e-9 * std::max({1.0, std::abs(a), std::abs(b)}));
}

std::optional<int> best_of(const std::vector<Rank>& ranks, bool higher_is_better, double resolution) {
  // Best value first, then the lowest id among the ranks tied with it: a rule that does not
  // depend on the order of the ranks.
  const Rank* top = nullptr;
  for (const Rank& r : ranks)
    if (r.exact && (!top || (higher_is_better ? r.rank > top->rank : r.rank < top->rank))) top = &r;
  if (!top) return std::nullopt;
  int id = top->id;
  for (const Rank& r : ranks)
    if (r.exact && r.id < id && ranks_tied(r.rank, top->rank, resolution)) id = r.id;
  return id;
}

Result<std::unique_ptr<Selector>> SelectorRegistry::create(const std::string& name,
                                                           const ParamValues& values,
                                                           const SelectorContext& context) const {
  const SelectorInfo* info = find(name);
  if (!info) return Error{"unknown selector " + quoted(name) + " (known: " + names() + ")"};
  if (!info->make) return Error{"selector '" + name + "' has no factory"};
  auto complete = complete_params(info->params, values, "selector " + quoted(name));
  if (!complete) return Error{complete.error()};
  if (auto e = context.physics.invalid_reason(); !e.empty()) return Error{e};
  return info->make(*complete, context);
}

SelectorRegistry& default_registry() {
  static SelectorRegistry* registry = [] {
    auto* r = new SelectorRegistry;
    register_builtin_selectors(*r);
    return r;
  }();
  return *registry;
}

}  // namespace adom
