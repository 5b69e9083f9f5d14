// SPDX-License-Identifier: Apache-2.0
// The one list of built-in selectors. A new selector is a new file with its register_*()
// function and one line here.

#include "adom/selector_registry.h"

namespace adom {

void register_cha(SelectorRegistry& registry);
void register_dba(SelectorRegistry& registry);
void register_kba(SelectorRegistry& registry);
void register_kbar(SelectorRegistry& registry);
void register_sea(SelectorRegistry& registry);

void register_builtin_selectors(SelectorRegistry& registry) {
  register_cha(registry);
  register_dba(registry);
  register_kba(registry);
  register_kbar(registry);
  register_sea(registry);
}

}  // namespace adom
