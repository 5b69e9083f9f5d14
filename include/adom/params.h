// SPDX-License-Identifier: Apache-2.0
#pragma once
// Named numeric parameters with defaults and ranges: what selectors and physics engines declare,
// and what `--param` / `--physics KEY=VALUE` and the server's requests set.

#include <map>
#include <string>
#include <vector>

#include "adom/result.h"

namespace adom {

/// What values a parameter takes: any real in range, whole numbers, or 0/1.
enum class ParamType { kReal, kInteger, kBoolean };
const char* to_string(ParamType type);

/// A tunable number with its default, admissible range and type.
struct ParamSpec {
  std::string name;
  std::string description;
  double default_value;
  double min, max;
  ParamType type = ParamType::kReal;
};

using ParamValues = std::map<std::string, double>;

/// `values` over the defaults of `specs`: unknown names and values outside their range are
/// errors that name `owner` (e.g. "selector 'dba'", "engine 'mujoco'").
Result<ParamValues> complete_params(const std::vector<ParamSpec>& specs, const ParamValues& values,
                                    const std::string& owner);

/// Parses "key=value" into `values`; the error names the bad text.
Result<bool> parse_param(const std::string& text, ParamValues& values);

}  // namespace adom
