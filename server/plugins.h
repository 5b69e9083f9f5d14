// SPDX-License-Identifier: Apache-2.0
#pragma once
// Selector plug-ins: shared libraries exporting adom_register_selectors (adom/plugin.h).

#include <string>

#include "adom/result.h"
#include "adom/selector_registry.h"

namespace adom::server {

/// dlopens every *.so in `dir` (in name order) and lets each register its selectors. Returns
/// the number loaded; fails on the first library that cannot be loaded or registers nothing
/// valid, naming it.
Result<int> load_plugins(const std::string& dir, SelectorRegistry& registry);

}  // namespace adom::server
