// SPDX-License-Identifier: Apache-2.0
// An example selector plug-in: "top" removes the box whose highest corner is highest (a robot
// clearing a pile from the top down). Rank: the height of the box's highest corner, m.

#include <algorithm>
#include <memory>

#include "adom/plugin.h"

namespace {

class TopFirst final : public adom::Selector {
 public:
  std::string name() const override { return "top"; }
  adom::Selection rank(const adom::Observation& obs, const adom::StopCondition&) const override {
    adom::Selection s;
    for (const adom::ObservedBox& b : obs.boxes) {
      const Eigen::Matrix3d r = b.box.orientation.toRotationMatrix();
      // Highest corner: centroid z plus the half-extents projected on z.
      const double top = b.box.position.z() + 0.5 * (r.row(2).cwiseAbs().dot(b.box.size));
      s.ranks.push_back({b.box.id, top, true});
    }
    s.selected = adom::best_of(s.ranks, /*higher_is_better=*/true);
    return s;
  }
};

}  // namespace

ADOM_SELECTOR_PLUGIN(registry) {
  (void)registry.add({"top",
                      "example plug-in: the box reaching highest goes first (rank: its top, m)",
                      {},
                      [](const adom::ParamValues&, const adom::SelectorContext&) {
                        return std::make_unique<TopFirst>();
                      },
                      /*higher_wins=*/true,
                      "m"});
}
