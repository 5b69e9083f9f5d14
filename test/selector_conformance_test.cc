// SPDX-License-Identifier: Apache-2.0
// One suite run over every registered selector, built in or loaded from a plug-in (the example
// plug-ins in build/plugins): a new selector gets it for free.

#include <gtest/gtest.h>

#include <set>

#include "adom/plugin_loader.h"
#include "adom/render.h"
#include "adom/selector_registry.h"
#include "test_utilities/scenes.h"

namespace adom {
namespace {

using testing::aligned_box;

constexpr std::string_view kPluginPrefix = "plugin_";

// The selectors of the plug-ins in ADOM_PLUGIN_DIR, loaded once, apart from the built-ins.
const SelectorRegistry& plugin_registry() {
  static const SelectorRegistry& registry = *[] {
    auto* r = new SelectorRegistry;  // plug-ins stay loaded for the process's life
    RigDrivers drivers;
    if (auto loaded = load_plugins(ADOM_PLUGIN_DIR, *r, drivers); !loaded)
      ADD_FAILURE() << loaded.error();
    return r;
  }();
  return registry;
}

class Conformance : public ::testing::TestWithParam<std::string> {
 protected:
  // The parameter's registry and the selector's name in it.
  std::pair<const SelectorRegistry*, std::string> entry() const {
    const std::string& name = GetParam();
    if (name.starts_with(kPluginPrefix))
      return {&plugin_registry(), name.substr(kPluginPrefix.size())};
    return {&default_registry(), name};
  }
  std::unique_ptr<Selector> make() {
    const auto [registry, name] = entry();
    auto s = registry->create(name);
    EXPECT_TRUE(s) << s.error();
    return std::move(s).value();
  }
  const SelectorInfo* info() const {
    const auto [registry, name] = entry();
    return registry->find(name);
  }
  static Observation full(const Scene& s) { return *observe(s, {}); }
};

// Ids out of order and not dense.
Scene three_boxes() { return testing::support_and_lone_box(4, 9, 2); }

TEST_P(Conformance, IsDeterministic) {
  const auto sel = make();
  const Observation obs = full(three_boxes());
  const Selection a = sel->rank(obs, StopCondition{});
  const Selection b = sel->rank(obs, StopCondition{});
  EXPECT_EQ(a.selected, b.selected);
  ASSERT_EQ(a.ranks.size(), b.ranks.size());
  for (size_t i = 0; i < a.ranks.size(); ++i) {
    EXPECT_EQ(a.ranks[i].id, b.ranks[i].id);
    EXPECT_EQ(a.ranks[i].rank, b.ranks[i].rank);
    EXPECT_EQ(a.ranks[i].exact, b.ranks[i].exact);
  }
}

TEST_P(Conformance, UsesOnlyObservedIds) {
  ObserveOptions opt;
  opt.knowledge = Knowledge::kPartial;
  opt.viewpoint = testing::kHiddenBehindCamera;
  const Observation obs = *observe(testing::hidden_behind(), opt);
  ASSERT_EQ(obs.boxes.size(), 1u);
  const Selection s = make()->rank(obs, StopCondition{});
  ASSERT_EQ(s.ranks.size(), 1u);
  EXPECT_EQ(s.ranks[0].id, 1);
  if (s.selected) EXPECT_EQ(*s.selected, 1);
}

// What a camera recovers: poses off by millimetres, boxes touching within a tolerance, a
// hidden support. Every selector must still rank every perceived box, and only those.
TEST_P(Conformance, RanksPerceivedObservations) {
  ObserveOptions opt;
  opt.knowledge = Knowledge::kPerceived;
  opt.viewpoint = testing::kFig10bCamera;
  opt.depth_noise = kKinectDepthNoise;
  const Observation obs = *observe(testing::fig10b_scene(), opt);
  ASSERT_EQ(obs.boxes.size(), 3u);
  const Selection s = make()->rank(obs, StopCondition{});
  ASSERT_EQ(s.ranks.size(), 3u);
  for (size_t i = 0; i < s.ranks.size(); ++i) EXPECT_EQ(s.ranks[i].id, obs.boxes[i].box.id);
  if (s.selected) EXPECT_NE(*s.selected, 4);
}

// The registry says whether higher or lower ranks win; the choice must be the best rank so read.
TEST_P(Conformance, ChoosesTheBestRankAsItDeclares) {
  const SelectorInfo* info = this->info();
  ASSERT_TRUE(info);
  EXPECT_FALSE(info->rank_unit.empty());
  const Observation obs = full(three_boxes());
  const Selection s = make()->rank(obs, StopCondition{});
  if (!s.selected) return;
  double chosen = 0;
  for (const Rank& r : s.ranks)
    if (r.id == *s.selected) chosen = r.rank;
  for (const Rank& r : s.ranks)
    if (r.exact) {
      if (info->higher_wins)
        EXPECT_GE(chosen + 1e-3, r.rank) << r.id;
      else
        EXPECT_LE(chosen - 1e-3, r.rank) << r.id;
    }
}

TEST_P(Conformance, RanksOnePerObservedBoxInOrder) {
  const Observation obs = full(three_boxes());
  const Selection s = make()->rank(obs, StopCondition{});
  ASSERT_EQ(s.ranks.size(), obs.boxes.size());
  for (size_t i = 0; i < s.ranks.size(); ++i) EXPECT_EQ(s.ranks[i].id, obs.boxes[i].box.id);
  ASSERT_TRUE(s.selected);
  EXPECT_TRUE(std::set<int>({4, 9, 2}).count(*s.selected));
  EXPECT_GE(s.seconds, 0.0);
}

TEST_P(Conformance, PicksALoneBox) {
  Scene s;
  s.boxes.push_back(aligned_box(17, {0.3, 0.2, 0.1}, 0.5, 0.5, 0));
  EXPECT_EQ(make()->rank(full(s), StopCondition{}).selected, 17);
}

TEST_P(Conformance, HandlesAnEmptyObservation) {
  const Selection s = make()->rank(Observation{}, StopCondition{});
  EXPECT_FALSE(s.selected);
  EXPECT_TRUE(s.ranks.empty());
}

TEST_P(Conformance, BreaksTiesByTheLowestId) {
  Scene s;  // two identical lone boxes far apart, the higher id first
  s.boxes.push_back(aligned_box(8, {0.3, 0.3, 0.3}, -1, 0, 0));
  s.boxes.push_back(aligned_box(3, {0.3, 0.3, 0.3}, 1, 0, 0));
  const Selection sel = make()->rank(full(s), StopCondition{});
  ASSERT_EQ(sel.ranks.size(), 2u);
  // Mirror images rank alike up to integration noise (DBA's resolution is 1 mJ).
  EXPECT_NEAR(sel.ranks[0].rank, sel.ranks[1].rank, 1e-3 * std::max(1.0, sel.ranks[0].rank));
  EXPECT_EQ(sel.selected, 3);
}

std::vector<std::string> registered() {
  std::vector<std::string> names;
  for (const SelectorInfo& i : default_registry().list()) names.push_back(i.name);
  for (const SelectorInfo& i : plugin_registry().list())
    names.push_back(std::string(kPluginPrefix) + i.name);
  return names;
}

// The suite cannot pass by loading nothing: the example plug-in is in it.
TEST(ConformanceSuite, CoversThePluginSelectors) {
  const auto names = registered();
  EXPECT_NE(std::find(names.begin(), names.end(), "plugin_top"), names.end());
}

INSTANTIATE_TEST_SUITE_P(EverySelector, Conformance, ::testing::ValuesIn(registered()),
                         [](const ::testing::TestParamInfo<std::string>& i) { return i.param; });

}  // namespace
}  // namespace adom
