// SPDX-License-Identifier: Apache-2.0
// The `adom` command line as scripts use it: exit codes, error sentences and output keys.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "adom/io/proto.h"
#include "adom/scene_io.h"
#include "adom/version.h"
#include "test_utilities/cli_run.h"
#include "test_utilities/scenes.h"

namespace adom {
namespace {

using testing::adom;
using testing::CliRun;
using testing::scratch;

std::string write(const std::string& name, const std::string& text) {
  const auto path = scratch() / name;
  EXPECT_TRUE(write_text_file(path.string(), text));
  return path.string();
}

std::string support_scene() {
  return write("support.json", scene_to_json(testing::support_and_lone_box()));
}

// A file of `bytes` that takes no disk: a hole.
std::string sparse_file(const std::string& name, long long bytes) {
  const auto path = scratch() / name;
  std::filesystem::remove(path);
  EXPECT_TRUE(write_text_file(path.string(), "{"));
  std::filesystem::resize_file(path, static_cast<uintmax_t>(bytes));
  return path.string();
}

// One box more than adom takes (docs/limits.md): cubes in a row on the ground.
std::string too_big_scene() {
  Scene s;
  for (int k = 0; k <= kMaxBoxes; ++k)
    s.boxes.push_back(testing::aligned_box(k + 1, {0.2, 0.2, 0.2}, 0.3 * k, 0, 0));
  return write("too_big.json", scene_to_json(s));
}

// The documented 100 boxes is reachable on every engine (mujoco used to refuse it: its first
// contact buffer alone passed its memory bound), and perceived knowledge's own lower limit is
// declared, reported and refused up front with its sentence.
TEST(Cli, AHundredBoxesSettleOnEveryEngineAndPerceivedKnowledgeNamesItsLimit) {
  Scene grid;
  for (int k = 0; k < kMaxBoxes; ++k)
    grid.boxes.push_back(
        testing::aligned_box(k + 1, {0.3, 0.3, 0.2}, 0.4 * (k % 10), 0.4 * (k / 10), 0));
  const std::string scene = write("grid100.json", scene_to_json(grid));
  for (const std::string engine : {"simbody", "mujoco", "ode"}) {
    const CliRun r = adom("settle --scene " + scene + " --engine " + engine);
    EXPECT_EQ(r.code, 0) << engine << ": " << r.err;
    EXPECT_NE(r.out.find("\"rest\": true"), std::string::npos) << engine;
  }
  const CliRun perceived = adom("select --selector kba --knowledge perceived --scene " + scene);
  EXPECT_EQ(perceived.code, 2) << perceived.err;
  EXPECT_NE(perceived.err.find("perceived knowledge tells at most 30 boxes apart"),
            std::string::npos)
      << perceived.err;
  const CliRun engines = adom("engines");
  EXPECT_NE(engines.out.find("\"maxPerceivedBoxes\": 30"), std::string::npos) << engines.out;
  EXPECT_NE(engines.out.find("\"maxBoxes\": 100"), std::string::npos) << engines.out;
}

TEST(Cli, RemoveReportsTheDocumentedKeys) {
  const CliRun r = adom("remove --scene " + support_scene() + " --object 1");
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* key :
       {"\"removed\": 1", "\"rest\"", "\"maxDU\"", "\"sumDU\"", "\"objects\"", "\"dU\"", "\"dS\""})
    EXPECT_NE(r.out.find(key), std::string::npos) << key << " missing from " << r.out;
  v1::RemoveResult parsed;
  ASSERT_TRUE(io::parse_json(r.out, parsed));
  EXPECT_GT(parsed.max_du(), 100.0);  // box 2 (41.4 kg) falls 0.4 m: 162 J
}

// Physics that diverges on the pile is the caller's choice: exit 2 and the reason, as for any
// bad input, not "failed" (exit 1, adom's own failure).
TEST(Cli, PhysicsThatDivergesExitsTwoWithTheReason) {
  std::string physics;
  for (const auto& [key, value] : testing::kDivergingSimbodyPhysics) {
    char kv[96];
    std::snprintf(kv, sizeof kv, " --physics %s=%.17g", key.c_str(), value);
    physics += kv;
  }
  const CliRun r =
      adom("remove --scene " + support_scene() + " --object 2 --engine simbody" + physics);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("diverged"), std::string::npos) << r.err;
}

TEST(Cli, ContactsReportsTheDocumentedKeys) {
  const CliRun r = adom("contacts --scene " + support_scene());
  ASSERT_EQ(r.code, 0) << r.err;
  v1::ContactsResult parsed;
  ASSERT_TRUE(io::parse_json(r.out, parsed));
  ASSERT_EQ(parsed.objects_size(), 3);
  EXPECT_EQ(parsed.objects(1).id(), 2);
  ASSERT_EQ(parsed.objects(1).contacts_size(), 1);
  EXPECT_EQ(parsed.objects(1).contacts(0).other(), 1);
  EXPECT_NEAR(parsed.objects(1).contacts(0).normal().z(), -1.0, 1e-6);
  EXPECT_NE(r.out.find("\"depth\""), std::string::npos);
}

TEST(Cli, SelectShowsZeroAndFalseValuesAndTheKnowledgeEnum) {
  const CliRun r = adom("select --scene " + support_scene() + " --selector cha");
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* key :
       {"\"stopped\": false", "\"knowledge\": \"KNOWLEDGE_MODE_FULL\"", "\"exact\": true"})
    EXPECT_NE(r.out.find(key), std::string::npos) << key << " missing from " << r.out;
  // A box standing on the ground at z = 0 touches it at depth 0, which is printed, not dropped.
  const CliRun c = adom("contacts --scene " + support_scene());
  EXPECT_NE(c.out.find("\"depth\": 0,"), std::string::npos) << c.out;
}

// The hidden box of hidden_behind, seen in partial knowledge: the JSON reports the unknown space
// (its cells on request) and each observed box's hidden evidence; a second view finds box 2.
TEST(Cli, SelectReportsTheUnknownSpaceAndTakesMoreViews) {
  const std::string scene = write("hidden.json", scene_to_json(testing::hidden_behind()));
  const std::string base = "select --scene " + scene + " --selector osea --knowledge partial ";
  const CliRun r = adom(base + "--viewpoint 5,0,1 --unknown-cells");
  ASSERT_EQ(r.code, 0) << r.err;
  v1::SelectResult one;
  ASSERT_TRUE(io::parse_json(r.out, one));
  ASSERT_EQ(one.observed_size(), 1);
  EXPECT_GT(one.unknown().volume(), 0.008);  // box 2 (0.2 m cube) lies wholly in it
  EXPECT_NEAR(one.unknown().volume(), one.unknown().cells_size() * 8e-6, 1e-12);
  ASSERT_EQ(one.evidence_size(), 1);
  EXPECT_TRUE(one.evidence(0).may_carry_hidden());
  const CliRun two = adom(base + "--viewpoint 5,0,1 --viewpoint -5,0,1");
  ASSERT_EQ(two.code, 0) << two.err;
  v1::SelectResult both;
  ASSERT_TRUE(io::parse_json(two.out, both));
  EXPECT_EQ(both.observed_size(), 2);
  EXPECT_EQ(both.more_viewpoints_size(), 1);
  // --views 2: box 1 could carry unseen mass behind it, so the camera looks again.
  const CliRun looked = adom(base + "--viewpoint 5,0,1 --views 2");
  ASSERT_EQ(looked.code, 0) << looked.err;
  v1::SelectResult again;
  ASSERT_TRUE(io::parse_json(looked.out, again));
  EXPECT_EQ(again.more_viewpoints_size(), 1);
  EXPECT_LT(again.unknown().volume(), one.unknown().volume());
}

// --refine-poses reaches the perceived observer: Fig. 2 through Kinect-like noise perceives the
// plank 5 cm too low, inside what it leans on, and DBA simulates the motion of that overlap in
// every rollout. Refined, the same three boxes are observed and DBA's rank of every box falls
// (in truth removing the plank moves the others by 0.16 J; perceived: 2.6 J raw, 0.95 refined).
TEST(Cli, SelectRefinesPerceivedPosesOnRequest) {
  const std::string scene = write("fig2.json", scene_to_json(testing::fig2_scene()));
  const std::string base = "select --scene " + scene +
                           " --selector dba --engine mujoco --knowledge perceived --depth-noise "
                           "1.425e-3";
  const CliRun raw = adom(base);
  const CliRun refined = adom(base + " --refine-poses");
  ASSERT_EQ(raw.code, 0) << raw.err;
  ASSERT_EQ(refined.code, 0) << refined.err;
  v1::SelectResult a, b;
  ASSERT_TRUE(io::parse_json(raw.out, a));
  ASSERT_TRUE(io::parse_json(refined.out, b));
  ASSERT_EQ(a.ranks_size(), 3);
  ASSERT_EQ(b.ranks_size(), 3);
  for (int i = 0; i < 3; ++i) EXPECT_LT(b.ranks(i).rank(), a.ranks(i).rank()) << i;
}

TEST(Cli, RefusesBadViewsAndResolutionsWithASentence) {
  const std::string base = "select --scene " + support_scene() + " --selector kba ";
  for (const std::string& bad :
       {"--knowledge partial --views 0", "--knowledge partial --views 65",
        "--knowledge partial --unknown-resolution 0", "--knowledge partial --unknown-resolution -1",
        "--knowledge partial --unknown-resolution 1e-4", "--knowledge partial --viewpoint 1,2",
        "--knowledge partial --viewpoint 0,0,0.1",  // inside box 1
        "--knowledge perceived --viewpoint 3,0,1 --viewpoint 0,0,0.2"}) {
    const CliRun r = adom(base + bad);
    EXPECT_EQ(r.code, 2) << bad << ": " << r.err;
    EXPECT_TRUE(r.out.empty()) << bad;
    EXPECT_NE(r.err.find("adom: "), std::string::npos) << bad;
  }
}

// A misspelt command is named, with the nearest real one; a word near none is named alone.
TEST(Cli, AMisspeltCommandIsNamedWithTheNearestOne) {
  const CliRun typo = adom("generat --seed 3");
  EXPECT_EQ(typo.code, 2);
  EXPECT_NE(typo.err.find("no command 'generat' (did you mean 'generate'?)"), std::string::npos)
      << typo.err;
  const CliRun after_option = adom("--log-level warn selectr");
  EXPECT_NE(after_option.err.find("did you mean 'select'?"), std::string::npos) << after_option.err;
  const CliRun far = adom("xyzzy");
  EXPECT_EQ(far.code, 2);
  EXPECT_NE(far.err.find("no command 'xyzzy'; the commands are generate,"), std::string::npos)
      << far.err;
}

TEST(Cli, PluginSelectorsWorkOnTheCommandLine) {
  const std::string plugins = std::string("--plugin-dir ") + ADOM_PLUGIN_DIR + " ";
  const CliRun list = adom(plugins + "selectors");
  ASSERT_EQ(list.code, 0) << list.err;
  EXPECT_NE(list.out.find("\"top\""), std::string::npos);
  // support_and_lone_box: the carried box's top is highest (0.6 m).
  const CliRun sel = adom(plugins + "select --scene " + support_scene() + " --selector top");
  ASSERT_EQ(sel.code, 0) << sel.err;
  EXPECT_NE(sel.out.find("\"selected\": 2"), std::string::npos) << sel.out;
  const CliRun none = adom("select --scene " + support_scene() + " --selector top");
  EXPECT_EQ(none.code, 2);  // without the plug-in there is no such selector, and it says how
  EXPECT_NE(none.err.find("--plugin-dir"), std::string::npos) << none.err;
  // A global option after the command is read as the global option.
  const CliRun after = adom("select --scene " + support_scene() + " --selector top " + plugins);
  ASSERT_EQ(after.code, 0) << after.err;
  EXPECT_NE(after.out.find("\"selected\": 2"), std::string::npos) << after.out;
  EXPECT_EQ(adom("--plugin-dir /nonexistent selectors").code, 2);
}

TEST(Cli, VersionNamesTheProjectVersion) {
  const CliRun r = adom("--version");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out.rfind(std::string("adom ") + kVersion, 0), 0u) << r.out;
}

// The phase report: the simulated times of the phases are the settle time they make up, and the
// certificate runs its certify_time (1 s) on a pile at rest.
TEST(Cli, GenerateAndRemoveReportWhereTheTimeWent) {
  const std::string pile = (scratch() / "phases.json").string();
  const CliRun g = adom("generate --objects 6 --seed 3 --engine mujoco --out " + pile);
  ASSERT_EQ(g.code, 0) << g.err;
  v1::GenerateResult generated;
  ASSERT_TRUE(io::parse_json(g.out, generated)) << g.out;
  ASSERT_GE(generated.phases_size(), 3);
  EXPECT_EQ(generated.phases(0).name(), "drop");
  EXPECT_EQ(generated.phases(1).name(), "settle");
  double settling = 0.0;
  for (const v1::PhysicsPhase& p : generated.phases()) {
    EXPECT_GT(p.work(), 0) << p.name();
    EXPECT_GT(p.seconds(), 0.0) << p.name();
    if (p.name().rfind("certify", 0) != 0) settling += p.simulated_time();
  }
  EXPECT_NEAR(settling, generated.settle_time(), 1e-9);
  // mujoco's certificate, then ode's and simbody's (every other engine certifies by default),
  // each 1 s.
  ASSERT_GE(generated.phases_size(), 5);
  const int n = generated.phases_size();
  const v1::PhysicsPhase& own = generated.phases(n - 3);
  EXPECT_EQ(own.name(), "certify");
  EXPECT_NEAR(own.simulated_time(), 1.0, 0.011);
  for (const auto& [i, engine] : {std::pair{n - 2, "ode"}, std::pair{n - 1, "simbody"}}) {
    const v1::PhysicsPhase& other = generated.phases(i);
    EXPECT_EQ(other.name(), std::string("certify:") + engine);
    EXPECT_EQ(other.engine(), engine);
    EXPECT_NEAR(other.simulated_time(), 1.0, 0.011);
  }
  for (const v1::PhysicsPhase& p : generated.phases())
    if (p.name().rfind("certify:", 0) != 0) EXPECT_EQ(p.engine(), "mujoco") << p.name();
  EXPECT_EQ(generated.drop_engine(), "mujoco");
  EXPECT_EQ(generated.handoff_drift(), 0.0);

  const CliRun r = adom("remove --scene " + pile + " --object 1 --engine mujoco");
  ASSERT_EQ(r.code, 0) << r.err;
  v1::RemoveResult removed;
  ASSERT_TRUE(io::parse_json(r.out, removed));
  ASSERT_EQ(removed.phases_size(), removed.rest() ? 3 : 2);
  EXPECT_EQ(removed.phases(0).name(), "collapse");
  EXPECT_EQ(removed.phases(1).name(), "settle");
  EXPECT_NEAR(removed.phases(0).simulated_time() + removed.phases(1).simulated_time(),
              removed.settle_time(), 1e-9);
}

TEST(Cli, SameSeedTwiceWritesIdenticalFiles) {
  const std::string a = (scratch() / "a.json").string(), b = (scratch() / "b.json").string();
  ASSERT_EQ(adom("generate --objects 5 --seed 99 --out " + a).code, 0);
  ASSERT_EQ(adom("generate --objects 5 --seed 99 --out " + b).code, 0);
  EXPECT_EQ(*read_text_file(a), *read_text_file(b));
  EXPECT_TRUE(load_scene(a));
}

struct BadArgs {
  const char* name;
  std::string args;
  int code;
  const char* says;
};

class CliRejects : public ::testing::TestWithParam<BadArgs> {};

TEST_P(CliRejects, WithAnExitCodeAndASentence) {
  const CliRun r = adom(GetParam().args);
  EXPECT_EQ(r.code, GetParam().code) << r.err;
  EXPECT_NE(r.err.find(GetParam().says), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
}

INSTANTIATE_TEST_SUITE_P(
    BadInput, CliRejects,
    ::testing::Values(
        BadArgs{"malformed_json", "settle --scene " + write("bad.json", "{\"objects\": ["), 2,
                "JSON"},
        BadArgs{"missing_file", "contacts --scene /nonexistent.json", 2, "cannot read"},
        BadArgs{"render_not_png", "render --scene " + support_scene() + " --out x.jpg", 2,
                "--out x.jpg: render writes PNG; name the file *.png"},
        BadArgs{"truncated_json",
                "contacts --scene " + write("truncated.json", "{\n \"objects\": ["), 2,
                "not valid adom.v1.Scene JSON: line 2, column 14: syntax error"},
        BadArgs{"unknown_object", "remove --scene " + support_scene() + " --object 42", 2,
                "no box with id 42"},
        BadArgs{"bad_number", "generate --objects lots", 2, "lots"},
        // One set of limits: refused with the limit's sentence before any work, on every path.
        BadArgs{"too_many_objects", "generate --objects 101 --engine mujoco", 2,
                "at most 100 boxes a pile"},
        BadArgs{"experiment_too_many_objects",
                "experiment --piles 1 --max-objects 101 --out /tmp/never", 2,
                "at most 100 boxes a pile"},
        BadArgs{"too_many_boxes_in_a_scene", "contacts --scene " + too_big_scene(), 2,
                "at most 100 boxes a scene"},
        BadArgs{"too_many_boxes_to_select", "select --selector kba --scene " + too_big_scene(), 2,
                "at most 100 boxes a scene"},
        BadArgs{"unknown_engine", "generate --objects 5 --engine bullet", 2,
                "unknown physics engine 'bullet'"},
        BadArgs{"unknown_certify_engine", "generate --objects 5 --certify-engines mujoco,bullet", 2,
                "--certify-engines: unknown engine 'bullet' to certify with"},
        BadArgs{"none_among_certify_engines", "generate --objects 5 --certify-engines none,ode", 2,
                "--certify-engines: 'none' (no other engine certifies) cannot be named with"},
        BadArgs{"all_among_certify_engines", "generate --objects 5 --certify-engines ode,all", 2,
                "--certify-engines: 'all' (every engine certifies) cannot be named with"},
        BadArgs{"negative_certify_creep", "generate --objects 5 --certify-creep -0.001", 2,
                "--certify-creep: the creep bound must be in [0, 1] m/s (0: none)"},
        BadArgs{"misspelt_flag", "generate --seeed 7", 2,
                "adom generate: no option '--seeed' (did you mean '--seed'?)"},
        BadArgs{"misspelt_required_flag", "select --secne x.json --selector kba", 2,
                "adom select: no option '--secne' (did you mean '--scene'?)"},
        BadArgs{"not_a_number", "generate --objects abc", 2,
                "adom generate: --objects takes a whole number, not 'abc'"},
        BadArgs{"flag_without_value", "select --scene", 2, "adom select: --scene needs a value"},
        BadArgs{"no_command", "", 2, "adom: say which command; the commands are generate"},
        BadArgs{"unknown_drop_engine", "generate --objects 5 --drop-engine bullet", 2,
                "--drop-engine: unknown drop engine 'bullet'"},
        BadArgs{"experiment_unknown_drop_engine",
                "experiment --piles 1 --drop-engine bullet --out /tmp/never", 2,
                "--drop-engine: unknown drop engine 'bullet'"},
        BadArgs{"experiment_unknown_certify_engine",
                "experiment --piles 1 --certify-engines bullet --out /tmp/never", 2,
                "--certify-engines: unknown engine 'bullet' to certify with"},
        BadArgs{"ode_stepper_out_of_range",
                "settle --scene " + support_scene() + " --engine ode --physics stepper=2", 2,
                "parameter 'stepper' of engine 'ode' must be in [0, 1], not 2"},
        BadArgs{"ode_cfm_not_finite",
                "settle --scene " + support_scene() + " --engine ode --physics cfm=nan", 2,
                "parameter 'cfm' of engine 'ode' must be in"},
        BadArgs{"ode_unknown_key",
                "settle --scene " + support_scene() + " --engine ode --physics stiffness=1", 2,
                "engine 'ode' has no parameter 'stiffness'"},
        BadArgs{"unknown_physics_key",
                "settle --scene " + support_scene() + " --engine mujoco --physics stiffness=1", 2,
                "engine 'mujoco' has no parameter 'stiffness'"},
        BadArgs{"physics_out_of_range",
                "remove --scene " + support_scene() +
                    " --object 1 --physics timestep=1 --engine mujoco",
                2, "parameter 'timestep' of engine 'mujoco' must be in"},
        BadArgs{"bad_rest_criterion", "run --physics max_time=-3", 2, "max_time must be in"},
        BadArgs{"physics_not_a_number",
                "select --scene " + support_scene() + " --selector dba --physics max_time=soon", 2,
                "needs a number"},
        BadArgs{"unknown_log_level", "--log-level nope run", 2, "nope"},
        BadArgs{"negative_seed", "generate --objects 5 --seed -1", 2, "--seed"},
        BadArgs{"negative_experiment_seed", "experiment --piles 1 --seed -1 --out /tmp/never", 2,
                "--seed"},
        BadArgs{"engine_as_physics_key", "generate --physics engine=1", 2, "--engine"},
        BadArgs{"negative_tolerance", "contacts --scene " + support_scene() + " --tolerance -1", 2,
                "tolerance"},
        BadArgs{"unwritable_out",
                "settle --scene " + support_scene() +
                    " --physics max_time=0.1 --out /nonexistent/x.json",
                2, "cannot write"},
        // Refused before the minute a 25-box pile takes to generate, not after it.
        BadArgs{"unwritable_generate_out", "generate --objects 25 --out /nonexistent/x.json", 2,
                "--out: cannot write /nonexistent/x.json: no folder /nonexistent"},
        // File reads are bounded before they allocate: a device that never ends, a sparse file
        // far larger than any scene.
        BadArgs{"scene_is_dev_zero", "select --selector kba --scene /dev/zero", 2,
                "larger than 64 MiB, the most adom reads of a file"},
        BadArgs{"scene_is_huge",
                "view --scene " + sparse_file("huge.json", 3LL << 30) + " --out " +
                    (scratch() / "huge.html").string(),
                2, "larger than 64 MiB"},
        BadArgs{"export_out_is_a_folder",
                "export --scene " + support_scene() + " --out " + scratch().string(), 2,
                "it is a folder"}),
    [](const ::testing::TestParamInfo<BadArgs>& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace adom
