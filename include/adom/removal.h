// SPDX-License-Identifier: Apache-2.0
#pragma once
// Removing one box the way a robot lifting it clear would: instantly, touching nothing else,
// then letting the rest settle; with a second hand, holding another box in place meanwhile.

#include <string>

#include "adom/metrics.h"
#include "adom/physics.h"
#include "adom/result.h"

namespace adom {

/// A second hand's part in a removal: it holds box `id` where it is (fixed in the world) while
/// the lifted box leaves and the rest settle; then it lifts the held box too or, with `release`,
/// lets it go and the rest settle again (docs/two-hands.md).
struct Hold {
  int id = 0;            // 0: no second hand
  bool release = false;  // let go of the held box afterwards instead of lifting it
};

struct Removal {
  int removed = 0;
  int held = 0;           // the box the second hand held (0: none): lifted too unless released
  bool released = false;  // the held box was let go and stays in `after`
  bool rest = false;  // the remaining boxes came to rest within max_time and passed certify_rest
  RestCertificate
      certificate;  // the independent check of that rest (not run when the settle did not rest)
  double settle_time = 0.0;  // simulated s (with a hold: of both settles)
  bool stopped = false;      // the stop condition or the monitor ended it: not a result
  // Of every box in `after` (the released box too) between `pile` and `after`.
  Disturbance disturbance;
  Scene after;
  // collapse (the boxes moving), settle (the rest criterion's hold), certify (when it ran); a
  // hold's first part comes first as "held collapse", "held settle", "held certify".
  std::vector<PhysicsPhase> phases;
};

/// Why `hold` cannot go with lifting `id` from `pile` ("" when it can): the lifted box itself,
/// a box not in the pile, a negative id. The same sentence on every path (CLI, server, tasks).
std::string invalid_hold_reason(const Scene& pile, int id, const Hold& hold);
/// The sentence for a held box's id given as `id` <= 0 (where 0 cannot mean "no hold").
std::string bad_held_id(int id);

/// Fails when `id` is not a box of `pile`. The monitor sees the settle and then the certifying
/// simulation; `stop` reaches into both (a stopped removal is not at rest).
Result<Removal> remove_box(const Scene& pile, int id, const PhysicsParams& params,
                           const SettleMonitor& monitor = {}, const StopCondition& stop = {});

/// The same with a second hand (hold.id 0: exactly remove_box). The held part must come to rest
/// and pass its certificate (held still) before the held box is lifted or released; when it does
/// not, the removal ends there, not at rest, with the held box where it was in `after`. Fails on
/// invalid_hold_reason.
Result<Removal> remove_box(const Scene& pile, int id, const Hold& hold, const PhysicsParams& params,
                           const SettleMonitor& monitor = {}, const StopCondition& stop = {});

}  // namespace adom
