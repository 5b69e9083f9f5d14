// SPDX-License-Identifier: Apache-2.0
// Kinematics-Based Algorithm (paper III-C): rank a box by the area of its spherical polygon of
// free translation directions; a box with a contact normal pointing up carries something and
// ranks 0; refuse when every rank is 0. Its occlusion-aware variant `okba` reads the unknown
// space too: a box held by hidden supports gets their normals instead of the assumed one below,
// and among boxes with (nearly) the same area the one that could carry the least unseen mass
// wins (docs/selectors.md).

#include <cmath>

#include "adom/selector_registry.h"
#include "selectors/spherical_polygon.h"

namespace adom {
namespace {

struct KbaOptions {
  double up_tolerance = 0.05;
  bool assume_support = true;
  bool occlusion = false;  // okba
  double tie_sr = 0.0;     // okba: areas closer than this (sr) are tied
};

class Kba final : public Selector {
 public:
  explicit Kba(KbaOptions options) : o_(options) {}
  std::string name() const override { return o_.occlusion ? "okba" : "kba"; }

  Selection rank(const Observation& obs, const StopCondition&) const override {
    Selection s;
    std::vector<std::optional<Eigen::Vector3d>> directions;
    for (const ObservedBox& b : obs.boxes) {
      const kba::FreeDirections free =
          kba::box_free_directions(b, o_.up_tolerance, o_.assume_support, o_.occlusion);
      Rank r{b.box.id, free.area, true};
      if (o_.occlusion) {
        r.tier = kba::occlusion_tier(b, free.area);
        // Within the tie margin the least unseen mass wins, and among equal masses (all of
        // them 0 where nothing is unknown) the larger area: okba then chooses as KBA does.
        r.tie_break = {b.carried_mass_bound, -free.area, 0.0};
      }
      s.ranks.push_back(r);
      directions.push_back(free.centroid);
    }
    kba::choose_free(s, directions, o_.tie_sr);
    return s;
  }

 private:
  KbaOptions o_;
};

std::vector<ParamSpec> kba_params(bool occlusion) {
  std::vector<ParamSpec> params = kba::free_direction_params();
  if (occlusion)
    params.push_back({"tie_sr",
                      "areas closer than this (sr) are tied; the tie goes to the box that could "
                      "carry the least unseen mass",
                      0.1, 0.0, 4 * M_PI});
  return params;
}

std::unique_ptr<Selector> make_kba(const ParamValues& p, bool occlusion) {
  KbaOptions o;
  o.up_tolerance = p.at("up_tolerance");
  o.assume_support = p.at("assume_support") != 0.0;
  o.occlusion = occlusion;
  if (occlusion) o.tie_sr = p.at("tie_sr");
  return std::make_unique<Kba>(o);
}

}  // namespace

namespace kba {

FreeDirections box_free_directions(const ObservedBox& b, double up_tolerance, bool assume_support,
                                   bool hidden_supports) {
  std::vector<Eigen::Vector3d> normals;
  bool carries = false, supported = false;
  auto add = [&](const Contact& c, bool seen) {
    normals.push_back(c.normal);
    // An inferred hidden support on a tilted side face has a normal pointing a little up, yet
    // it holds the box rather than rests on it: only one on an upper face (within 60 deg of up)
    // says something unseen lies on the box. Else a lone tilted box, its support unseen,
    // carried nothing and still ranked 0.
    carries |= c.normal.z() > (seen ? up_tolerance : 0.5);
    supported |= c.normal.z() < -up_tolerance;
  };
  for (const Contact& c : b.contacts) add(c, true);
  if (hidden_supports)
    for (const Contact& c : b.hidden_supports) add(c, false);
  // A box at rest rests on something: with every support hidden, assume one below it.
  if (assume_support && !supported) normals.push_back(-Eigen::Vector3d::UnitZ());
  return carries ? FreeDirections{} : free_directions(normals);
}

std::vector<ParamSpec> free_direction_params() {
  return {{"up_tolerance",
           "a contact normal with z above this means the box carries something (rank 0)", 0.05, 0.0,
           1.0},
          {"assume_support",
           "1: a box with no known downward contact (its support hidden) is taken to rest on one "
           "below; 0: no",
           1, 0, 1, ParamType::kBoolean}};
}

void choose_free(Selection& s, const std::vector<std::optional<Eigen::Vector3d>>& directions,
                 double resolution) {
  const std::optional<int> best = best_of(s.ranks, /*higher_is_better=*/true, resolution);
  for (size_t i = 0; i < s.ranks.size(); ++i)
    if (best && s.ranks[i].id == *best && s.ranks[i].rank > 0.0) {
      s.selected = best;
      s.direction = directions[i];
    }
}

double tie_area(double area) { return std::round(area * 1e6) * 1e-6; }

int occlusion_tier(const ObservedBox& box, double area) {
  if (area <= 0.0) return 3;
  return occlusion_risk(box);
}

}  // namespace kba

void register_kba(SelectorRegistry& registry) {
  (void)registry.add(
      {"kba",
       "Kinematics-Based: the box with the largest spherical polygon of free translation "
       "directions (rank: sr in [0, 2 pi]); refuses when every rank is 0",
       kba_params(false),
       [](const ParamValues& p, const SelectorContext&) { return make_kba(p, false); }, true,
       "sr"});
  (void)registry.add(
      {"okba",
       "occlusion-aware KBA: hidden supports inferred from the unknown space give their "
       "normals; near-ties go to the box that could carry the least unseen mass",
       kba_params(true),
       [](const ParamValues& p, const SelectorContext&) { return make_kba(p, true); }, true, "sr"});
}

}  // namespace adom
