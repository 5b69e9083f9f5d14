// SPDX-License-Identifier: Apache-2.0
// One suite over every registered observer (full, partial, perceived, and any added later).

#include <gtest/gtest.h>

#include <set>

#include "adom/observe.h"
#include "test_utilities/scenes.h"

namespace adom {
namespace {

std::vector<std::string> observers() {
  std::vector<std::string> names;
  for (const ObserverInfo& o : observer_registry().list()) names.push_back(o.name);
  return names;
}

class ObserverConformance : public ::testing::TestWithParam<std::string> {
 protected:
  Result<Observation> look(const Scene& s, std::optional<Eigen::Vector3d> eye) {
    ObserveOptions o;
    o.knowledge = *knowledge_from_string(GetParam());
    o.viewpoint = eye;
    return observer_registry().find(GetParam())->make(o)->observe(s);
  }
};

TEST_P(ObserverConformance, NamesItsModeAndSeesOnlyWhatIsThere) {
  const Scene s = testing::fig10b_scene();
  auto obs = look(s, testing::kFig10bCamera);
  ASSERT_TRUE(obs) << obs.error();
  EXPECT_EQ(to_string(obs->knowledge), GetParam());
  std::set<int> seen;
  for (const ObservedBox& b : obs->boxes) {
    EXPECT_TRUE(s.find(b.box.id)) << b.box.id;
    EXPECT_TRUE(seen.insert(b.box.id).second) << "box " << b.box.id << " twice";
  }
  // Contacts name the ground, a wall, or a box in the observation.
  for (const ObservedBox& b : obs->boxes)
    for (const Contact& c : b.contacts) {
      EXPECT_TRUE(c.other <= 0 || seen.count(c.other)) << b.box.id << " touches " << c.other;
      EXPECT_NEAR(c.normal.norm(), 1.0, 1e-9);
    }
  EXPECT_FALSE(seen.empty());
}

TEST_P(ObserverConformance, IsDeterministic) {
  const Scene s = testing::support_and_lone_box();
  const auto a = look(s, std::nullopt), b = look(s, std::nullopt);
  ASSERT_TRUE(a && b);
  ASSERT_EQ(a->boxes.size(), b->boxes.size());
  for (size_t i = 0; i < a->boxes.size(); ++i) {
    EXPECT_EQ(a->boxes[i].box.position, b->boxes[i].box.position);
    EXPECT_EQ(a->boxes[i].contacts.size(), b->boxes[i].contacts.size());
  }
}

TEST_P(ObserverConformance, ACameraModeRefusesAViewpointInsideABox) {
  auto obs = look(testing::support_and_lone_box(), Eigen::Vector3d(0, 0, 0.2));
  if (GetParam() == "full") {
    EXPECT_TRUE(obs);  // no camera: the viewpoint is recorded, not used
  } else {
    ASSERT_FALSE(obs);
    EXPECT_NE(obs.error().find("inside box 1"), std::string::npos) << obs.error();
  }
}

INSTANTIATE_TEST_SUITE_P(EveryObserver, ObserverConformance, ::testing::ValuesIn(observers()),
                         [](const auto& info) { return info.param; });

}  // namespace
}  // namespace adom
