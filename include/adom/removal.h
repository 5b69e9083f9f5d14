#pragma once
// Removing one box the way a robot lifting it clear would: instantly, touching nothing else,
// then letting the rest settle.

#include "adom/metrics.h"
#include "adom/physics.h"
#include "adom/result.h"

namespace adom {

struct Removal {
  int removed = 0;
  bool rest = false;        // the remaining boxes came to rest within max_time
  double settle_time = 0.0; // simulated s
  Disturbance disturbance;
  Scene after;
};

/// Fails when `id` is not a box of `pile`.
Result<Removal> remove_box(const Scene& pile, int id, const PhysicsParams& params,
                           const SettleMonitor& monitor = {});

}  // namespace adom
