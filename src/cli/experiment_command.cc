// SPDX-License-Identifier: Apache-2.0
#include "cli/experiment_command.h"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>

#include "adom/experiment.h"
#include "adom/selector_registry.h"
#include "cli/bad_input.h"
#include "cli/perception_flags.h"

namespace adom::cli {
namespace {

std::pair<int, int> parse_shard(const std::string& text) {
  int k = -1, n = 0;
  char extra = 0;
  if (std::sscanf(text.c_str(), "%d/%d%c", &k, &n, &extra) != 2 || n < 1 || k < 0 || k >= n)
    throw BadInput{"--shard takes K/N with 0 <= K < N (e.g. 0/4), not '" + text + "'"};
  return {k, n};
}

// --param NAME.key=value for a task: NAME is a planner's label (lookahead:osea) or its name.
void add_planner_param(const std::string& p, std::vector<PlannerChoice>& planners) {
  const size_t dot = p.find('.');
  bool found = false;
  for (PlannerChoice& c : planners)
    if (dot != std::string::npos && (c.label() == p.substr(0, dot) || c.name == p.substr(0, dot))) {
      need(parse_param(p.substr(dot + 1), c.params));
      found = true;
    }
  if (!found)
    throw BadInput{"--param takes planner.key=value for a planner of --planners, not '" + p + "'"};
}

ExperimentSpec spec_from(const ExperimentCommand& c) {
  ExperimentSpec spec;
  spec.piles = c.piles;
  spec.seed = c.seed;
  spec.selectors.clear();
  for (const std::string& name : c.selectors) spec.selectors.push_back({name, {}});
  spec.knowledge.clear();
  for (const std::string& k : c.knowledge) spec.knowledge.push_back(need(knowledge_from_string(k)));
  // Each flag is for one kind of experiment: given to the other, it would be silently unused.
  if (c.task == "select" && c.run->count("--planners"))
    throw BadInput{"--planners is for --task clear or retrieve (select ranks with --selectors)"};
  if (c.task != "select" && c.run->count("--selectors"))
    throw BadInput{
        "--selectors is for --task select; a task's planners are named with --planners "
        "(greedy:kba, lookahead:osea, ...)"};
  if (c.task != "select") {
    spec.task = need(task_from_string(c.task));
    for (const std::string& p : c.planners)
      spec.planners.push_back(need(planner_choice_from_string(p)));
  }
  for (const std::string& p : c.params) {
    if (spec.task) {
      add_planner_param(p, spec.planners);
      continue;
    }
    const size_t dot = p.find('.');
    auto it =
        std::find_if(spec.selectors.begin(), spec.selectors.end(), [&](const SelectorChoice& s) {
          return dot != std::string::npos && s.name == p.substr(0, dot);
        });
    if (it == spec.selectors.end())
      throw BadInput{"--param takes selector.key=value for a selector of --selectors, not '" + p +
                     "'"};
    need(parse_param(p.substr(dot + 1), it->params));
  }
  spec.min_objects = c.min_objects;
  spec.max_objects = c.max_objects;
  std::tie(spec.shard, spec.shards) = parse_shard(c.shard);
  spec.threads = c.threads;
  spec.timing = !c.no_timing;
  spec.hidden_contacts_known = c.hidden_contacts_known;
  spec.views = c.views;
  spec.refine_poses = c.refine_poses;
  spec.piles_from = c.piles_from;
  spec.max_steps = c.max_steps;
  spec.hands = c.hands;
  spec.depth_noise = c.depth_noise;
  spec.uncertainty_pixels = c.uncertainty_pixels;
  spec.physics = physics_from(c.physics);
  spec.certify = certify_policy_from(c.generation);
  if (auto e = spec.invalid_reason(); !e.empty()) throw BadInput{e};
  return spec;
}

std::string duration(double s) {
  char buf[32];
  const long t = static_cast<long>(s);
  std::snprintf(buf, sizeof buf, "%ldh%02ldm%02lds", t / 3600, t / 60 % 60, t % 60);
  return buf;
}

// On a terminal: one line redrawn in place. Otherwise: a log line at most every 30 s.
ProgressMonitor progress_printer() {
  const bool tty = isatty(STDERR_FILENO);
  auto last = std::make_shared<double>(-1e9);
  return [tty, last](const Progress& p) {
    const int fresh = p.done - p.resumed;
    const double rate = p.seconds > 0 ? 60.0 * fresh / p.seconds : 0.0;
    const double left = rate > 0 ? 60.0 * (p.total - p.done) / rate : 0.0;
    if (tty) {
      std::fprintf(stderr, "\r  piles %d/%d  %.2f piles/min  %s left   %s", p.done, p.total, rate,
                   duration(left).c_str(), p.done == p.total ? "\n" : "");
    } else if (p.seconds - *last >= 30.0 || p.done == p.total) {
      *last = p.seconds;
      spdlog::info("experiment: {}/{} piles, {:.2f} piles/min, {} left", p.done, p.total, rate,
                   duration(left));
    }
    return true;
  };
}

}  // namespace

void add_experiment_command(CLI::App& app, ExperimentCommand& c) {
  c.run = app.add_subcommand("experiment",
                             "the paper's Section IV: Table I, Fig. 6 and Fig. 7 over many piles");
  c.run->add_option("--piles", c.piles, "number of piles")->capture_default_str();
  c.run->add_option("--seed", c.seed, "experiment seed (pile k: derive_seed(seed, k))")
      ->capture_default_str()
      ->check(kSeedCheck);
  c.run->add_option("--selectors", c.selectors, "comma-separated selector names")
      ->delimiter(',')
      ->capture_default_str();
  c.run
      ->add_option("--knowledge", c.knowledge,
                   "comma-separated knowledge modes: full, partial, perceived")
      ->delimiter(',')
      ->capture_default_str();
  c.run
      ->add_option("--task", c.task,
                   "select: one selection per pile (Table I); clear or retrieve: a whole task per "
                   "planner (docs/planners.md)")
      ->capture_default_str()
      ->check(CLI::IsMember({"select", "clear", "retrieve"}));
  c.run
      ->add_option("--planners", c.planners,
                   "clear and retrieve: comma-separated planners, NAME or NAME:SELECTOR")
      ->delimiter(',')
      ->capture_default_str();
  c.run->add_option("--max-steps", c.max_steps, "clear and retrieve: removals at most")
      ->capture_default_str();
  c.run
      ->add_option("--hands", c.hands,
                   "clear and retrieve: 2 lets two-handed planners hold a box (docs/two-hands.md)")
      ->capture_default_str();
  c.run
      ->add_option("--depth-noise", c.depth_noise,
                   "perceived knowledge: depth noise k in sigma = k z^2, 1/m (1.425e-3: Kinect)")
      ->capture_default_str();
  c.run->add_option("--param", c.params,
                    "selector.key=value (select) or planner.key=value (clear, retrieve); "
                    "repeatable");
  c.run->add_option("--min-objects", c.min_objects, "fewest boxes per pile")->capture_default_str();
  c.run->add_option("--max-objects", c.max_objects, "most boxes per pile")->capture_default_str();
  c.run
      ->add_option("--shard", c.shard,
                   "run only share K of N (0-based): piles k with (k-1) % N == K")
      ->capture_default_str();
  c.run->add_option("--threads", c.threads, "piles in parallel (0: one per core)")
      ->capture_default_str();
  c.run->add_option("--piles-from", c.piles_from,
                    "reuse the piles saved in this experiment directory");
  c.run
      ->add_option("--views", c.views,
                   "partial and perceived knowledge: views at most, a second look while the "
                   "pick could carry unseen mass (docs/unknown-space.md)")
      ->capture_default_str();
  c.run->add_flag("--hidden-contacts-known", c.hidden_contacts_known,
                  "partial knowledge: observed boxes' contacts with hidden boxes are known "
                  "(docs/selectors.md)");
  c.run->add_flag("--refine-poses", c.refine_poses, kRefinePosesHelp);
  c.run->add_option("--uncertainty-pixels", c.uncertainty_pixels, kUncertaintyPixelsHelp)
      ->capture_default_str();
  c.run->add_flag("--no-timing", c.no_timing,
                  "record runtimes as 0 so that outputs compare byte for byte");
  c.run->add_option("--out", c.out, "output directory (rerun with the same flags to resume)");
  add_physics_options(c.run, c.physics);
  add_generation_options(c.run, c.generation);
  c.merge = c.run->add_subcommand("merge", "combine shard directories into one report");
  c.merge->add_option("dirs", c.merge_dirs, "shard output directories")->required();
  c.merge->add_option("--out", c.out, "directory for the merged report")->required();
  c.run->require_subcommand(0, 1);
}

int run_experiment_command(const ExperimentCommand& c) {
  if (c.merge->parsed()) {
    need(merge_experiments(c.merge_dirs, c.out));
    const bool task = std::filesystem::exists(c.out + "/tasks.md");
    std::printf("%s/%s\n", c.out.c_str(), task ? "tasks.md" : "table1.md");
    return 0;
  }
  if (c.out.empty()) throw BadInput{"experiment: --out DIR is required"};
  const ExperimentSpec spec = spec_from(c);
  const auto outcome = need(run_experiment(spec, c.out, progress_printer()));
  if (!outcome.complete) return 1;
  std::printf("%s/%s\n", c.out.c_str(), spec.task ? "tasks.md" : "table1.md");
  return 0;
}

}  // namespace adom::cli
