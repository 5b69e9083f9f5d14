// SPDX-License-Identifier: Apache-2.0
// adom-client clear's recovery policy on hand-built selections: what is tried after a refused
// lift, in which order, and what is never tried.

#include "lift_attempts.h"

#include <gtest/gtest.h>

namespace adom {
namespace {

using client::lift_attempts;
using client::LiftAttempt;

v1::SelectResult selection(int selected, const std::vector<std::tuple<int, double, int>>& ranks) {
  v1::SelectResult s;
  s.set_selected(selected);
  for (const auto& [id, rank, tier] : ranks) {
    v1::SelectorRank* r = s.add_ranks();
    r->set_id(id), r->set_rank(rank), r->set_tier(tier);
  }
  return s;
}

std::vector<int> ids(const std::vector<LiftAttempt>& attempts) {
  std::vector<int> out;
  for (const LiftAttempt& a : attempts) out.push_back(a.id);
  return out;
}

// KBA-like (the highest rank wins): the pick along its tilted direction, then straight up; then
// box 2 (tier 0) before box 4 (tier 1) although 4 ranks higher; box 1 (no free direction, 0 sr)
// never.
TEST(LiftAttempts, ThePickBothWaysThenTheNextRankedByTierAndRank) {
  v1::SelectResult s = selection(3, {{1, 0.0, 0}, {2, 1.5, 0}, {3, 3.1, 0}, {4, 2.0, 1}});
  s.mutable_direction()->set_x(0.5), s.mutable_direction()->set_z(0.8);
  const auto attempts = lift_attempts(s, /*higher_wins=*/true, 10);
  EXPECT_EQ(ids(attempts), (std::vector<int>{3, 3, 2, 4}));
  ASSERT_TRUE(attempts[0].approach);
  EXPECT_DOUBLE_EQ(attempts[0].approach->x(), 0.5);
  EXPECT_FALSE(attempts[1].approach);  // straight up
  EXPECT_EQ(attempts[2].choice, 2);
  EXPECT_EQ(attempts[3].choice, 3);
  // At most `attempts` lifts: 1 is the loop that stops at the first refusal.
  EXPECT_EQ(ids(lift_attempts(s, true, 3)), (std::vector<int>{3, 3, 2}));
  ASSERT_EQ(lift_attempts(s, true, 1).size(), 1u);
  EXPECT_TRUE(lift_attempts(s, true, 1)[0].approach);
}

// DBA-like (the lowest rank, J, wins): every box may be tried, cheapest first; a direction that
// is straight up already is not tried twice.
TEST(LiftAttempts, TheLowestFirstWhereTheLowestWinsAndOneStraightUpOnly) {
  v1::SelectResult s = selection(2, {{1, 0.5, 0}, {2, 0.0, 0}, {3, 9.0, 0}, {4, 0.2, 0}});
  s.mutable_direction()->set_z(1.0);
  EXPECT_EQ(ids(lift_attempts(s, /*higher_wins=*/false, 10)), (std::vector<int>{2, 4, 1, 3}));
}

TEST(LiftAttempts, NothingWithoutAPick) {
  v1::SelectResult refused = selection(1, {{1, 0.0, 0}});
  refused.clear_selected();
  EXPECT_TRUE(lift_attempts(refused, true, 3).empty());
  EXPECT_TRUE(lift_attempts(selection(1, {{1, 1.0, 0}}), true, 0).empty());
}

}  // namespace
}  // namespace adom
