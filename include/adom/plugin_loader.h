// SPDX-License-Identifier: Apache-2.0
#pragma once
// Plug-ins: shared libraries exporting adom_register_selectors or adom_register_planners
// (adom/plugin.h), or adom_register_rig_drivers (adom/rig_drivers.h), or several.

#include <string>

#include "adom/result.h"
#include "adom/rig_drivers.h"
#include "adom/selector_registry.h"

namespace adom {

/// dlopens every *.so in `dir` (in name order) and lets each register its selectors, planners
/// (into default_planner_registry()) and drivers.
/// Returns the number loaded; fails on the first library that cannot be loaded, has neither entry
/// point, or registers nothing valid, naming it.
Result<int> load_plugins(const std::string& dir, SelectorRegistry& registry, RigDrivers& drivers);

}  // namespace adom
