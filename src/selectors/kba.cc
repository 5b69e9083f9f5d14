// SPDX-License-Identifier: Apache-2.0
// Kinematics-Based Algorithm (paper III-C): rank a box by the area of its spherical polygon of
// free translation directions; a box with a contact normal pointing up carries something and
// ranks 0; refuse when every rank is 0.

#include "adom/selector_registry.h"
#include "selectors/spherical_polygon.h"

namespace adom {
namespace {

class Kba final : public Selector {
 public:
  Kba(double up_tolerance, bool assume_support)
      : up_tolerance_(up_tolerance), assume_support_(assume_support) {}
  std::string name() const override { return "kba"; }

  Selection rank(const Observation& obs, const StopCondition&) const override {
    Selection s;
    std::vector<std::optional<Eigen::Vector3d>> directions;
    std::vector<Eigen::Vector3d> normals;
    for (const ObservedBox& b : obs.boxes) {
      normals.clear();
      bool carries = false, supported = false;
      for (const Contact& c : b.contacts) {
        normals.push_back(c.normal);
        carries |= c.normal.z() > up_tolerance_;
        supported |= c.normal.z() < -up_tolerance_;
      }
      // A box at rest rests on something: with every support hidden, assume one below it.
      if (assume_support_ && !supported) normals.push_back(-Eigen::Vector3d::UnitZ());
      const kba::FreeDirections free =
          carries ? kba::FreeDirections{} : kba::free_directions(normals);
      s.ranks.push_back({b.box.id, free.area, true});
      directions.push_back(free.centroid);
    }
    const std::optional<int> best = best_of(s.ranks, /*higher_is_better=*/true);
    for (size_t i = 0; i < s.ranks.size(); ++i)
      if (best && s.ranks[i].id == *best && s.ranks[i].rank > 0.0) {
        s.selected = best;
        s.direction = directions[i];
      }
    return s;
  }

 private:
  double up_tolerance_;
  bool assume_support_;
};

}  // namespace

void register_kba(SelectorRegistry& registry) {
  (void)registry.add(
      {"kba",
       "Kinematics-Based: the box with the largest spherical polygon of free translation "
       "directions (rank: sr in [0, 2 pi]); refuses when every rank is 0",
       {{"up_tolerance",
         "a contact normal with z above this means the box carries something (rank 0)", 0.05, 0.0,
         1.0},
        {"assume_support",
         "1: a box with no known downward contact (its support hidden) is taken to rest on one "
         "below; 0: no",
         1, 0, 1, ParamType::kBoolean}},
       [](const ParamValues& p, const SelectorContext&) {
         return std::make_unique<Kba>(p.at("up_tolerance"), p.at("assume_support") != 0.0);
       },
       true,
       "sr"});
}

}  // namespace adom
