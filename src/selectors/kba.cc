// Kinematics-Based Algorithm (paper III-C): rank a box by the area of its spherical polygon of
// free translation directions; a box with a contact normal pointing up carries something and
// ranks 0; refuse when every rank is 0.

#include "adom/selector_registry.h"
#include "selectors/spherical_polygon.h"
#include "selectors/timer.h"

namespace adom {
namespace {

class Kba final : public Selector {
 public:
  explicit Kba(double up_tolerance) : up_tolerance_(up_tolerance) {}
  std::string name() const override { return "kba"; }

  Selection rank(const Observation& obs, const StopCondition&) const override {
    Stopwatch clock;
    Selection s;
    std::vector<std::optional<Eigen::Vector3d>> directions;
    std::vector<Eigen::Vector3d> normals;
    for (const ObservedBox& b : obs.boxes) {
      normals.clear();
      bool carries = false;
      for (const Contact& c : b.contacts) {
        normals.push_back(c.normal);
        carries |= c.normal.z() > up_tolerance_;
      }
      const kba::FreeDirections free = carries ? kba::FreeDirections{} : kba::free_directions(normals);
      s.ranks.push_back({b.box.id, free.area, true});
      directions.push_back(free.centroid);
    }
    const std::optional<int> best = best_of(s.ranks, /*higher_is_better=*/true);
    for (size_t i = 0; i < s.ranks.size(); ++i)
      if (best && s.ranks[i].id == *best && s.ranks[i].rank > 0.0) {
        s.selected = best;
        s.direction = directions[i];
      }
    s.seconds = clock.seconds();
    return s;
  }

 private:
  double up_tolerance_;
};

}  // namespace

void register_kba(SelectorRegistry& registry) {
  (void)registry.add(
      {"kba",
       "Kinematics-Based: the box with the largest spherical polygon of free translation "
       "directions (rank: sr in [0, 2 pi]); refuses when every rank is 0",
       {{"up_tolerance", "a contact normal with z above this means the box carries something (rank 0)",
         0.05, 0.0, 1.0}},
       [](const ParamValues& p) { return std::make_unique<Kba>(p.at("up_tolerance")); }});
}

}  // namespace adom
