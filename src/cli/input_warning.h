// SPDX-License-Identifier: Apache-2.0
#pragma once
// A scene given on the command line that does not stand as it is: a warning, and the result's
// inputAtRest false; refused (exit 2) under the global --strict.

#include <spdlog/spdlog.h>

#include "adom/input_check.h"
#include "cli/bad_input.h"

namespace adom::cli {

/// Whether the input is at rest; throws BadInput when it is not and `strict` is set.
inline bool accept_input(const InputCheck& check, bool strict) {
  if (check.at_rest()) return true;
  if (strict) throw BadInput{check.problem() + " (refused under --strict)"};
  spdlog::warn("{}; what follows counts that motion too (--strict refuses such a scene)",
               check.problem());
  return false;
}

}  // namespace adom::cli
