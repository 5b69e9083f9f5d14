// SPDX-License-Identifier: Apache-2.0
#pragma once
// Object selectors: given an Observation, rank every observed box's removability and choose
// one (or refuse). A selector is a small class behind this interface, registered by name in a
// SelectorRegistry (selector_registry.h).

#include <Eigen/Core>
#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "adom/observation.h"
#include "adom/params.h"
#include "adom/stop.h"

namespace adom {

struct Rank {
  int id = 0;
  double rank = 0.0;
  bool exact = true;  // false: a lower bound (DBA stopped a rollout that could no longer win)
  // A class compared before the rank: only boxes of the lowest tier present can win (okba's
  // occlusion risk, docs/selectors.md). 0 for every box of the paper's selectors.
  int tier = 0;
  // Among tied ranks the lowest wins (compared in order), then the lowest id.
  std::array<double, 3> tie_break{};
};

struct Selection {
  std::optional<int> selected;               // empty: no safe option (or stopped)
  std::vector<Rank> ranks;                   // one per observed box, in observation order
  std::optional<Eigen::Vector3d> direction;  // suggested unit removal direction (KBA)
  double seconds = 0.0;  // wall time of rank(), measured by the registry's wrapper
  bool stopped = false;  // the StopCondition fired before the selection finished
};

/// A selector by name with the parameters a user gave (the registry fills in the rest).
struct SelectorChoice {
  std::string name;
  ParamValues params;
};

class Selector {
 public:
  virtual ~Selector() = default;
  virtual std::string name() const = 0;
  /// Ranks every observed box and chooses one. Ties go to the lowest tie_break, then id.
  virtual Selection rank(const Observation& observation, const StopCondition& stop) const = 0;
};

/// Ranks within a relative 1e-9 (absolute below 1), or within `resolution`, are tied: simulated
/// ranks of mirror-image boxes differ in their last bits.
bool ranks_tied(double a, double b, double resolution = 0.0);

/// Picks the best-ranked box of the lowest tier: highest rank when `higher_is_better`, else
/// lowest; among the ranks tied with the best, the lowest tie_break, then the lowest id. Ignores
/// inexact ranks (they cannot win).
std::optional<int> best_of(const std::vector<Rank>& ranks, bool higher_is_better,
                           double resolution = 0.0);

}  // namespace adom
