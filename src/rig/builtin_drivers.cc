// SPDX-License-Identifier: Apache-2.0
#include "adom/pile.h"
#include "adom/rig_drivers.h"

namespace adom {

// No built-in camera here: the server's recorded frames go through RecordedRig, which confines
// them to --recordings-dir; a camera driver taking any path from a client would not.
RigDrivers builtin_rig_drivers() {
  RigDrivers d;
  (void)d.arms.add(
      {"replay", "an arm for recorded frames: every removal succeeds",
       [](const DriverSettings&) -> Result<std::unique_ptr<Arm>> { return replay_arm(); }});
  return d;
}

}  // namespace adom
