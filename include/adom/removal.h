// SPDX-License-Identifier: Apache-2.0
#pragma once
// Removing one box the way a robot lifting it clear would: instantly, touching nothing else,
// then letting the rest settle.

#include "adom/metrics.h"
#include "adom/physics.h"
#include "adom/result.h"

namespace adom {

struct Removal {
  int removed = 0;
  bool rest = false;  // the remaining boxes came to rest within max_time and passed certify_rest
  RestCertificate
      certificate;  // the independent check of that rest (not run when the settle did not rest)
  double settle_time = 0.0;  // simulated s
  bool stopped = false;      // the stop condition or the monitor ended it: not a result
  Disturbance disturbance;
  Scene after;
  // collapse (the boxes moving), settle (the rest criterion's hold), certify (when it ran)
  std::vector<PhysicsPhase> phases;
};

/// Fails when `id` is not a box of `pile`. The monitor sees the settle and then the certifying
/// simulation; `stop` reaches into both (a stopped removal is not at rest).
Result<Removal> remove_box(const Scene& pile, int id, const PhysicsParams& params,
                           const SettleMonitor& monitor = {}, const StopCondition& stop = {});

}  // namespace adom
