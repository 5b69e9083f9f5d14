// SPDX-License-Identifier: Apache-2.0
// KBA with rotations (paper Section VI, Fig. 5b): KBA's rank, except that a box whose removal
// frees a box it touches ranks 0, as one that carries something does in KBA. A neighbour is freed
// when the contacts it keeps without the candidate let it lower its centroid at first order by a
// twist, rotation included (statics.h, free_descent), where with all its contacts they did not.
// docs/selectors.md ("kbar").

#include <map>

#include "adom/selector_registry.h"
#include "adom/statics.h"
#include "selectors/spherical_polygon.h"

namespace adom {
namespace {

struct KbarOptions {
  double up_tolerance = 0.05;
  bool assume_support = true;
  bool slip = false;        // contacts may slide (frictionless) instead of sticking
  double tolerance = 1e-6;  // m/s of descent (per unit twist) still called held
};

class Kbar final : public Selector {
 public:
  explicit Kbar(KbarOptions options) : o_(options) {}
  std::string name() const override { return "kbar"; }

  Selection rank(const Observation& obs, const StopCondition& stop) const override {
    Selection s;
    std::vector<std::optional<Eigen::Vector3d>> directions;
    std::map<int, bool> held;  // each neighbour's verdict with all its contacts
    for (const ObservedBox& b : obs.boxes) {
      if (stop.should_stop()) {
        s.stopped = true;
        return s;
      }
      kba::FreeDirections free =
          kba::box_free_directions(b, o_.up_tolerance, o_.assume_support, false);
      if (free.area > 0.0)
        for (const ObservedBox& n : obs.boxes)
          if (touches(n, b.box.id) && frees(n, b.box.id, held)) {
            free = {};
            break;
          }
      s.ranks.push_back({b.box.id, free.area, true});
      directions.push_back(free.centroid);
    }
    kba::choose_free(s, directions);
    return s;
  }

 private:
  static bool touches(const ObservedBox& n, int id) {
    for (const Contact& c : n.contacts)
      if (c.other == id) return true;
    return false;
  }

  // How fast `n` can go down at first order on its contacts other than with `without` (0: none
  // left out); its inferred hidden supports hold it too.
  double descent(const ObservedBox& n, int without) const {
    std::vector<TwistContact> contacts;
    const auto add = [&](const Contact& c) {
      if (c.other == without && without != 0) return;
      if (c.points.empty()) contacts.push_back({c.point, -c.normal});
      for (const Eigen::Vector3d& p : c.points) contacts.push_back({p, -c.normal});
    };
    for (const Contact& c : n.contacts) add(c);
    for (const Contact& c : n.hidden_supports) add(c);
    return free_descent(n.box.position, n.box.half_size().norm(), contacts, o_.slip);
  }

  // Whether removing box `id` frees `n`: it is held with all its contacts and not without id's.
  // A neighbour free already (a support the sensor did not see) is not the candidate's doing.
  bool frees(const ObservedBox& n, int id, std::map<int, bool>& held) const {
    auto it = held.find(n.box.id);
    if (it == held.end()) it = held.emplace(n.box.id, descent(n, 0) <= o_.tolerance).first;
    return it->second && descent(n, id) > o_.tolerance;
  }

  KbarOptions o_;
};

}  // namespace

void register_kbar(SelectorRegistry& registry) {
  (void)registry.add(
      {"kbar",
       "KBA with rotations: KBA's rank, 0 for a box whose removal lets a box it touches go down "
       "by a first-order twist, rotations included (docs/selectors.md)",
       [] {
         std::vector<ParamSpec> params = kba::free_direction_params();
         params.push_back(
             {"slip",
              "0: a neighbour's contacts stick (friction holds; it can only tip or lift off "
              "them); 1: they may slide too (frictionless)",
              0, 0, 1, ParamType::kBoolean});
         params.push_back({"descent_tolerance",
                           "m/s a neighbour's centroid may sink at first order (per unit twist) "
                           "and still count as held",
                           1e-6, 0.0, 1.0});
         return params;
       }(),
       [](const ParamValues& p, const SelectorContext&) -> std::unique_ptr<Selector> {
         KbarOptions o;
         o.up_tolerance = p.at("up_tolerance");
         o.assume_support = p.at("assume_support") != 0.0;
         o.slip = p.at("slip") != 0.0;
         o.tolerance = p.at("descent_tolerance");
         return std::make_unique<Kbar>(o);
       },
       true, "sr"});
}

}  // namespace adom
