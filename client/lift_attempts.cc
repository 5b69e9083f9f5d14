// SPDX-License-Identifier: Apache-2.0
#include "lift_attempts.h"

#include <algorithm>
#include <cmath>

namespace adom::client {
namespace {

bool straight_up(const v1::Vec3& v) {
  const double n = std::sqrt(v.x() * v.x() + v.y() * v.y() + v.z() * v.z());
  return n > 0 && v.z() / n > std::cos(1.0 * M_PI / 180.0);  // within 1 degree
}

}  // namespace

std::vector<LiftAttempt> lift_attempts(const v1::SelectResult& selection, bool higher_wins,
                                       int attempts) {
  std::vector<LiftAttempt> out;
  if (!selection.has_selected() || attempts < 1) return out;
  const int chosen = selection.selected();
  if (selection.has_direction() && !straight_up(selection.direction()))
    out.push_back({chosen, selection.direction(), 1});
  out.push_back({chosen, std::nullopt, 1});
  // The others best first: the lower tier, then the better rank; the response's order on ties.
  std::vector<v1::SelectorRank> others;
  for (const v1::SelectorRank& r : selection.ranks())
    if (r.id() != chosen && (!higher_wins || r.rank() > 0.0)) others.push_back(r);
  std::stable_sort(others.begin(), others.end(), [&](const auto& a, const auto& b) {
    if (a.tier() != b.tier()) return a.tier() < b.tier();
    return higher_wins ? a.rank() > b.rank() : a.rank() < b.rank();
  });
  for (size_t k = 0; k < others.size(); ++k)
    out.push_back({others[k].id(), std::nullopt, static_cast<int>(k) + 2});
  if (out.size() > static_cast<size_t>(attempts)) out.resize(static_cast<size_t>(attempts));
  return out;
}

}  // namespace adom::client
