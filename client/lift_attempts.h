// SPDX-License-Identifier: Apache-2.0
#pragma once
// The clearing loop's recovery policy (docs/hardware.md, "Clearing"): when the arm refuses a
// lift, what to try next. The selected box along the selector's direction, then straight up;
// then the next-ranked boxes straight up, best first: at most `attempts` lifts a step.

#include <optional>
#include <vector>

#include "adom/v1/results.pb.h"

namespace adom::client {

struct LiftAttempt {
  int id = 0;
  std::optional<v1::Vec3> approach;  // absent: straight up
  int choice = 1;                    // 1 for the selected box, 2 for the next-ranked, ...
};

/// The attempts for one step, in order. Boxes the selector ranks as having no way out (a rank
/// <= 0 where higher wins: KBA's no free direction) are not tried; where the lower rank wins
/// every box may be.
std::vector<LiftAttempt> lift_attempts(const v1::SelectResult& selection, bool higher_wins,
                                       int attempts);

}  // namespace adom::client
