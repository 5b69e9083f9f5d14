// SPDX-License-Identifier: Apache-2.0
#pragma once
// The help of the perception flags `adom select` and `adom experiment` share, written once so
// that the two commands describe the same option the same way.

namespace adom::cli {

inline constexpr const char* kRefinePosesHelp =
    "perceived knowledge: push perceived boxes out of each other and lower them onto what lies "
    "just below before reasoning (docs/unknown-space.md)";
inline constexpr const char* kUncertaintyPixelsHelp =
    "perceived knowledge: a box seen by n marker pixels may lie up to 3 plane rms + half its "
    "diagonal times min(1, N/n) from its perceived pose, and contacts within that are kept as "
    "uncertain; 0 takes poses as exact (docs/unknown-space.md)";

}  // namespace adom::cli
