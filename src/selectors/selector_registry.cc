// SPDX-License-Identifier: Apache-2.0
#include "adom/selector_registry.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "adom/quote.h"

namespace adom {

bool ranks_tied(double a, double b, double resolution) {
  return std::abs(a - b) <= std::max(resolution, 1e-9 * std::max({1.0, std::abs(a), std::abs(b)}));
}

std::optional<int> best_of(const std::vector<Rank>& ranks, bool higher_is_better,
                           double resolution) {
  // Best value first, then the lowest tie_break (lexicographically) and id among the ranks
  // tied with it: a rule that does not depend on the order of the ranks.
  const Rank* top = nullptr;
  for (const Rank& r : ranks)
    if (r.exact &&
        (!top || r.tier < top->tier ||
         (r.tier == top->tier && (higher_is_better ? r.rank > top->rank : r.rank < top->rank))))
      top = &r;
  if (!top) return std::nullopt;
  const Rank* pick = nullptr;
  for (const Rank& r : ranks)
    if (r.exact && r.tier == top->tier && ranks_tied(r.rank, top->rank, resolution) &&
        (!pick || r.tie_break < pick->tie_break ||
         (r.tie_break == pick->tie_break && r.id < pick->id)))
      pick = &r;
  return pick->id;
}

namespace {

// Every selector, built-in or plug-in, is timed the same way: the wall time of its rank().
class Timed final : public Selector {
 public:
  explicit Timed(std::unique_ptr<Selector> inner) : inner_(std::move(inner)) {}
  std::string name() const override { return inner_->name(); }
  Selection rank(const Observation& observation, const StopCondition& stop) const override {
    const auto start = std::chrono::steady_clock::now();
    Selection s = inner_->rank(observation, stop);
    s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return s;
  }

 private:
  std::unique_ptr<Selector> inner_;
};

}  // namespace

Result<std::unique_ptr<Selector>> SelectorRegistry::create(const std::string& name,
                                                           const ParamValues& values,
                                                           const SelectorContext& context) const {
  const SelectorInfo* info = find(name);
  if (!info)
    return Error{"unknown selector " + quoted(name) + " (known: " + names() +
                 "; a plug-in's selectors are known once --plugin-dir loads it)"};
  if (!info->make) return Error{"selector '" + name + "' has no factory"};
  auto complete = complete_params(info->params, values, "selector " + quoted(name));
  if (!complete) return Error{complete.error()};
  if (auto e = context.physics.invalid_reason(); !e.empty()) return Error{e};
  std::unique_ptr<Selector> made = info->make(*complete, context);
  if (!made) return Error{"selector " + quoted(name) + "'s factory made nothing"};
  return std::unique_ptr<Selector>(std::make_unique<Timed>(std::move(made)));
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
