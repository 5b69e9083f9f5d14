#include "adom/selector_registry.h"

#include <algorithm>
#include <charconv>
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

Result<bool> SelectorRegistry::add(SelectorInfo info) {
  if (info.name.empty() || !info.make) return Error{"a selector needs a name and a factory"};
  if (find(info.name)) return Error{"a selector named '" + info.name + "' is already registered"};
  infos_.push_back(std::move(info));
  return true;
}

const SelectorInfo* SelectorRegistry::find(const std::string& name) const {
  auto it = std::find_if(infos_.begin(), infos_.end(), [&](const SelectorInfo& i) { return i.name == name; });
  return it == infos_.end() ? nullptr : &*it;
}

Result<std::unique_ptr<Selector>> SelectorRegistry::create(const std::string& name,
                                                           const ParamValues& values) const {
  const SelectorInfo* info = find(name);
  if (!info) {
    std::string known;
    for (const SelectorInfo& i : infos_) known += (known.empty() ? "" : ", ") + i.name;
    return Error{"unknown selector '" + name + "' (known: " + known + ")"};
  }
  ParamValues complete;
  for (const ParamSpec& p : info->params) complete[p.name] = p.default_value;
  for (const auto& entry : values) {
    const std::string& key = entry.first;
    const double value = entry.second;
    auto spec = std::find_if(info->params.begin(), info->params.end(),
                             [&](const ParamSpec& p) { return p.name == key; });
    if (spec == info->params.end())
      return Error{"selector '" + name + "' has no parameter '" + key + "'"};
    if (!std::isfinite(value) || value < spec->min || value > spec->max)
      return Error{"parameter '" + key + "' of '" + name + "' must be in [" +
                   std::to_string(spec->min) + ", " + std::to_string(spec->max) + "]"};
    complete[key] = value;
  }
  return info->make(complete);
}

SelectorRegistry& default_registry() {
  static SelectorRegistry* registry = [] {
    auto* r = new SelectorRegistry;
    register_builtin_selectors(*r);
    return r;
  }();
  return *registry;
}

Result<bool> parse_param(const std::string& text, ParamValues& values) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0) return Error{"a parameter is key=value, not '" + text + "'"};
  const std::string key = text.substr(0, eq), value = text.substr(eq + 1);
  double v = 0.0;
  const auto [end, ec] = std::from_chars(value.data(), value.data() + value.size(), v);
  if (ec != std::errc() || end != value.data() + value.size())
    return Error{"parameter '" + key + "' needs a number, not '" + value + "'"};
  values[key] = v;
  return true;
}

}  // namespace adom
