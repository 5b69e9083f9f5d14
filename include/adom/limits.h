// SPDX-License-Identifier: Apache-2.0
#pragma once
// The limits every front end and engine agree on, declared once (docs/limits.md). The CLI, the
// server and the generator check them before any work and name them in their refusal, so the
// same input is refused the same way wherever it enters.

namespace adom {

/// Boxes in a scene or a generated pile. Every engine simulates this many within its memory
/// bound (mujoco: about 900 of its 1024 MiB at 12 contacts per box; 300 boxes would need 8 GiB),
/// and a simbody generation of it takes minutes, not hours.
inline constexpr int kMaxBoxes = 100;
/// Boxes perceived knowledge tells apart: each carries one of the marker palette's colours
/// (markers.h), so a scene with more boxes is refused in perceived knowledge, with this number.
inline constexpr int kMaxPerceivedBoxes = 30;
/// Walls (planes) in a scene: the generator uses 4.
inline constexpr int kMaxWalls = 64;
/// Bytes of a file adom reads whole (scenes, recordings, calibrations, results): checked before
/// it is allocated. A 100-box scene is about 50 KB, a removal's pose recording tens of MB.
inline constexpr long kMaxFileBytes = 64L << 20;
/// Cells of an unknown space's region (its grid holds a byte a cell): the region of a 2 m pile at
/// the finest resolution, 5 mm, is about this size. Over it an observation is refused up front.
inline constexpr long kMaxUnknownCells = 1L << 26;
/// Cells the perceived unknown space's OctoMap may hold (about 27 bytes each: some 230 MiB): the
/// region's cells at its resolution, whatever the frames' noise or the cameras' number.
inline constexpr long kMaxOccupancyCells = 1L << 23;

}  // namespace adom
