// SPDX-License-Identifier: Apache-2.0
#include "adom/params.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <sstream>

#include "adom/quote.h"

namespace adom {
namespace {

std::string number(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

}  // namespace

const char* to_string(ParamType type) {
  switch (type) {
    case ParamType::kReal:
      return "real";
    case ParamType::kInteger:
      return "integer";
    case ParamType::kBoolean:
      return "boolean";
  }
  return "?";
}

Result<ParamValues> complete_params(const std::vector<ParamSpec>& specs, const ParamValues& values,
                                    const std::string& owner) {
  ParamValues complete;
  for (const ParamSpec& p : specs) complete[p.name] = p.default_value;
  for (const auto& entry : values) {
    const std::string& key = entry.first;
    const double value = entry.second;
    auto spec =
        std::find_if(specs.begin(), specs.end(), [&](const ParamSpec& p) { return p.name == key; });
    if (spec == specs.end()) {
      std::string known;
      for (const ParamSpec& p : specs) known += (known.empty() ? "" : ", ") + p.name;
      return Error{owner + " has no parameter " + quoted(key) +
                   (known.empty() ? std::string(" (it has none)") : " (known: " + known + ")")};
    }
    if (!std::isfinite(value) || value < spec->min || value > spec->max)
      return Error{"parameter " + quoted(key) + " of " + owner + " must be in [" +
                   number(spec->min) + ", " + number(spec->max) + "], not " + number(value)};
    if (spec->type != ParamType::kReal && value != std::floor(value))
      return Error{"parameter " + quoted(key) + " of " + owner + " is " + to_string(spec->type) +
                   (spec->type == ParamType::kBoolean ? " (0 or 1)" : "") + ", not " +
                   number(value)};
    complete[key] = value;
  }
  return complete;
}

Result<bool> parse_param(const std::string& text, ParamValues& values) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    return Error{"a parameter is key=value, not " + quoted(text)};
  const std::string key = text.substr(0, eq), value = text.substr(eq + 1);
  double v = 0.0;
  const auto [end, ec] = std::from_chars(value.data(), value.data() + value.size(), v);
  if (ec != std::errc() || end != value.data() + value.size())
    return Error{"parameter " + quoted(key) + " needs a number, not " + quoted(value)};
  values[key] = v;
  return true;
}

}  // namespace adom
