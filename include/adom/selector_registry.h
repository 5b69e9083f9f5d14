#pragma once
// The one list of selectors that `adom selectors`, the server's ListSelectors and the plug-in
// loader read. Built-in selectors are added by register_builtin_selectors(); plug-ins call
// SelectorRegistry::add.

#include <functional>

#include "adom/result.h"
#include "adom/selector.h"

namespace adom {

struct SelectorInfo {
  std::string name;         // lower case, unique: "cha", "dba", "kba"
  std::string description;
  std::vector<ParamSpec> params;
  /// Makes the selector from complete, range-checked parameter values.
  std::function<std::unique_ptr<Selector>(const ParamValues&)> make;
};

class SelectorRegistry {
 public:
  /// Fails when the name is taken or empty.
  Result<bool> add(SelectorInfo info);
  const SelectorInfo* find(const std::string& name) const;
  const std::vector<SelectorInfo>& list() const { return infos_; }
  /// Fills in defaults, rejects unknown names and out-of-range values, then makes the selector.
  Result<std::unique_ptr<Selector>> create(const std::string& name, const ParamValues& values = {}) const;

 private:
  std::vector<SelectorInfo> infos_;
};

/// Adds CHA, DBA and KBA.
void register_builtin_selectors(SelectorRegistry& registry);

/// A process-wide registry holding the built-in selectors.
SelectorRegistry& default_registry();

/// Parses "key=value" into `values`; the error names the bad text.
Result<bool> parse_param(const std::string& text, ParamValues& values);

}  // namespace adom
