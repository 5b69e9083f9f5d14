// SPDX-License-Identifier: Apache-2.0
// The statics LP against hand-solvable cases and the NNLS check, hidden-support inference on
// scenes where a camera cannot see a support, and the selectors that use them on the paper's
// hand-built figures (expected picks worked out by hand in each comment).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "adom/observation.h"
#include "adom/selector_registry.h"
#include "adom/statics.h"
#include "test_utilities/scenes.h"

namespace adom {
namespace {

using testing::aligned_box;
using testing::deg;

double lp_load(const Scene& s) {
  std::vector<StaticBody> bodies;
  std::vector<PointContact> contacts;
  static_problem(s, {}, bodies, contacts);
  return unheld_load(bodies, contacts).load;
}

double weight(const Scene& s) {
  double w = 0.0;
  for (const Box& b : s.boxes) w += b.mass() * kGravity;
  return w;
}

TEST(UnheldLoad, IsZeroForBoxesAtRestAndTheWholeWeightOfAFloatingBox) {
  Scene s;
  s.boxes.push_back(aligned_box(1, {0.4, 0.3, 0.2}, 0, 0, 0));
  EXPECT_LT(lp_load(s), 1e-9 * weight(s));
  EXPECT_LT(lp_load(testing::support_and_lone_box()), 1e-9 * weight(s));
  Scene floating;
  floating.boxes.push_back(aligned_box(1, {0.4, 0.3, 0.2}, 0, 0, 0.5));
  EXPECT_NEAR(lp_load(floating), weight(floating), 1e-9 * weight(floating));
}

// A body's share of the unheld load: all of the floating box's weight, none of the standing
// box's, and the shares sum to the load.
TEST(UnheldLoad, GivesEachBodyItsShare) {
  Scene s;
  s.boxes.push_back(aligned_box(1, {0.4, 0.3, 0.2}, 0, 0, 0));
  s.boxes.push_back(aligned_box(2, {0.2, 0.2, 0.2}, 2, 0, 0.5));
  std::vector<StaticBody> bodies;
  std::vector<PointContact> contacts;
  static_problem(s, {}, bodies, contacts);
  const UnheldLoad u = unheld_load(bodies, contacts);
  ASSERT_EQ(u.body.size(), 2u);
  const double floating = s.boxes[1].mass() * kGravity;
  EXPECT_NEAR(u.body[0], 0.0, 1e-9 * floating);
  EXPECT_NEAR(u.body[1], floating, 1e-9 * floating);
  EXPECT_NEAR(u.body[0] + u.body[1], u.load, 1e-9 * floating);
}

// The LP and the NNLS check share the problem (static_problem) and nothing else: on every
// hand-built case they must agree on whether the boxes can stand.
TEST(UnheldLoad, AgreesWithTheNnlsCheckOnEveryHandBuiltCase) {
  std::vector<std::pair<std::string, Scene>> cases{
      {"fig2", testing::fig2_scene()},
      {"fig10b", testing::fig10b_scene()},
      {"leaning plank", testing::leaning_plank().scene},
      {"incline 25", testing::incline(deg(25)).scene},
      {"incline 35", testing::incline(deg(35)).scene},
      {"three boxes", testing::support_and_lone_box()}};
  for (int id : {1, 2, 3}) {
    cases.push_back({"fig2 without " + std::to_string(id), without_box(testing::fig2_scene(), id)});
    cases.push_back(
        {"fig10b without " + std::to_string(id), without_box(testing::fig10b_scene(), id)});
  }
  cases.push_back(
      {"leaning plank without support", without_box(testing::leaning_plank().scene, 1)});
  for (const auto& [shift, name] : {std::pair{0.15, "overhang 0.15"}, {0.25, "overhang 0.25"}}) {
    Scene s;
    s.boxes.push_back(aligned_box(1, {0.4, 0.4, 0.4}, 0, 0, 0));
    s.boxes.push_back(aligned_box(2, {0.4, 0.4, 0.2}, shift, 0, 0.4));
    cases.push_back({name, s});
  }
  int unbalanced = 0;
  for (const auto& [name, s] : cases) {
    const bool nnls = static_equilibrium(s).balanced();
    const bool lp = lp_load(s) <= 1e-3 * weight(s);
    EXPECT_EQ(nnls, lp) << name << ": LP load " << lp_load(s) << " N of " << weight(s);
    unbalanced += !nnls;
  }
  EXPECT_GE(unbalanced, 4);  // the cases are not all of one kind
}

// The paper's Fig. 8a, built by hand: a plank B (2, 1.0 x 0.4 x 0.2 m) bridges two 0.4 m cubes,
// A (1) in front and C (3) behind it. From a camera low in front (5, 0, 0.45), C is hidden
// behind A and under B; A shows 4 vertices (its back top edge is under B).
Scene fig8a() {
  Scene s;
  s.boxes.push_back(aligned_box(1, Eigen::Vector3d::Constant(0.4), 0.3, 0, 0));
  s.boxes.push_back(aligned_box(2, {1.0, 0.4, 0.2}, 0, 0, 0.4));
  s.boxes.push_back(aligned_box(3, Eigen::Vector3d::Constant(0.4), -0.3, 0, 0));
  return s;
}
const Eigen::Vector3d kFig8aCamera(5, 0, 0.45);

Observation partial(const Scene& s, const Eigen::Vector3d& eye, int min_vertices = 5) {
  ObserveOptions o;
  o.knowledge = Knowledge::kPartial;
  o.viewpoint = eye;
  o.min_visible_vertices = min_vertices;
  auto obs = observe(s, o);
  EXPECT_TRUE(obs) << obs.error();
  return *obs;
}

TEST(HiddenSupport, Fig8aThePlankIsHeldWhereTheHiddenCubeIs) {
  const Observation obs = partial(fig8a(), kFig8aCamera, 4);
  ASSERT_EQ(obs.boxes.size(), 2u);
  const ObservedBox* a = obs.find(1);
  const ObservedBox* b = obs.find(2);
  ASSERT_TRUE(a && b);
  EXPECT_FALSE(obs.find(3));
  EXPECT_FALSE(a->supported_by_hidden);  // on the seen ground
  // B rests on A's top (x in [0.1, 0.5]) with its centroid at x = 0: it would tip over A's back
  // edge. Unseen pushes must hold its bottom behind that edge (C is at x in [-0.5, -0.1]).
  ASSERT_TRUE(b->supported_by_hidden);
  ASSERT_FALSE(b->hidden_supports.empty());
  for (const Contact& c : b->hidden_supports) {
    EXPECT_LT(c.point.x(), 0.1) << c.point.transpose();
    EXPECT_NEAR(c.point.z(), 0.4, 1e-9);  // on B's bottom face
    EXPECT_NEAR(c.normal.z(), -1.0, 1e-9);
  }
}

// A box standing on a hidden one: T (2, 0.3 x 0.3 x 0.5 m) stands on S (3, 0.3 m cube) behind a
// wall W (1, 0.2 x 0.8 x 0.6 m) that hides S and T's lower part from (5, 0, 1). T shows only
// its top face's 4 vertices; the camera sees nothing T stands on.
TEST(HiddenSupport, ABoxOnAHiddenBoxIsSupportedByHiddenFromBelow) {
  Scene s;
  s.boxes.push_back(aligned_box(1, {0.2, 0.8, 0.6}, 0.3, 0, 0));
  s.boxes.push_back(aligned_box(2, {0.3, 0.3, 0.5}, -0.1, 0, 0.3));
  s.boxes.push_back(aligned_box(3, Eigen::Vector3d::Constant(0.3), -0.1, 0, 0));
  const Observation obs = partial(s, {5, 0, 1}, 4);
  const ObservedBox* t = obs.find(2);
  ASSERT_TRUE(t);
  EXPECT_FALSE(obs.find(3));
  EXPECT_TRUE(t->contacts.empty());
  ASSERT_TRUE(t->supported_by_hidden);
  ASSERT_FALSE(t->hidden_supports.empty());
  double below = 0;  // the pushes that hold its weight come from under its bottom face
  for (const Contact& c : t->hidden_supports) below += c.normal.z() < -0.99;
  EXPECT_GE(below, 3);
  // okba reads them as its support, as KBA's assumed one: 2 pi. But what holds T is unseen
  // (it may lean on T too): T is an occlusion risk, tier 1, and the wall W, on the seen ground
  // with only side room behind it (its top is seen), is tier 0 and the pick.
  EXPECT_TRUE(occlusion_risk(*t));
  EXPECT_FALSE(occlusion_risk(*obs.find(1)));
  const Selection k = (*default_registry().create("okba"))->rank(obs, {});
  ASSERT_EQ(k.ranks.size(), 2u);
  for (const Rank& r : k.ranks) {
    EXPECT_EQ(r.tier, r.id == 2 ? 1 : 0) << r.id;
    if (r.id == 2) EXPECT_NEAR(r.rank, 2 * M_PI, 1e-9);
  }
  EXPECT_EQ(k.selected, 1);
}

TEST(BestOf, TheLowestTierWinsWhateverTheRanksThenTheRankThenTheTieBreak) {
  std::vector<Rank> ranks{{1, 6.0, true}, {2, 1.0, true}, {3, 1.05, true}, {4, 9.0, false}};
  ranks[0].tier = 1;
  ranks[1].tie_break = {0.0, 2.0, 0.0};
  ranks[2].tie_break = {0.0, 1.0, 0.0};
  // Box 1 ranks best but is tier 1; box 4 is inexact; 2 and 3 tie within 0.1: the lower
  // tie_break (3) wins, and without the resolution the better rank (3) does too.
  EXPECT_EQ(best_of(ranks, true, 0.1), 3);
  ranks[1].tie_break = {0.0, 0.5, 0.0};
  EXPECT_EQ(best_of(ranks, true, 0.1), 2);
  EXPECT_EQ(best_of(ranks, true, 0.0), 3);
  for (Rank& r : ranks) r.tier = 1;
  EXPECT_EQ(best_of(ranks, true, 0.0), 1);
  EXPECT_EQ(best_of(ranks, false, 0.0), 2);
}

Selection pick(const std::string& selector, const Observation& obs) {
  auto s = default_registry().create(selector);
  EXPECT_TRUE(s) << s.error();
  return (*s)->rank(obs, StopCondition{});
}

// Fig. 2: only the plank (3) can go; the box (2) holds it, the support (1) carries the box.
TEST(NewSelectors, Fig2PickThePlank) {
  const Observation obs = *observe(testing::fig2_scene(), {});
  for (const char* name : {"sea", "osea", "okba"}) EXPECT_EQ(pick(name, obs).selected, 3) << name;
  const Selection sea = pick("sea", obs);
  for (const Rank& r : sea.ranks)
    if (r.id != 3) EXPECT_GT(r.rank, 1.0) << r.id;  // newtons left unheld
}

// Fig. 5b: a ladder B (2, 0.8 x 0.3 x 0.05 m) leans at 60 deg from the ground against the side
// of a tall box A (1, 0.3 x 0.4 x 1.0 m). A carries nothing from above (its contact normal is
// horizontal), so KBA ranks both pi and takes the lower id, A, and B falls: the paper's stated
// drawback. Without A the ladder cannot stand; without B, A can: SEA takes B.
Scene fig5b() {
  Scene s;
  s.boxes.push_back(aligned_box(1, {0.3, 0.4, 1.0}, 0, 0, 0));
  const double L = 0.8, t = 0.05, lean = deg(60);
  const Eigen::Vector3d d(-std::cos(lean), 0, std::sin(lean)), n(std::sin(lean), 0, std::cos(lean));
  const Eigen::Vector3d foot(0.15 + L * std::cos(lean), 0, 0);
  Box b;
  b.id = 2;
  b.size = {L, 0.3, t};
  b.orientation = testing::about_y(deg(-120));  // box x along d, box z along -n
  b.position = foot + 0.5 * L * d + 0.5 * t * n;
  s.boxes.push_back(b);
  return s;
}

TEST(NewSelectors, Fig5bSeaTakesTheLadderWhereKbaTakesItsWall) {
  const Scene s = fig5b();
  ASSERT_TRUE(static_equilibrium(s).balanced());
  ASSERT_FALSE(static_equilibrium(without_box(s, 1)).balanced());
  const Observation obs = *observe(s, {});
  EXPECT_EQ(pick("kba", obs).selected, 1);
  EXPECT_EQ(pick("sea", obs).selected, 2);
  EXPECT_EQ(pick("osea", obs).selected, 2);
}

// Fig. 8a in partial knowledge: A carries B (KBA's gravity rule) and holds it; B is the pick.
TEST(NewSelectors, Fig8aPickThePlankOnTop) {
  const Observation obs = partial(fig8a(), kFig8aCamera, 4);
  for (const char* name : {"sea", "osea", "okba"}) EXPECT_EQ(pick(name, obs).selected, 2) << name;
}

// Fig. 8b (the paper's Fig. 10b/11 pile): the tall box 1 stands on the block 4 that box 3
// hides, and holds the plank 2. The plank and box 3 can go, box 1 cannot, in full and partial
// knowledge.
TEST(NewSelectors, Fig8bNeverTakeTheBoxThatHoldsThePlank) {
  ObserveOptions o;
  o.knowledge = Knowledge::kPartial;
  o.viewpoint = testing::kFig10bCamera;
  const Observation seen = *observe(testing::fig10b_scene(), o);
  ASSERT_FALSE(seen.find(4));
  const Observation full = *observe(testing::fig10b_scene(), {});
  for (const Observation* obs : {&full, &seen})
    for (const char* name : {"sea", "osea", "okba"}) {
      const Selection s = pick(name, *obs);
      ASSERT_TRUE(s.selected) << name;
      EXPECT_TRUE(*s.selected == 2 || *s.selected == 3) << name << " took " << *s.selected;
    }
}

// A counterweight that cannot be held itself (as perception's pose errors make a box look): a
// plank (2) on a support (1) with its centroid 0.1 m past the support's edge, held by a box (3)
// pressing its other end, whose own centroid is 0.15 m past the plank's end; a lone box (4)
// stands on the ground. Without 3 the plank tips: 3's rank is that load, not that load less
// 3's own imbalance (which made it rank 0 beside the lone box, and win the tie).
TEST(NewSelectors, ACandidateThatCannotBeHeldItselfStillCountsTheLoadItLeaves) {
  Scene s;
  s.boxes.push_back(aligned_box(1, {0.4, 0.4, 0.4}, 0, 0, 0));
  s.boxes.push_back(aligned_box(2, {1.0, 0.3, 0.1}, 0.3, 0, 0.4));
  s.boxes.push_back(aligned_box(3, {0.4, 0.3, 0.3}, -0.35, 0, 0.5));
  s.boxes.push_back(aligned_box(4, {0.3, 0.3, 0.3}, 2.0, 0, 0));
  // The plank tipping, from another LP (its contacts within statics' 2 mm, not the
  // observation's 1 cm: hence 2% below).
  const double alone = lp_load(without_box(s, 3));
  ASSERT_GT(alone, 10.0);
  const Observation obs = *observe(s, {});
  for (const char* name : {"sea", "osea"}) {
    const Selection sel = pick(name, obs);
    EXPECT_EQ(sel.selected, 4) << name;
    for (const Rank& r : sel.ranks)
      if (r.id == 3) EXPECT_NEAR(r.rank, alone, 0.02 * alone) << name;
  }
}

// The warm start is a shortcut: the ranks must be those of LPs solved from scratch.
TEST(NewSelectors, WarmStartedRanksEqualColdOnes) {
  for (const Scene& s : {testing::fig2_scene(), testing::fig10b_scene(), fig5b(), fig8a()})
    for (const char* name : {"sea", "osea"}) {
      ParamValues cold{{"warm_start", 0.0}};
      const Observation obs = partial(s, testing::kFig10bCamera, 0);
      const Selection a = pick(name, obs);
      const Selection b = (*default_registry().create(name, cold))->rank(obs, {});
      ASSERT_EQ(a.ranks.size(), b.ranks.size());
      EXPECT_EQ(a.selected, b.selected);
      for (size_t i = 0; i < a.ranks.size(); ++i)
        EXPECT_NEAR(a.ranks[i].rank, b.ranks[i].rank, 1e-6 * std::max(1.0, b.ranks[i].rank));
    }
}

}  // namespace
}  // namespace adom

namespace adom {
namespace {

// Perceived knowledge: box 2 is perceived 3 cm above box 1, farther than the 1 cm contact
// tolerance. Seen by 40 marker pixels, box 1's pose is known only to its half diagonal times
// 30/40, and the contact is kept as uncertain; seen by 40,000, it is dropped.
TEST(PoseUncertainty, KeepsAContactPossibleWithinItAsUncertain) {
  for (const auto& [pixels, kept] : {std::pair{40, true}, std::pair{40000, false}}) {
    Perception p;
    p.boxes.push_back({aligned_box(1, Eigen::Vector3d::Constant(0.4), 0, 0, 0), pixels, 0.0});
    p.boxes.push_back({aligned_box(2, Eigen::Vector3d::Constant(0.3), 0, 0, 0.43), 40000, 0.0});
    const Frame none;
    const Observation obs =
        perceived_observation(p, {{&none, CameraModel{}}}, {}, kDefaultFriction, {}).value();
    const double expected = 0.5 * std::sqrt(3 * 0.16) * std::min(1.0, 30.0 / pixels);
    EXPECT_NEAR(obs.boxes[0].pose_uncertainty, expected, 1e-12);
    const auto& contacts = obs.boxes[1].contacts;
    const auto on_1 = std::find_if(contacts.begin(), contacts.end(),
                                   [](const Contact& c) { return c.other == 1; });
    EXPECT_EQ(on_1 != contacts.end(), kept) << pixels;
    if (on_1 != contacts.end()) EXPECT_TRUE(on_1->uncertain);
    for (const Contact& c : obs.boxes[0].contacts)
      if (c.other == kGroundId) EXPECT_FALSE(c.uncertain);  // resting on it: certain
  }
}

// With uncertainty_pixels 0 (`--uncertainty-pixels 0`, the reading before 2026-12-16) the same
// poorly seen box is taken as exact: no uncertainty, and the contact 3 cm away is not kept.
TEST(PoseUncertainty, ZeroPixelsTakesPosesAsExact) {
  Perception p;
  p.boxes.push_back({aligned_box(1, Eigen::Vector3d::Constant(0.4), 0, 0, 0), 40, 0.0});
  p.boxes.push_back({aligned_box(2, Eigen::Vector3d::Constant(0.3), 0, 0, 0.43), 40000, 0.0});
  PerceptionOptions exact;
  exact.uncertainty_pixels = 0.0;
  const Frame none;
  const Observation obs =
      perceived_observation(p, {{&none, CameraModel{}}}, {}, kDefaultFriction, exact).value();
  EXPECT_EQ(obs.boxes[0].pose_uncertainty, 0.0);
  for (const ObservedBox& b : obs.boxes)
    for (const Contact& c : b.contacts) {
      EXPECT_FALSE(c.uncertain);
      EXPECT_NE(c.other, b.box.id == 1 ? 2 : 1);
    }
}

// A contact's patch does not grow with the uncertainty of some other box of the pile (pile 230 of
// the 500: a box seen by 87 pixels widened every patch by 5 cm a side, and a box overhanging its
// support looked balanced). Boxes 1 and 2 are seen well, box 2 on box 1; box 3, far off, is seen
// by 5 pixels. Box 2's patch on box 1 is the one found at the contact tolerance: within box 2's
// 0.3 m footprint and the tolerance's half inflation, |x|, |y| <= 0.155. An uncertain contact's
// patch (box 4 hovering 2 cm over the ground, seen by 10 pixels) is found at its own gap.
TEST(PoseUncertainty, APatchIsFoundAtItsOwnPairsGapNotThePilesWidest) {
  Perception p;
  p.boxes.push_back({aligned_box(1, Eigen::Vector3d::Constant(0.4), 0, 0, 0), 40000, 0.0});
  p.boxes.push_back({aligned_box(2, Eigen::Vector3d::Constant(0.3), 0, 0, 0.4), 40000, 0.0});
  p.boxes.push_back({aligned_box(3, Eigen::Vector3d::Constant(0.3), 3, 0, 0), 5, 0.0});
  p.boxes.push_back({aligned_box(4, Eigen::Vector3d::Constant(0.2), -3, 0, 0.02), 10, 0.0});
  const Frame none;
  const Observation obs =
      perceived_observation(p, {{&none, CameraModel{}}}, {}, kDefaultFriction, {}).value();
  ASSERT_GT(obs.boxes[2].pose_uncertainty, 0.05);  // so the search reaches 10 cm
  const auto find = [](const ObservedBox& b, int other) {
    return *std::find_if(b.contacts.begin(), b.contacts.end(),
                         [other](const Contact& c) { return c.other == other; });
  };
  const Contact on_1 = find(obs.boxes[1], 1);
  EXPECT_FALSE(on_1.uncertain);
  ASSERT_EQ(on_1.points.size(), 4u);
  for (const Eigen::Vector3d& q : on_1.points) {
    EXPECT_LE(std::abs(q.x()), 0.155 + 1e-9);
    EXPECT_LE(std::abs(q.y()), 0.155 + 1e-9);
  }
  const Contact hover = find(obs.boxes[3], kGroundId);
  EXPECT_TRUE(hover.uncertain);
  for (const Eigen::Vector3d& q : hover.points) {
    EXPECT_LE(std::abs(q.x() + 3), 0.1 + 0.01 + 1e-6);
    EXPECT_LE(std::abs(q.y()), 0.1 + 0.01 + 1e-6);
  }
}

}  // namespace
}  // namespace adom
