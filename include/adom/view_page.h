// SPDX-License-Identifier: Apache-2.0
#pragma once
// adom view: a self-contained HTML page showing a pile in 3-D (three.js, embedded, so that it
// opens offline from a file): orbit controls, box ids on hover, a selection's ranks as colours
// with a legend, the chosen box and its lift direction, the unknown space, and a removal played
// back from recorded poses. docs/view.md.

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "adom/scene.h"

namespace adom {

/// The boxes' poses at one instant of a recorded removal.
struct PoseFrame {
  double sim_time = 0.0;  // s since the removal began (a clearing: the step)
  std::vector<Box> boxes;
  // A clearing played back step by step: the boxes removed by then, and what the step did.
  std::vector<int> gone;
  std::string label;
};

/// A recorded removal (`adom remove --record-poses`, `adom-client watch --record-poses`).
struct RemovalPlayback {
  int removed = 0;
  Scene before;
  std::vector<PoseFrame> frames;
};

struct PageContent {
  Scene scene;        // as it stands (before the played-back removal)
  std::string title;  // shown in the corner and the window's title
  // A selection: every ranked box's rank (in `rank_unit`), the pick and its direction.
  std::map<int, double> ranks;
  std::string rank_unit;
  bool higher_wins = true;
  std::optional<int> selected;
  std::optional<Eigen::Vector3d> direction;
  // The unknown space's cells (centres) and their edge, m.
  std::vector<Eigen::Vector3d> unknown_cells;
  double unknown_resolution = 0.0;
  // A removal to play back: the box removed and the poses of the others over time; or a
  // clearing (`clearing`): one frame per step, each naming the boxes gone and the step.
  int removed = 0;
  std::vector<PoseFrame> frames;
  bool clearing = false;
};

/// The page, one HTML file of about 1 MB (three.js included).
std::string view_page(const PageContent& content);

}  // namespace adom
