// SPDX-License-Identifier: Apache-2.0
#include "cli/task_commands.h"

#include <spdlog/spdlog.h>

#include <iostream>

#include "adom/input_check.h"
#include "adom/io/proto.h"
#include "adom/io/task_proto.h"
#include "adom/scene_io.h"
#include "adom/task.h"
#include "cli/bad_input.h"
#include "cli/input_warning.h"
#include "cli/progress.h"

namespace adom::cli {
namespace {

void add_task_options(CLI::App* app, TaskCommands& c, PhysicsOptions& physics) {
  app->add_option("--scene", c.scene, "scene file (at rest)")->required();
  app->add_option("--planner", c.planner,
                  "NAME or NAME:SELECTOR from `adom planners` (greedy:kba, lookahead:osea, "
                  "retrieve:osea, oracle)")
      ->capture_default_str();
  app->add_option("--param", c.params, "planner parameter key=value (repeatable)");
  app->add_option("--selector-param", c.selector_params,
                  "the planner's selector's parameter key=value (repeatable)");
  app->add_option("--knowledge", c.knowledge, "full|partial|perceived")->capture_default_str();
  app->add_option("--viewpoint", c.viewpoint,
                  "camera position x,y,z (m) for partial and perceived knowledge (default: the "
                  "default viewpoint of the pile as it stands at each step)")
      ->delimiter(',');
  app->add_option("--views", c.views,
                  "views at most per step: look again while the choice could carry unseen mass")
      ->capture_default_str();
  app->add_option("--depth-noise", c.depth_noise,
                  "perceived knowledge: depth noise k in sigma = k z^2, 1/m (1.425e-3: Kinect)")
      ->capture_default_str();
  app->add_option("--max-steps", c.max_steps, "removals at most")->capture_default_str();
  app->add_option("--hands", c.hands,
                  "2: a two-handed planner (adom planners) may hold a box while it lifts another "
                  "(docs/two-hands.md)")
      ->capture_default_str();
  app->add_flag("--stop-when-unsafe", c.stop_when_unsafe,
                "stop when the planner finds no safe option (default: take the least bad, go on)");
  app->add_flag("--scenes", c.scenes, "include the pile after every step in the JSON");
  app->add_option("--out", c.out, "write the JSON here instead of printing it");
  add_physics_options(app, physics);
}

PlannerChoice planner_choice(const TaskCommands& c) {
  PlannerChoice choice = need(planner_choice_from_string(c.planner));
  for (const std::string& t : c.params) need(parse_param(t, choice.params));
  for (const std::string& t : c.selector_params) need(parse_param(t, choice.selector.params));
  return choice;
}

// A step as it happens, on stderr: a clearing can take minutes.
bool log_step(const TaskStep& t) {
  spdlog::info(
      "step {}: removed box {}{} ({}{}; planned in {:.3g} s): max dU {:.4g} J, sum dU {:.4g} "
      "J{}, {} left",
      t.step, t.removed, t.held ? " holding box " + std::to_string(t.held) : "", t.plan.note,
      t.plan.safe ? "" : ", judged unsafe", t.plan.seconds, t.max_dU, t.sum_dU,
      t.collapse() ? " (a collapse)" : "", t.boxes_left);
  return true;
}

}  // namespace

bool TaskCommands::parsed() const {
  return clear->parsed() || retrieve->parsed() || planners->parsed();
}

void add_task_commands(CLI::App& app, TaskCommands& c, PhysicsOptions& physics) {
  c.clear = app.add_subcommand(
      "clear", "remove box after box with a planner until the pile is gone (docs/planners.md)");
  add_task_options(c.clear, c, physics);
  c.retrieve = app.add_subcommand(
      "retrieve", "free a target box with a planner: as few and as gentle removals as it can");
  add_task_options(c.retrieve, c, physics);
  c.retrieve->add_option("--target", c.target, "id of the box to retrieve")->required();
  c.planners =
      app.add_subcommand("planners", "list the registered planners, their traits and parameters");
}

int run_task_command(const TaskCommands& c, const PhysicsParams& physics) {
  if (c.planners->parsed()) {
    std::cout << io::to_json(io::to_proto(default_planner_registry().list())) << "\n";
    return 0;
  }
  check_writable(c.out, "--out");
  const PlannerChoice choice = planner_choice(c);
  auto planner = need(default_planner_registry().create(choice, {physics}));
  const PlannerTraits traits = default_planner_registry().find(choice.name)->traits;
  const Scene scene = need(load_scene(c.scene));
  TaskOptions options;
  options.goal.task = c.retrieve->parsed() ? Task::kRetrieve : Task::kClear;
  if (c.retrieve->parsed()) options.goal.target = c.target;
  options.observe.knowledge = need(knowledge_from_string(c.knowledge));
  options.observe.viewpoint = vector_option(c.viewpoint, "--viewpoint");
  options.observe.depth_noise = c.depth_noise;
  options.views = c.views;
  options.max_steps = c.max_steps;
  options.stop_when_unsafe = c.stop_when_unsafe;
  options.hands = c.hands;
  auto pile = simulated_pile(scene, physics);
  if (auto e = invalid_task_reason(*pile, options); !e.empty()) throw BadInput{e};
  const bool at_rest = accept_input(check_input(scene, physics), c.strict);
  const TaskOutcome outcome = need(run_task(*pile, *planner, traits, options, {}, log_step));
  io::TaskHeader header{choice.label(), traits, options.goal, options.observe.knowledge, scene};
  v1::TaskResult result = io::to_proto(header, outcome);
  result.set_input_at_rest(at_rest);
  if (!c.scenes)
    for (v1::TaskStep& s : *result.mutable_steps()) s.clear_after();
  const std::string json = io::to_json(result);
  if (c.out.empty())
    std::cout << json << "\n";
  else
    need(write_text_file(c.out, json));
  return 0;
}

}  // namespace adom::cli
