// SPDX-License-Identifier: Apache-2.0
// The experiment's files in process, without a run: Table I's markdown, the rows' CSV and the
// manifest's fields.

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "adom/experiment.h"
#include "adom/io/proto.h"
#include "adom/v1/experiment.pb.h"
#include "experiment/experiment_dir.h"

namespace adom {
namespace {

// A 3145762.5% "increase" over a full-knowledge mean of 1e-12 J is noise, not a finding.
TEST(ExperimentTable, PercentIncreaseNeedsAFullMeanAboveTheResolution) {
  ExperimentSpec spec;  // the CTest fixture's run (experiment_test.cc)
  spec.piles = 6;
  spec.seed = 11;
  spec.min_objects = 5;
  spec.max_objects = 8;
  spec.timing = false;
  spec.selectors = {{"kba", {}}};
  auto rows_with = [](double full_du) {
    std::vector<ResultRow> rows;
    for (Knowledge k : {Knowledge::kFull, Knowledge::kPartial}) {
      ResultRow r;
      r.pile = 1, r.selector = "kba", r.knowledge = k, r.selected = 1, r.object = 2;
      r.dU = k == Knowledge::kFull ? full_du : 2 * full_du + 1e-3;
      rows.push_back(r);
    }
    return rows;
  };
  // The dU row's "% increase" line (the first of the two), full then partial column.
  auto du_increase = [](const std::string& table) {
    const size_t at = table.find("| % increase |");
    return table.substr(at, table.find('\n', at) - at);
  };
  const std::string noise = table1_markdown(rows_with(1e-12), spec);
  EXPECT_EQ(du_increase(noise), "| % increase | N/A | N/A |");
  EXPECT_NE(noise.find("below 1e-6"), std::string::npos);
  // (1.001 - 0.5) / 0.5 = 100.2%
  EXPECT_EQ(du_increase(table1_markdown(rows_with(0.5), spec)), "| % increase | N/A | 100.2% |");
}

TEST(ExperimentCsv, RoundTripsExactly) {
  ResultRow a;
  a.pile = 3, a.seed = 18446744073709551615ull, a.objects = 7, a.selector = "kba";
  a.knowledge = Knowledge::kPartial, a.selected = 4, a.seconds = 1.0 / 3.0, a.rest = true;
  a.object = 2, a.dU = 0.1 + 0.2, a.dS = 5e-324, a.views = 2;
  ResultRow refusal;
  refusal.pile = 4, refusal.selector = "cha";
  const std::string csv = rows_to_csv({a, refusal});
  const auto back = rows_from_csv(csv);
  ASSERT_TRUE(back) << back.error();
  ASSERT_EQ(back->size(), 2u);
  EXPECT_EQ(rows_to_csv(*back), csv);
  EXPECT_EQ((*back)[0].dU, 0.1 + 0.2);
  EXPECT_EQ((*back)[0].seed, a.seed);
  EXPECT_TRUE((*back)[1].refused());
  EXPECT_EQ((*back)[0].views, 2);
  // A file written before the views column: its rows read as one view each.
  const auto old = rows_from_csv("1,2,5,cha,full,3,0,0,1,1,0.5,0\n");
  ASSERT_TRUE(old) << old.error();
  EXPECT_EQ(old->front().views, 1);
  EXPECT_FALSE(rows_from_csv("1,2,5,cha,full,3,0,0,1,1,0.5,0,0\n"));  // no selection on 0 views
  EXPECT_FALSE(rows_from_csv("1,2,3\n"));
  EXPECT_FALSE(rows_from_csv("1,2,5,cha,full,,0,0,1,,,\n"));  // not refused, but nothing selected
  EXPECT_FALSE(rows_from_csv("1,2,5,cha,sideways,3,0,0,1,1,0,0\n"));
}

// `--uncertainty-pixels`: the default is not written (manifests before it read as the default),
// an explicit 0 survives the JSON, and a run with another reading is another experiment.
TEST(ExperimentManifestFields, UncertaintyPixelsRoundTrips) {
  using experiment_dir::experiment_difference;
  using experiment_dir::manifest_of;
  using experiment_dir::spec_of;
  ExperimentSpec spec;
  const v1::ExperimentManifest plain = manifest_of(spec);
  EXPECT_FALSE(plain.has_uncertainty_pixels());
  EXPECT_EQ(spec_of(plain).uncertainty_pixels, kDefaultUncertaintyPixels);
  spec.uncertainty_pixels = 0.0;
  v1::ExperimentManifest exact;
  ASSERT_TRUE(io::parse_json(io::to_json(manifest_of(spec)), exact));
  ASSERT_TRUE(exact.has_uncertainty_pixels());
  EXPECT_EQ(spec_of(exact).uncertainty_pixels, 0.0);
  EXPECT_NE(experiment_difference(plain, exact).find("uncertainty_pixels"), std::string::npos)
      << experiment_difference(plain, exact);
  spec.uncertainty_pixels = -1.0;
  EXPECT_NE(spec.invalid_reason().find("uncertainty_pixels must be in [0, 1e6]"), std::string::npos)
      << spec.invalid_reason();
}

// The creep bound of the generated piles' certificates: written when there is one, and a
// manifest written before it (no field) reads as no bound, so such a run resumes as it was made.
TEST(ExperimentManifestFields, CertifyCreepRoundTrips) {
  using experiment_dir::experiment_difference;
  using experiment_dir::manifest_of;
  using experiment_dir::spec_of;
  ExperimentSpec spec;
  v1::ExperimentManifest bounded;
  ASSERT_TRUE(io::parse_json(io::to_json(manifest_of(spec)), bounded));
  ASSERT_TRUE(bounded.has_certify_creep());
  EXPECT_EQ(bounded.certify_creep(), kDefaultCertifyCreep);
  EXPECT_EQ(spec_of(bounded).certify.other_creep, kDefaultCertifyCreep);

  v1::ExperimentManifest before = bounded;
  before.clear_certify_creep();
  EXPECT_EQ(spec_of(before).certify.other_creep, 0.0);
  EXPECT_EQ(experiment_difference(before, manifest_of(spec_of(before))), "");
  EXPECT_NE(experiment_difference(before, bounded).find("certify_creep"), std::string::npos)
      << experiment_difference(before, bounded);

  spec.piles_from = "elsewhere";  // read, not generated: how they were certified is their origin's
  EXPECT_FALSE(manifest_of(spec).has_certify_creep());
}

}  // namespace
}  // namespace adom
