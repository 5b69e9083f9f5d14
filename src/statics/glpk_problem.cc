// SPDX-License-Identifier: Apache-2.0
#include "statics/glpk_problem.h"

namespace adom::statics {
namespace {
thread_local int live_problems = 0;
}  // namespace

glp_prob* new_problem() {
  ++live_problems;
  return glp_create_prob();
}

void delete_problem(glp_prob* lp) {
  glp_delete_prob(lp);
  if (--live_problems == 0) glp_free_env();
}

}  // namespace adom::statics
