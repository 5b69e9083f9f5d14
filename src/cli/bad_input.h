// SPDX-License-Identifier: Apache-2.0
#pragma once
// How the CLI's commands report bad input: thrown, caught once in main, exit code 2.

#include <string>

#include "adom/result.h"

namespace adom::cli {

struct BadInput {
  std::string message;
};

template <class T>
T need(Result<T> r) {
  if (!r) throw BadInput{r.error()};
  return std::move(r).value();
}

}  // namespace adom::cli
