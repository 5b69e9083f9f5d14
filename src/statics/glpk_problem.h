// SPDX-License-Identifier: Apache-2.0
#pragma once
// GLPK problems that free the thread's environment with the last of them. GLPK keeps an
// environment per thread (thread-local in Debian's build) and frees it only when asked, which
// frees every problem of the thread: it is asked when the thread's last problem goes (server
// threads come and go; their environments must not leak).

#include <glpk.h>

namespace adom::statics {

glp_prob* new_problem();
void delete_problem(glp_prob* lp);

}  // namespace adom::statics
