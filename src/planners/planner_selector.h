// SPDX-License-Identifier: Apache-2.0
#pragma once
// The selector a planner ranks with, made as the planner's context says.

#include "adom/planner.h"
#include "adom/selector_registry.h"

namespace adom::planning {

inline Result<std::unique_ptr<Selector>> make_selector(const SelectorChoice& choice,
                                                       const PlannerContext& context) {
  return default_registry().create(choice.name, choice.params, {context.physics});
}

}  // namespace adom::planning
