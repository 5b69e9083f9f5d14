// SPDX-License-Identifier: Apache-2.0
// Static-Equilibrium Algorithm: for each candidate, can every other observed box stand without
// it? Rank: the load (N) the remaining boxes' contacts cannot hold that they could hold with the
// candidate (a linear program, statics.h), the lowest wins. Its occlusion-aware variant `osea`
// also gives the boxes supported_by_hidden their inferred hidden supports, and breaks its
// ties as okba does (docs/selectors.md).
#include <cmath>
#include <optional>

#include "adom/selector_registry.h"
#include "adom/statics.h"
#include "selectors/spherical_polygon.h"

namespace adom {
namespace {

// KBA's default: a contact normal with z above this means the box carries something.
constexpr double kUpTolerance = 0.05;

struct SeaOptions {
  bool occlusion = false;   // osea
  double resolution = 1.0;  // N: ranks closer than this are tied
  bool warm_start = true;   // each candidate's LP starts from the whole pile's optimal basis
};

// The statics problem of the observed boxes (body i is observed box i): their contacts with each
// other (once each), with the ground and walls, and (osea) with hidden supports, which are fixed.
void observed_problem(const Observation& obs, bool hidden, std::vector<StaticBody>& bodies,
                      std::vector<PointContact>& contacts) {
  for (const ObservedBox& ob : obs.boxes)
    bodies.push_back({ob.box.position, ob.box.mass(), ob.box.half_size().norm()});
  auto observed_index = [&](int id) {
    for (size_t i = 0; i < obs.boxes.size(); ++i)
      if (obs.boxes[i].box.id == id) return static_cast<int>(i);
    return -1;
  };
  for (size_t i = 0; i < obs.boxes.size(); ++i) {
    const ObservedBox& ob = obs.boxes[i];
    auto add = [&](const Contact& c, int other) {
      for (const Eigen::Vector3d& p : c.points)
        contacts.push_back({static_cast<int>(i), other, p, -c.normal, obs.friction_with(c.other)});
    };
    for (const Contact& c : ob.contacts) {
      const int j = c.other > 0 ? observed_index(c.other) : -1;
      // A box the sensor knows touches but does not see (hidden contacts known) is fixed.
      if (j < 0)
        add(c, -1);
      else if (static_cast<size_t>(j) > i)
        add(c, j);
    }
    if (hidden)
      for (const Contact& c : ob.hidden_supports) add(c, -1);
  }
}

class Sea final : public Selector {
 public:
  explicit Sea(SeaOptions options) : o_(options) {}
  std::string name() const override { return o_.occlusion ? "osea" : "sea"; }

  Selection rank(const Observation& obs, const StopCondition& stop) const override {
    Selection s;
    std::vector<StaticBody> bodies;
    std::vector<PointContact> contacts;
    observed_problem(obs, o_.occlusion, bodies, contacts);
    UnheldLoadProblem problem(bodies, contacts);
    const UnheldLoad whole = problem.solve();
    std::vector<std::optional<Eigen::Vector3d>> directions;
    for (size_t i = 0; i < obs.boxes.size(); ++i) {
      if (stop.should_stop()) {
        s.stopped = true;
        return s;
      }
      const ObservedBox& b = obs.boxes[i];
      // What the others could not hold even with it (its own unheld share is not theirs: a
      // candidate that cannot be held itself would otherwise hide the load it leaves).
      const double others_before = whole.load - whole.body[i];
      const double rank =
          std::max(0.0, problem.without(static_cast<int>(i), o_.warm_start) - others_before);
      // Among boxes whose removal leaves the same load unheld: KBA's (okba's) choice, the
      // most free directions, then (osea) the least unseen mass it could carry.
      const kba::FreeDirections free =
          kba::box_free_directions(b, kUpTolerance, true, o_.occlusion);
      Rank r{b.box.id, rank, true};
      r.tie_break = {o_.occlusion ? static_cast<double>(kba::occlusion_tier(b, free.area)) : 0.0,
                     -kba::tie_area(free.area), o_.occlusion ? b.carried_mass_bound : 0.0};
      s.ranks.push_back(r);
      directions.push_back(free.centroid);
    }
    s.selected = best_of(s.ranks, /*higher_is_better=*/false, o_.resolution);
    for (size_t i = 0; i < s.ranks.size(); ++i)
      if (s.selected && s.ranks[i].id == *s.selected) s.direction = directions[i];
    return s;
  }

 private:
  SeaOptions o_;
};

std::vector<ParamSpec> sea_params() {
  return {{"resolution",
           "ranks closer than this (N) are tied; ties go to the most free directions (KBA's "
           "area)",
           1.0, 0.0, 1e6},
          {"warm_start",
           "1: each candidate's LP starts from the whole pile's optimal basis (same ranks, "
           "fewer pivots); 0: from scratch",
           1, 0, 1, ParamType::kBoolean}};
}

std::unique_ptr<Selector> make_sea(const ParamValues& p, bool occlusion) {
  return std::make_unique<Sea>(
      SeaOptions{occlusion, p.at("resolution"), p.at("warm_start") != 0.0});
}

}  // namespace

void register_sea(SelectorRegistry& registry) {
  (void)registry.add(
      {"sea",
       "Static-Equilibrium: the box whose removal leaves the least load the other observed "
       "boxes' contacts cannot hold (rank: N, a linear program)",
       sea_params(),
       [](const ParamValues& p, const SelectorContext&) { return make_sea(p, false); }, false,
       "N"});
  (void)registry.add(
      {"osea",
       "occlusion-aware SEA: boxes held by unseen bodies keep their inferred hidden supports; "
       "ties go to okba's choice (free directions, then the least unseen mass it could carry)",
       sea_params(), [](const ParamValues& p, const SelectorContext&) { return make_sea(p, true); },
       false, "N"});
}

}  // namespace adom
