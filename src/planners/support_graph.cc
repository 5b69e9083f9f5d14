// SPDX-License-Identifier: Apache-2.0
#include "planners/support_graph.h"

#include <algorithm>
#include <set>

namespace adom::planning {
namespace {

bool contains(const std::vector<int>& ids, int id) {
  return std::find(ids.begin(), ids.end(), id) != ids.end();
}

double top_of(const Box& box) {
  double top = -INFINITY;
  for (const Eigen::Vector3d& c : box.corners()) top = std::max(top, c.z());
  return top;
}

}  // namespace

Observation without_boxes(const Observation& observation, const std::vector<int>& removed) {
  Observation out = observation;
  out.boxes.clear();
  for (const ObservedBox& b : observation.boxes) {
    if (contains(removed, b.box.id)) continue;
    ObservedBox kept = b;
    std::erase_if(kept.contacts, [&](const Contact& c) { return contains(removed, c.other); });
    out.boxes.push_back(std::move(kept));
  }
  return out;
}

std::vector<int> resting_on(const Observation& observation, int id, double up_tolerance) {
  // Either side of a contact may record it: "other lies above me" or "I lie on the other".
  auto above = [&](int below) {
    std::vector<int> ids;
    for (const ObservedBox& b : observation.boxes)
      for (const Contact& c : b.contacts) {
        if (b.box.id == below && c.other > 0 && c.normal.z() > up_tolerance) ids.push_back(c.other);
        if (c.other == below && b.box.id != below && c.normal.z() < -up_tolerance)
          ids.push_back(b.box.id);
      }
    return ids;
  };
  std::set<int> found;
  std::vector<int> todo{id};
  while (!todo.empty()) {
    const int k = todo.back();
    todo.pop_back();
    for (int j : above(k))
      if (j != id && observation.find(j) && found.insert(j).second) todo.push_back(j);
  }
  return {found.begin(), found.end()};
}

double mass_resting_on(const Observation& observation, int id, double up_tolerance) {
  double mass = 0.0;
  for (int j : resting_on(observation, id, up_tolerance)) mass += observation.find(j)->box.mass();
  return mass;
}

int least_loaded(const Observation& observation, const std::vector<int>& candidates) {
  struct Key {
    double mass, minus_top;
    int id;
    auto operator<=>(const Key&) const = default;
  };
  std::optional<Key> best;
  for (int id : candidates) {
    const Key k{mass_resting_on(observation, id), -top_of(observation.find(id)->box), id};
    if (!best || k < *best) best = k;
  }
  return best->id;
}

std::vector<int> touching(const Observation& observation, int id) {
  std::vector<int> ids;
  const ObservedBox* box = observation.find(id);
  if (!box) return ids;
  for (const Contact& c : box->contacts)
    if (c.other > 0 && observation.find(c.other) &&
        std::find(ids.begin(), ids.end(), c.other) == ids.end())
      ids.push_back(c.other);
  std::sort(ids.begin(), ids.end(), [&](int a, int b) {
    const double za = observation.find(a)->box.position.z(),
                 zb = observation.find(b)->box.position.z();
    return za != zb ? za > zb : a < b;
  });
  return ids;
}

std::vector<int> observed_ids(const Observation& observation) {
  std::vector<int> ids;
  for (const ObservedBox& b : observation.boxes) ids.push_back(b.box.id);
  return ids;
}

}  // namespace adom::planning
