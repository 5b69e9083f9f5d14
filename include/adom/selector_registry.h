// SPDX-License-Identifier: Apache-2.0
#pragma once
// The one list of selectors that `adom selectors`, the server's ListSelectors and the plug-in
// loader read. Built-in selectors are added by register_builtin_selectors(); plug-ins call
// SelectorRegistry::add.

#include <functional>

#include "adom/physics.h"
#include "adom/registry.h"
#include "adom/selector.h"

namespace adom {

/// What a selector may use besides its own parameters: the physics a simulating selector (DBA)
/// runs its rollouts with, so they match the pile's own engine and settings.
struct SelectorContext {
  PhysicsParams physics;
};

struct SelectorInfo {
  std::string name;  // lower case, unique: "cha", "dba", "kba"
  std::string description;
  std::vector<ParamSpec> params;
  /// Makes the selector from complete, range-checked parameter values.
  std::function<std::unique_ptr<Selector>(const ParamValues&, const SelectorContext&)> make;
  bool higher_wins = true;  // whether the best rank is the highest (CHA, KBA) or lowest (DBA)
  std::string rank_unit;    // "m", "sr", "J"
};

class SelectorRegistry : public Registry<SelectorInfo> {
 public:
  /// Fills in defaults, rejects unknown names and out-of-range values (and invalid physics),
  /// then makes the selector.
  Result<std::unique_ptr<Selector>> create(const std::string& name, const ParamValues& values = {},
                                           const SelectorContext& context = {}) const;
};

/// Adds CHA, DBA and KBA.
void register_builtin_selectors(SelectorRegistry& registry);

/// A process-wide registry holding the built-in selectors.
SelectorRegistry& default_registry();

}  // namespace adom
