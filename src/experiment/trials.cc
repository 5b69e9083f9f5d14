// SPDX-License-Identifier: Apache-2.0
// One pile's trials (paper IV-B): each selector sees the pile through each knowledge mode, and
// its choice is removed from the *true* pile, which is then settled and measured.

#include <thread>

#include "adom/experiment.h"
#include "adom/limits.h"
#include "adom/random.h"
#include "adom/removal.h"
#include "adom/second_look.h"
#include "adom/selector_registry.h"

namespace adom {

uint64_t pile_seed(uint64_t seed, int pile) {
  return derive_seed(seed, static_cast<uint64_t>(pile));
}

namespace {

// Piles already run in parallel, so a selector that can use several threads gets one unless the
// user asked otherwise.
ParamValues single_threaded(const SelectorChoice& choice) {
  ParamValues values = choice.params;
  const SelectorInfo* info = default_registry().find(choice.name);
  if (info)
    for (const ParamSpec& p : info->params)
      if (p.name == "threads" && !values.count("threads")) values["threads"] = 1;
  return values;
}

}  // namespace

std::string ExperimentSpec::invalid_reason() const {
  if (piles < 1 || piles > 1000000) return "the number of piles must be in [1, 1000000]";
  if (knowledge.empty()) return "name at least one knowledge mode";
  if (task) {
    if (planners.empty()) return "name at least one planner (--planners)";
    for (const PlannerChoice& p : planners)
      if (auto made = default_planner_registry().create(p, {physics}); !made) return made.error();
    if (max_steps < 1 || max_steps > 10000) return "the step limit must be in [1, 10000]";
    if (hands != 1 && hands != 2) return "hands must be 1 or 2";
  } else {
    if (selectors.empty()) return "name at least one selector";
    for (const SelectorChoice& s : selectors)
      if (auto made = default_registry().create(s.name, single_threaded(s), {physics}); !made)
        return made.error();
  }
  if (!(depth_noise >= 0.0 && depth_noise <= 0.01)) return "depth noise must be in [0, 0.01] 1/m";
  PerceptionOptions perception;
  perception.uncertainty_pixels = uncertainty_pixels;
  if (auto e = perception.invalid_reason(); !e.empty()) return e;
  if (min_objects < 2 || max_objects > kMaxBoxes || min_objects > max_objects)
    return "object counts must satisfy 2 <= min <= max <= " + std::to_string(kMaxBoxes) +
           " (at most " + std::to_string(kMaxBoxes) + " boxes a pile, docs/limits.md)";
  if (shards < 1 || shard < 0 || shard >= shards) return "a shard is K/N with 0 <= K < N";
  if (threads < 0 || threads > 256) return "threads must be in [0, 256]";
  if (views < 1 || views > 64) return "views must be in [1, 64]";
  if (auto e = certify.invalid_reason(); !e.empty()) return e;
  return physics.invalid_reason();
}

Result<std::vector<ResultRow>> run_trials(const Scene& pile, int pile_index,
                                          const ExperimentSpec& spec) {
  std::vector<ResultRow> rows;
  for (const SelectorChoice& choice : spec.selectors) {
    auto selector = default_registry().create(choice.name, single_threaded(choice), {spec.physics});
    if (!selector) return Error{selector.error()};
    for (const Knowledge mode : spec.knowledge) {
      ObserveOptions options;
      options.knowledge = mode;
      options.hidden_contacts_known = spec.hidden_contacts_known;
      options.perception.refine_poses = spec.refine_poses;
      options.perception.uncertainty_pixels = spec.uncertainty_pixels;
      options.depth_noise = spec.depth_noise;
      const auto looked =
          select_with_views(pile, options, **selector, spec.views, {}, StopCondition{});
      if (!looked) return Error{"pile " + std::to_string(pile_index) + ": " + looked.error()};
      const Selection& selection = looked->selection;
      ResultRow base;
      base.pile = pile_index;
      base.seed = pile.seed.value_or(0);
      base.objects = static_cast<int>(pile.boxes.size());
      base.selector = choice.name;
      base.knowledge = mode;
      base.selected = selection.selected;
      base.seconds = spec.timing ? selection.seconds : 0.0;
      base.views = 1 + static_cast<int>(looked->observation.more_viewpoints.size());
      if (!selection.selected) {
        rows.push_back(base);
        continue;
      }
      const auto removal = remove_box(pile, *selection.selected, spec.physics);
      if (!removal) return Error{"pile " + std::to_string(pile_index) + ": " + removal.error()};
      base.rest = removal->rest;
      for (const BoxDisturbance& d : removal->disturbance.boxes) {
        ResultRow row = base;
        row.object = d.id;
        row.dU = d.dU;
        row.dS = d.dS;
        rows.push_back(row);
      }
    }
  }
  return rows;
}

}  // namespace adom
