// SPDX-License-Identifier: Apache-2.0
// `adom experiment` on small runs. The CTest fixture `experiment` ran
//   adom experiment --piles 6 --seed 11 --min-objects 5 --max-objects 8 --no-timing
// into $ADOM_EXPERIMENT_RUN; these tests check its outputs and rerun parts of it.

#include "adom/experiment.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "adom/io/proto.h"
#include "adom/scene_io.h"
#include "adom/v1/experiment.pb.h"
#include "experiment/experiment_dir.h"
#include "test_utilities/cli_run.h"

namespace adom {
namespace {

namespace fs = std::filesystem;
using testing::adom;
using testing::CliRun;

std::string fixture() {
  const char* dir = std::getenv("ADOM_EXPERIMENT_RUN");
  return dir ? dir : "";
}

std::string read(const std::string& path) {
  auto text = read_text_file(path);
  EXPECT_TRUE(text) << path;
  return text ? *text : "";
}

// The fixture's spec, as the CTest fixture's flags give it.
ExperimentSpec fixture_spec() {
  ExperimentSpec spec;
  spec.piles = 6;
  spec.seed = 11;
  spec.min_objects = 5;
  spec.max_objects = 8;
  spec.timing = false;
  return spec;
}

std::string fresh_dir(const std::string& name) {
  const fs::path dir = testing::scratch() / name;
  fs::remove_all(dir);
  return dir.string();
}

std::vector<std::vector<std::string>> csv_fields(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> f;
    std::stringstream ls(line);
    for (std::string cell; std::getline(ls, cell, ',');) f.push_back(cell);
    if (!line.empty() && line.back() == ',') f.push_back("");
    rows.push_back(f);
  }
  return rows;
}

class Experiment : public ::testing::Test {
 protected:
  void SetUp() override {
    if (fixture().empty()) GTEST_SKIP() << "run through CTest (fixture `experiment`)";
  }
};

TEST_F(Experiment, CsvHasOneRowPerRemainingBoxOrRefusal) {
  const auto rows = csv_fields(read(fixture() + "/results.csv"));
  ASSERT_FALSE(rows.empty());
  const std::vector<std::string> header{"pile",     "seed",    "objects", "selector", "knowledge",
                                        "selected", "refused", "seconds", "rest",     "object",
                                        "dU",       "dS",      "views"};
  EXPECT_EQ(rows[0], header);
  // Per pile x selector x mode: the removed box is absent and every other box appears once.
  std::map<std::tuple<std::string, std::string, std::string>, std::set<int>> objects;
  std::map<std::string, int> counts;
  for (size_t i = 1; i < rows.size(); ++i) {
    const auto& r = rows[i];
    ASSERT_EQ(r.size(), 13u) << "line " << i + 1;
    EXPECT_EQ(r[12], "1");  // the fixture takes one view
    counts[r[0]] = std::stoi(r[2]);
    if (r[6] == "1") {
      EXPECT_TRUE(r[5].empty() && r[9].empty());
      continue;
    }
    EXPECT_NE(r[5], r[9]) << "the removed box is listed as remaining";
    const bool fresh = objects[{r[0], r[3], r[4]}].insert(std::stoi(r[9])).second;
    EXPECT_TRUE(fresh) << "box listed twice";
    EXPECT_GE(std::stod(r[10]), 0.0);
    EXPECT_GE(std::stod(r[11]), 0.0);
  }
  EXPECT_EQ(counts.size(), 6u);
  for (const auto& [pile, n] : counts) {
    EXPECT_GE(n, 5);
    EXPECT_LE(n, 8);
    const auto pile_scene = load_scene(fixture() + "/piles/pile-0000" + pile + ".json");
    ASSERT_TRUE(pile_scene) << pile_scene.error();
    EXPECT_EQ(static_cast<int>(pile_scene->boxes.size()), n);
  }
  for (const auto& [key, ids] : objects)
    EXPECT_EQ(static_cast<int>(ids.size()), counts[std::get<0>(key)] - 1);
  EXPECT_EQ(objects.size() + 0, 6u * 6u)
      << "6 piles x 3 selectors x 2 modes (no refusals expected)";
}

TEST_F(Experiment, TableMeansEqualMeansRecomputedFromTheCsv) {
  const auto rows = csv_fields(read(fixture() + "/results.csv"));
  std::map<std::string, std::pair<double, int>> du;        // "KBA partial" -> sum, count
  std::map<std::string, std::set<std::string>> disturbed;  // piles with a box moved > 1 J
  for (size_t i = 1; i < rows.size(); ++i) {
    if (rows[i][6] == "1") continue;
    std::string name = rows[i][3];
    for (char& c : name) c = static_cast<char>(std::toupper(c));
    auto& acc = du[name + " " + rows[i][4]];
    acc.first += std::stod(rows[i][10]);
    acc.second += 1;
    if (std::stod(rows[i][10]) > 1.0) disturbed[name + " " + rows[i][4]].insert(rows[i][0]);
  }
  const std::string table = read(fixture() + "/table1.md");
  std::istringstream in(table);
  std::vector<std::string> head, means, moved;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::stringstream ls(line);
    for (std::string cell; std::getline(ls, cell, '|');) cells.push_back(cell);
    if (line.rfind("| |", 0) == 0 && head.empty()) head = cells;
    if (line.rfind("| Mean dU (J)", 0) == 0 && means.empty()) means = cells;
    if (line.rfind("| Piles with a box moved > 1 J", 0) == 0) moved = cells;
  }
  ASSERT_EQ(moved.size(), 8u);
  ASSERT_EQ(head.size(), 8u);
  ASSERT_EQ(means.size(), 8u);
  for (size_t c = 2; c < 8; ++c) {
    const std::string name = head[c].substr(1, head[c].size() - 2);
    ASSERT_TRUE(du.count(name)) << name;
    const double mean = du[name].first / du[name].second;
    EXPECT_NEAR(std::stod(means[c]), mean, 0.006 * mean + 1e-300)
        << name;  // the table prints 3 digits
    EXPECT_EQ(std::stoi(moved[c]), static_cast<int>(disturbed[name].size())) << name;
  }
}

// Every figure says which run made it (issue 34): its title's second line is the run.
TEST_F(Experiment, EveryFigureNamesTheRunThatMadeIt) {
  const std::string gp = read(fixture() + "/plots.gp");
  const std::string caption = experiment_dir::run_caption(fixture_spec());
  EXPECT_NE(caption.find("seed 11"), std::string::npos) << caption;
  size_t titles = 0;
  for (size_t at = gp.find("set title"); at != std::string::npos;
       at = gp.find("set title", at + 1)) {
    ++titles;
    EXPECT_NE(gp.substr(at, gp.find('\n', at) - at).find(caption), std::string::npos)
        << gp.substr(at, 200);
  }
  EXPECT_GE(titles, 2u);  // Fig. 6 and Fig. 7, in png and svg
}

TEST_F(Experiment, SameSeedTwiceGivesTheSameTable) {
  const std::string dir = fresh_dir("again");
  const auto outcome = run_experiment(fixture_spec(), dir);
  ASSERT_TRUE(outcome) << outcome.error();
  EXPECT_TRUE(outcome->complete);
  EXPECT_EQ(read(dir + "/table1.md"), read(fixture() + "/table1.md"));
  EXPECT_EQ(read(dir + "/results.csv"), read(fixture() + "/results.csv"));
}

TEST_F(Experiment, TwoShardsMergedEqualOneRun) {
  std::vector<std::string> shards;
  for (int k = 0; k < 2; ++k) {
    ExperimentSpec spec = fixture_spec();
    spec.shard = k;
    spec.shards = 2;
    spec.piles_from = fixture();
    shards.push_back(fresh_dir("shard" + std::to_string(k)));
    const auto outcome = run_experiment(spec, shards.back());
    ASSERT_TRUE(outcome) << outcome.error();
    EXPECT_EQ(outcome->piles_done, 3);
  }
  const std::string merged = fresh_dir("merged");
  const CliRun r = adom("experiment merge " + shards[0] + " " + shards[1] + " --out " + merged);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(read(merged + "/table1.md"), read(fixture() + "/table1.md"));
  EXPECT_EQ(read(merged + "/results.csv"), read(fixture() + "/results.csv"));
  EXPECT_EQ(read(merged + "/fig6.dat"), read(fixture() + "/fig6.dat"));

  EXPECT_NE(read(shards[0] + "/experiment.json").find("\"pilesFrom\": \"" + fixture() + "\""),
            std::string::npos);
  // The piles are named by how they were made, not only by the folder: the fixture's own seed,
  // count, box range and engine; a run reading the shard's piles names the same origin.
  v1::ExperimentManifest source, shard;
  ASSERT_TRUE(io::parse_json(read(fixture() + "/experiment.json"), source));
  ASSERT_TRUE(io::parse_json(read(shards[0] + "/experiment.json"), shard));
  ASSERT_TRUE(shard.has_piles_origin());
  EXPECT_EQ(shard.piles_origin().seed(), source.seed());
  EXPECT_EQ(shard.piles_origin().piles(), source.piles());
  EXPECT_EQ(shard.piles_origin().min_objects(), source.min_objects());
  EXPECT_EQ(shard.piles_origin().max_objects(), source.max_objects());
  EXPECT_EQ(shard.piles_origin().engine(), source.engine());
  EXPECT_EQ(shard.piles_origin().physics_size(), source.physics_size());
  EXPECT_FALSE(source.has_piles_origin());

  // A failed merge leaves nothing behind.
  const std::string half_dir = fresh_dir("half");
  const CliRun half = adom("experiment merge " + shards[0] + " --out " + half_dir);
  EXPECT_EQ(half.code, 2);
  EXPECT_NE(half.err.find("pile 2 is in none"), std::string::npos) << half.err;
  EXPECT_FALSE(fs::exists(half_dir));
  const std::string twice_dir = fresh_dir("twice");
  const CliRun twice = adom("experiment merge " + shards[0] + " " + shards[1] + " " + shards[0] +
                            "/ --out " + twice_dir);
  EXPECT_EQ(twice.code, 2);
  EXPECT_NE(twice.err.find("is named twice"), std::string::npos) << twice.err;
  EXPECT_FALSE(fs::exists(twice_dir));
}

TEST_F(Experiment, PilesFromRefusesPilesOfAnotherSeed) {
  ExperimentSpec spec = fixture_spec();
  spec.seed = 12;
  spec.piles_from = fixture();
  const auto by_manifest = run_experiment(spec, fresh_dir("other-seed"));
  ASSERT_FALSE(by_manifest);
  EXPECT_NE(by_manifest.error().find("holds the piles of seed 11"), std::string::npos)
      << by_manifest.error();
  // Without a manifest, each pile's own seed is checked.
  const std::string bare = fresh_dir("bare-piles");
  fs::create_directories(bare);
  fs::copy(fixture() + "/piles", bare + "/piles", fs::copy_options::recursive);
  spec.piles_from = bare;
  const auto by_pile = run_experiment(spec, fresh_dir("other-seed-bare"));
  ASSERT_FALSE(by_pile);
  EXPECT_NE(by_pile.error().find("was drawn from"), std::string::npos) << by_pile.error();
}

TEST_F(Experiment, AResumedRunEqualsAnUninterruptedOne) {
  ExperimentSpec spec = fixture_spec();
  spec.piles_from = fixture();
  spec.threads = 1;
  const std::string dir = fresh_dir("resumed");
  const auto first = run_experiment(spec, dir, [](const Progress& p) { return p.done < 2; });
  ASSERT_TRUE(first) << first.error();
  EXPECT_FALSE(first->complete);
  EXPECT_EQ(first->piles_done, 2);
  EXPECT_FALSE(fs::exists(dir + "/table1.md"));
  int resumed = -1;
  const auto second =
      run_experiment(spec, dir, [&](const Progress& p) { return resumed = p.resumed, true; });
  ASSERT_TRUE(second) << second.error();
  EXPECT_TRUE(second->complete);
  EXPECT_EQ(resumed, 2);
  EXPECT_EQ(read(dir + "/table1.md"), read(fixture() + "/table1.md"));
  EXPECT_EQ(read(dir + "/results.csv"), read(fixture() + "/results.csv"));
}

TEST_F(Experiment, RefusesADirectoryHoldingAnotherExperiment) {
  ExperimentSpec spec = fixture_spec();
  spec.seed = 12;
  const auto r = run_experiment(spec, fixture());
  ASSERT_FALSE(r);
  // The field that differs is named, the directory's value first.
  EXPECT_NE(
      r.error().find("different experiment (its experiment.json -> this run: seed: 11 -> 12)"),
      std::string::npos)
      << r.error();
}

TEST_F(Experiment, ManifestRecordsTheEngineAndEveryPhysicsParameter) {
  const std::string manifest = read(fixture() + "/experiment.json");
  const ExperimentSpec spec = fixture_spec();
  EXPECT_NE(manifest.find("\"engine\": \"" + spec.physics.engine + "\""), std::string::npos)
      << manifest;
  for (const auto& [key, value] : physics_param_list(spec.physics))
    EXPECT_NE(manifest.find("\"" + key + "="), std::string::npos) << key;
}

TEST_F(Experiment, RefusesToResumeWithAnotherEngine) {
  ExperimentSpec spec = fixture_spec();
  const std::string was = spec.physics.engine;
  spec.physics.engine = was == "mujoco" ? "simbody" : "mujoco";
  const auto r = run_experiment(spec, fixture());
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().find("engine: \"" + was + "\" -> \"" + spec.physics.engine + "\""),
            std::string::npos)
      << r.error();
}

TEST_F(Experiment, RefusesToMergeShardsOfAnotherEngine) {
  // A copy of the run whose manifest says another engine: merging it with the run is refused.
  const std::string other = fresh_dir("other-engine");
  fs::copy(fixture(), other, fs::copy_options::recursive);
  std::string manifest = read(other + "/experiment.json");
  const std::string engine = "\"engine\": \"" + fixture_spec().physics.engine + "\"";
  ASSERT_NE(manifest.find(engine), std::string::npos);
  manifest.replace(manifest.find(engine), engine.size(), "\"engine\": \"elsewhere\"");
  std::ofstream(other + "/experiment.json") << manifest;
  const CliRun r =
      adom("experiment merge " + fixture() + " " + other + " --out " + fresh_dir("mixed"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("engine: \"" + fixture_spec().physics.engine + "\" -> \"elsewhere\""),
            std::string::npos)
      << r.err;
}

TEST_F(Experiment, PlotsAreImagesWithLabelledAxes) {
  for (const char* name : {"fig6", "fig7-full", "fig7-partial"}) {
    const std::string png = read(fixture() + "/" + name + ".png");
    ASSERT_GT(png.size(), 1000u) << name;
    EXPECT_EQ(png.substr(1, 3), "PNG") << name;
    const std::string svg = read(fixture() + "/" + name + ".svg");
    EXPECT_NE(svg.find("<svg"), std::string::npos) << name;
    EXPECT_NE(svg.find(std::string(name) == "fig6" ? "piles" : "boxes"), std::string::npos) << name;
  }
}

// Each plotted series' title and style, in plots.gp's first `plot` of each figure (the PNG one).
std::map<std::string, std::string> plotted_styles(const std::string& script,
                                                  const std::string& data, const std::string& dir) {
  std::istringstream header(read(dir + "/" + data).substr(0, read(dir + "/" + data).find('\n')));
  std::vector<std::string> columns;
  for (std::string c; std::getline(header, c, '\t');) columns.push_back(c);
  const size_t at = script.find("plot '" + data + "'");
  EXPECT_NE(at, std::string::npos) << data;
  const std::string line = script.substr(at, script.find('\n', at) - at);
  std::map<std::string, std::string> styles;
  for (size_t c = 2; c <= columns.size(); ++c) {
    const std::string head = "title columnhead(" + std::to_string(c) + ")";
    const size_t t = line.find(head);
    if (t == std::string::npos) continue;
    const size_t lc = line.find("lc rgb", t);
    const size_t end = std::min(line.find(", ''", t), line.size());
    std::string name = columns[c - 1];
    name = name.substr(1, name.size() - 2);  // quoted in the data file
    styles[name] = line.substr(lc, end - lc);
  }
  return styles;
}

TEST_F(Experiment, EveryLegendEntryIsPlottedInOneColourPerSelector) {
  const std::string script = read(fixture() + "/plots.gp");
  const auto fig6 = plotted_styles(script, "fig6.dat", fixture());
  ASSERT_EQ(fig6.size(), 6u);  // 3 selectors x 2 modes, every column of fig6.dat
  std::set<std::string> colours;
  for (const std::string sel : {"CHA", "DBA", "KBA"}) {
    const std::string full = fig6.at(sel + " full"), partial = fig6.at(sel + " partial");
    const std::string colour = full.substr(0, full.find(" dt"));
    EXPECT_EQ(colour, partial.substr(0, partial.find(" dt"))) << sel;  // one colour per selector
    EXPECT_NE(full.substr(full.find(" dt")), partial.substr(partial.find(" dt"))) << sel;
    colours.insert(colour);
    for (const std::string mode : {"full", "partial"}) {
      // Fig. 7: the selector's colour, solid, with a marker of its own in the legend.
      const auto fig7 = plotted_styles(script, "fig7-" + mode + ".dat", fixture());
      EXPECT_EQ(fig7.size(), 3u);
      EXPECT_EQ(fig7.at(sel + " " + mode), colour) << sel << " " << mode;
    }
  }
  EXPECT_EQ(colours.size(), 3u);
  for (const std::string mode : {"full", "partial"}) {
    const size_t at = script.find("plot 'fig7-" + mode + ".dat'");
    const std::string line = script.substr(at, script.find('\n', at) - at);
    std::set<std::string> markers;
    for (size_t p = line.find(" pt "); p != std::string::npos; p = line.find(" pt ", p + 1))
      markers.insert(line.substr(p, line.find(' ', p + 4) - p));
    EXPECT_EQ(markers.size(), 3u) << line;                     // one marker per selector
    EXPECT_EQ(line.find(" dt 2"), std::string::npos) << line;  // no dashes within one mode
    // The x range is the bins filled: it starts at the first bin (the boxes that did not move).
    EXPECT_NE(script.find("set xrange [1e-06:"), std::string::npos);
  }
  // Fig. 7's data closes its last bin: one edge row more than bins, the last one empty.
  std::istringstream bins(read(fixture() + "/fig7-full.dat"));
  std::vector<std::string> lines;
  for (std::string l; std::getline(bins, l);) lines.push_back(l);
  ASSERT_EQ(lines.size(), 1u + 42u);
  EXPECT_EQ(lines.back().substr(lines.back().find('\t')), "\t0\t0\t0");
}

TEST(ExperimentFlags, BadFlagsGiveASentenceAndExitCode2) {
  const std::string out = " --out " + fresh_dir("bad");
  const std::vector<std::pair<std::string, std::string>> cases{
      {"--selectors cha,xyz", "xyz"},
      {"--piles 0", "piles"},
      {"--shard 2/2", "shard"},
      {"--shard x", "shard"},
      {"--knowledge full,sideways", "sideways"},
      {"--param kba.nonsense=1", "nonsense"},
      {"--param dba.horizon=-1", "horizon"},
      {"--min-objects 9 --max-objects 8", "object counts"},
      {"--piles-from /nonexistent/adom", "not a readable directory"},
  };
  for (const auto& [flags, word] : cases) {
    const CliRun r = adom("experiment " + flags + out);
    EXPECT_EQ(r.code, 2) << flags << ": " << r.err;
    EXPECT_NE(r.err.find(word), std::string::npos) << flags << ": " << r.err;
  }
  const CliRun merge = adom("experiment merge /nonexistent/adom --out " + fresh_dir("m"));
  EXPECT_EQ(merge.code, 2);
  EXPECT_NE(merge.err.find("not an experiment directory"), std::string::npos) << merge.err;
}

// A task experiment resumes, shards and merges as Table I does: two shards merged give the one
// run's steps and table byte for byte, and every task ends in exactly one end row.
TEST(TaskExperiment, TwoShardsMergedEqualOneRun) {
  const std::string flags =
      "experiment --task retrieve --piles 3 --seed 5 --min-objects 5 --max-objects 6 "
      "--planners greedy:kba,retrieve --knowledge full --engine mujoco --no-timing --out ";
  const std::string one = fresh_dir("task-one"), a = fresh_dir("task-a"), b = fresh_dir("task-b");
  ASSERT_EQ(adom(flags + one).code, 0);
  ASSERT_EQ(adom(flags + a + " --shard 0/2").code, 0);
  ASSERT_EQ(adom(flags + b + " --shard 1/2").code, 0);
  const std::string merged = fresh_dir("task-merged");
  const CliRun m = adom("experiment merge " + a + " " + b + " --out " + merged);
  ASSERT_EQ(m.code, 0) << m.err;
  EXPECT_NE(m.out.find("tasks.md"), std::string::npos);
  EXPECT_EQ(read(merged + "/steps.csv"), read(one + "/steps.csv"));
  EXPECT_EQ(read(merged + "/tasks.md"), read(one + "/tasks.md"));
  const auto rows = *task_rows_from_csv(read(one + "/steps.csv"));
  std::map<std::pair<int, std::string>, int> ends;
  for (const TaskRow& r : rows)
    if (r.end()) {
      ++ends[{r.pile, r.planner}];
      EXPECT_TRUE(r.target_removed) << r.pile << " " << r.planner;
    }
  EXPECT_EQ(ends.size(), 6u);
  for (const auto& [key, n] : ends) EXPECT_EQ(n, 1);
  // Each flag belongs to one kind of experiment.
  EXPECT_EQ(adom("experiment --task clear --selectors kba --out " + fresh_dir("x")).code, 2);
  EXPECT_EQ(adom("experiment --planners greedy --out " + fresh_dir("x")).code, 2);
  EXPECT_EQ(adom("experiment --task clear --planners nope --out " + fresh_dir("x")).code, 2);
}

}  // namespace
}  // namespace adom
