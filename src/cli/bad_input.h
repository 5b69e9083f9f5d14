// SPDX-License-Identifier: Apache-2.0
#pragma once
// How the CLI's commands report bad input: thrown, caught once in main, exit code 2.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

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

/// An x,y,z option (empty: not given); `flag` names it in the error.
inline std::optional<Eigen::Vector3d> vector_option(const std::vector<double>& v,
                                                    const char* flag) {
  if (v.empty()) return std::nullopt;
  if (v.size() != 3) throw BadInput{std::string(flag) + " takes x,y,z"};
  return Eigen::Vector3d(v[0], v[1], v[2]);
}

}  // namespace adom::cli
