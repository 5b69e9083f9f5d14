// SPDX-License-Identifier: Apache-2.0
// What docs/api.md states of enums and defaults in prose is the code's (issue 34), as
// api_reference_in_sync holds its tables to the schema: the engines a request may name, the
// unknown space's default cells, okba's tiers, the generator's drop engines.

#include <gtest/gtest.h>

#include <sstream>

#include "adom/generator.h"
#include "adom/physics.h"
#include "adom/scene_io.h"
#include "adom/unknown_space.h"

namespace adom {
namespace {

// The row of `field` in the table of message `message` of docs/api.md.
std::string api_row(const std::string& message, const std::string& field) {
  const auto text = read_text_file(std::string(ADOM_TEST_DATA) + "/../../docs/api.md");
  EXPECT_TRUE(text) << text.error();
  if (!text) return "";
  const size_t heading = text->find("\n### " + message + "\n");
  EXPECT_NE(heading, std::string::npos) << message;
  const size_t row = text->find("\n| `" + field + "` |", heading);
  EXPECT_NE(row, std::string::npos) << message << "." << field;
  if (heading == std::string::npos || row == std::string::npos) return "";
  return text->substr(row + 1, text->find('\n', row + 1) - row - 1);
}

std::string printed(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

TEST(DocsMatchCode, EveryEngineARequestMayNameIsListed) {
  const std::string row = api_row("Physics", "engine");
  for (const PhysicsEngine& e : engine_registry().list())
    EXPECT_NE(row.find("\"" + e.name + "\""), std::string::npos) << e.name << ": " << row;
}

TEST(DocsMatchCode, TheUnknownSpacesDefaultCellsAreTheCodes) {
  const std::string row = api_row("Knowledge", "unknown_resolution");
  EXPECT_NE(row.find("default " + printed(kDefaultShadowResolution) + " for partial"),
            std::string::npos)
      << row;
  EXPECT_NE(row.find(printed(kDefaultOccupancyResolution) + " for perceived"), std::string::npos)
      << row;
  EXPECT_NE(
      row.find("[" + printed(kMinUnknownResolution) + ", " + printed(kMaxUnknownResolution) + "]"),
      std::string::npos)
      << row;
}

TEST(DocsMatchCode, OkbasTiersRunToNotFree) {
  // kba::occlusion_tier: 3 for a box with no free direction, the highest tier.
  const std::string row = api_row("SelectorRank", "tier");
  EXPECT_NE(row.find("3 not free"), std::string::npos) << row;
  EXPECT_EQ(row.find("2 not free"), std::string::npos) << row;
}

TEST(DocsMatchCode, TheDropEngineDefaultIsTheCodes) {
  const std::string row = api_row("GeneratorSpec", "drop_engine");
  EXPECT_NE(row.find(default_drop_engine("simbody") + " for a simbody session"), std::string::npos)
      << row;
}

}  // namespace
}  // namespace adom
