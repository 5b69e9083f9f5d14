// SPDX-License-Identifier: Apache-2.0
#pragma once
// MuJoCo 2.2.2's box-box collider can return, beside a pair's true contacts, a phantom one whose
// depth is about a box's width (upstream google-deepmind/mujoco#3476, fixed after 3.11; Debian
// ships 2.2.2). Its solver then throws the boxes apart at tens of m/s. The guard wraps the
// collider and drops any contact deeper than the two boxes overlap along that contact's own
// normal, which no real contact of two convex bodies can be; every other contact is returned
// untouched, so scenes without a phantom simulate bit for bit as before.

namespace adom::mujoco {

/// Installs the guard in MuJoCo's (process-wide) collision table; idempotent, thread-safe.
void guard_box_box_collider();

/// Phantom contacts dropped in this process so far (for tests and the debug log).
long phantom_contacts_dropped();

}  // namespace adom::mujoco
