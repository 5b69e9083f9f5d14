// SPDX-License-Identifier: Apache-2.0
#pragma once
// What a pile looks like, in the figures that say whether two ways of making piles draw the same
// distribution (issue 33: hand-off piles against piles dropped in Simbody): its size, its height,
// how many bodies each box touches, how many boxes rest on more than one box, how many lean, and
// whether the statics check finds a box nothing can hold.
// docs/generator.md, "Comparing pile sets".

#include <string>
#include <vector>

#include "adom/result.h"
#include "adom/scene.h"

namespace adom {

/// A box leans when its axis nearest the vertical is more than this off it.
inline constexpr double kLeanDegrees = 10.0;
/// A touched box supports this one when the contact normal (from this box towards it) points down
/// by more than this (z component below -kSupportNormalZ): 0.5 is within 60 deg of straight down.
inline constexpr double kSupportNormalZ = 0.5;

struct PileStatistics {
  double boxes = 0;               // a set's mean need not be whole
  double height = 0.0;            // m, the highest corner
  double contacts_per_box = 0.0;  // distinct bodies (boxes, ground, walls) each box touches
  double on_several_boxes = 0.0;  // share of boxes supported by two boxes or more
  double leaning = 0.0;           // share of boxes tilted more than kLeanDegrees
  /// 1 when the static input check (check_input) finds a box that what it touches cannot hold,
  /// else 0: over a set, the share of piles it flags, though each was certified at rest.
  double unbalanced = 0.0;
};

PileStatistics pile_statistics(const Scene& scene);

/// One set of piles (a folder of scene files): its piles' mean of each statistic and the
/// standard error of that mean (the between-pile spread over the square root of their number).
struct PileSetStatistics {
  std::string name;
  int piles = 0;
  PileStatistics mean, standard_error;
};

PileSetStatistics pile_set_statistics(std::string name, const std::vector<Scene>& piles);

/// Every `*.json` scene in `folder` (an experiment's `piles/`, or `adom generate`'s outputs), in
/// name order; a file that is not a valid scene is an error naming it.
Result<std::vector<Scene>> load_pile_folder(const std::string& folder);

}  // namespace adom
