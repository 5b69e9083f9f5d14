// SPDX-License-Identifier: Apache-2.0
// `adom`: the core library from the command line. Results go to stdout as protobuf JSON, logs to
// stderr. Exit codes: 0 success, 1 a failure while running, 2 bad input.

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <iostream>
#include <nlohmann/json.hpp>

#include "adom/contacts.h"
#include "adom/generator.h"
#include "adom/io/proto.h"
#include "adom/plugin_loader.h"
#include "adom/removal.h"
#include "adom/scene_io.h"
#include "adom/second_look.h"
#include "adom/selector_registry.h"
#include "adom/statics.h"
#include "adom/version.h"
#include "cli/bad_input.h"
#include "cli/experiment_command.h"
#include "cli/input_warning.h"
#include "cli/parse_errors.h"
#include "cli/perception_flags.h"
#include "cli/physics_options.h"
#include "cli/pile_stats_command.h"
#include "cli/progress.h"
#include "cli/rig_commands.h"
#include "cli/task_commands.h"
#include "cli/view_command.h"

namespace {

using adom::cli::add_generation_options;
using adom::cli::BadInput;
using adom::cli::need;
using adom::cli::PhysicsOptions;

void write_or_print(const std::string& path, const std::string& text) {
  if (path.empty()) {
    std::cout << text << "\n";
    return;
  }
  need(adom::write_text_file(path, text));
}

adom::v1::GenerateResult summary_of(const adom::GeneratedPile& g, const std::string& engine) {
  adom::v1::GenerateResult m;
  m.set_seed(g.pile.seed.value_or(0));
  m.set_objects(static_cast<int>(g.pile.boxes.size()));
  m.set_rest(g.rest);
  m.set_settle_time(g.settle_time);
  m.set_height(g.pile.boxes.empty() ? 0.0 : g.pile.bounds().max().z());
  m.set_potential_energy(g.pile.potential_energy());
  m.set_max_penetration(adom::max_penetration(g.pile));
  m.set_engine(engine);
  m.set_resettles(g.resettles);
  m.set_redraws(g.redraws);
  m.set_certified_drift(g.certificate.drift.distance);
  const adom::StaticEquilibrium statics = adom::static_equilibrium(g.pile);
  m.set_static_residual(std::max(statics.force_residual, statics.torque_residual));
  m.set_engine_rejections(g.engine_rejections);
  m.set_drop_engine(g.drop_engine);
  m.set_handoff_drift(g.handoff_drift.distance);
  for (const adom::PhysicsPhase& p : g.phases) *m.add_phases() = adom::io::to_proto(p);
  return m;
}

// Protobuf JSON omits an unset optional; scripts expect "selected": null for a refusal.
std::string select_json(const adom::v1::SelectResult& msg) {
  nlohmann::ordered_json j = nlohmann::ordered_json::parse(adom::io::to_json(msg));
  if (!msg.has_selected()) j["selected"] = nullptr;
  return j.dump(1);
}

// `--viewpoint x,y,z`, repeatable: the first view and the more_viewpoints.
void set_viewpoints(const std::vector<double>& values, adom::ObserveOptions& options) {
  if (values.size() % 3 != 0)
    throw BadInput{"--viewpoint takes x,y,z (each view its own --viewpoint)"};
  for (size_t k = 0; k < values.size(); k += 3) {
    const Eigen::Vector3d v(values[k], values[k + 1], values[k + 2]);
    if (k == 0)
      options.viewpoint = v;
    else
      options.more_viewpoints.push_back(v);
  }
}

}  // namespace

int main(int argc, char** argv) {
  spdlog::set_default_logger(spdlog::stderr_color_mt("adom"));
  CLI::App app{"adom: disassembling randomly piled objects with minimal perturbation"};
  app.require_subcommand(1);
  // Global options (--plugin-dir, --log-level) may also follow the command: "adom select ...
  // --plugin-dir DIR" is what users type.
  app.fallthrough();
  app.set_version_flag("--version", adom::version_line());
  std::string log_level = "info";
  std::string plugin_dir;
  app.add_option("--plugin-dir", plugin_dir,
                 "load selector plug-ins (*.so, adom/plugin.h) from this directory first")
      ->check(CLI::ExistingDirectory);
  bool strict = false;
  app.add_flag("--strict", strict,
               "refuse a scene given as input that is not at rest (select, contacts, remove, "
               "render, export, perceive) instead of warning");
  app.add_option("--log-level", log_level, "trace|debug|info|warn|error|off")
      ->capture_default_str()
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "critical", "off"}));

  PhysicsOptions physics_options;
  adom::cli::GenerationOptions generation;
  adom::PileSpec spec;
  std::string scene_path, out_path;
  double tolerance = adom::kDefaultContactTolerance;
  int object = 0;

  auto* gen = app.add_subcommand("generate",
                                 "generate and settle a random pile (the paper's distribution)");
  gen->add_option("--objects", spec.objects, "number of boxes (0: uniform in [5, 25])")
      ->capture_default_str();
  gen->add_option("--seed", spec.seed, "random seed")
      ->capture_default_str()
      ->check(adom::cli::kSeedCheck);
  gen->add_option("--out", out_path, "scene file to write (default: print the scene)");
  add_physics_options(gen, physics_options);
  add_generation_options(gen, generation);

  auto* run =
      app.add_subcommand("run", "the main job: generate the default pile and print its summary");
  run->add_option("--seed", spec.seed, "random seed")
      ->capture_default_str()
      ->check(adom::cli::kSeedCheck);
  add_physics_options(run, physics_options);
  add_generation_options(run, generation);

  auto* set = app.add_subcommand("settle", "let a scene come to rest");
  set->add_option("--scene", scene_path, "scene file")->required();
  set->add_option("--out", out_path, "scene file to write the settled scene to");
  add_physics_options(set, physics_options);

  auto* rem = app.add_subcommand("remove", "remove one box, settle, report the disturbance");
  rem->add_option("--scene", scene_path, "scene file")->required();
  rem->add_option("--object", object, "id of the box to remove")->required();
  rem->add_option("--out", out_path, "scene file to write the pile after removal to");
  int hold = 0;
  bool release = false;
  auto* hold_option = rem->add_option(
      "--hold", hold,
      "a second hand holds this box where it is while --object is lifted, then lifts it too "
      "(docs/two-hands.md)");
  rem->add_flag("--release", release,
                "with --hold: let the held box go afterwards instead of lifting it");
  std::string record_poses;
  rem->add_option("--record-poses", record_poses,
                  "write the boxes' poses while the pile settles (every 50 ms simulated) to this "
                  "file, for adom view --poses");
  add_physics_options(rem, physics_options);

  auto* con = app.add_subcommand("contacts", "list every box's contacts in a scene as given");
  con->add_option("--scene", scene_path, "scene file")->required();
  con->add_option("--tolerance", tolerance, "bodies closer than this (m) touch")
      ->capture_default_str();

  std::string selector_name, knowledge = "full";
  std::vector<double> viewpoint;
  std::vector<std::string> param_texts;
  auto* sel =
      app.add_subcommand("select", "rank the observed boxes with a selector and choose one");
  sel->add_option("--scene", scene_path, "scene file (at rest)")->required();
  sel->add_option("--selector", selector_name, "a name from `adom selectors`")->required();
  sel->add_option("--knowledge", knowledge, "full|partial|perceived")->capture_default_str();
  sel->add_option("--viewpoint", viewpoint,
                  "camera position x,y,z (m) for partial and perceived knowledge; repeat for "
                  "more views of the pile")
      ->delimiter(',');
  int views = 1;
  sel->add_option("--views", views,
                  "views in all: while the pick could carry unseen mass, look again from the "
                  "ring viewpoint that sees most beside it (docs/unknown-space.md)")
      ->capture_default_str();
  sel->add_option("--param", param_texts, "selector parameter key=value (repeatable)");
  adom::ObserveOptions observe_options;
  sel->add_flag("--hidden-contacts-known", observe_options.hidden_contacts_known,
                "partial knowledge: observed boxes' contacts with hidden boxes are known "
                "(docs/selectors.md)");
  sel->add_option("--depth-noise", observe_options.depth_noise,
                  "perceived knowledge: depth noise k in sigma = k z^2, 1/m (1.425e-3: Kinect)")
      ->capture_default_str();
  sel->add_flag("--refine-poses", observe_options.perception.refine_poses,
                adom::cli::kRefinePosesHelp);
  sel->add_option("--uncertainty-pixels", observe_options.perception.uncertainty_pixels,
                  adom::cli::kUncertaintyPixelsHelp)
      ->capture_default_str();
  sel->add_option("--unknown-resolution", observe_options.unknown.resolution,
                  "partial and perceived knowledge: the unknown space's cell edge, m, in "
                  "[0.005, 0.1] (default 0.02 partial, 0.03 perceived; docs/unknown-space.md)");
  bool unknown_cells = false;
  sel->add_flag("--unknown-cells", unknown_cells, "list the unknown space's cells in the JSON");
  add_physics_options(sel, physics_options);  // DBA's rollouts

  auto* list =
      app.add_subcommand("selectors", "list the registered selectors and their parameters");
  auto* engines = app.add_subcommand(
      "engines", "list the physics engines, their parameters and the rest criteria");
  adom::cli::ExperimentCommand experiment;
  adom::cli::add_experiment_command(app, experiment);
  adom::cli::RigCommands rig;
  adom::cli::add_rig_commands(app, rig);
  adom::cli::ViewCommand view;
  adom::cli::add_view_command(app, view);
  adom::cli::PileStatsCommand pile_stats;
  adom::cli::add_pile_stats_command(app, pile_stats);
  adom::cli::TaskCommands tasks;
  adom::cli::add_task_commands(app, tasks, physics_options);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const std::string sentence = adom::cli::parse_error_sentence(app, e, argc, argv, "adom");
    if (sentence.empty()) return app.exit(e);  // --help, --version
    std::cerr << sentence << "\n";
    return 2;
  }
  spdlog::set_level(spdlog::level::from_str(log_level));

  try {
    if (!plugin_dir.empty()) {
      adom::RigDrivers unused;  // the command line has no rig sessions
      need(adom::load_plugins(plugin_dir, adom::default_registry(), unused));
    }
    const adom::PhysicsParams physics = adom::cli::physics_from(physics_options);
    if (gen->parsed() || set->parsed() || rem->parsed())
      adom::cli::check_writable(out_path, "--out");
    if (rem->parsed()) adom::cli::check_writable(record_poses, "--record-poses");
    if (gen->parsed() || run->parsed()) {
      const adom::CertifyPolicy policy = adom::cli::certify_policy_from(generation);
      const auto progress = adom::cli::generation_progress(
          "generating the pile of seed " + std::to_string(spec.seed), physics, policy);
      const auto pile =
          need(adom::generate_pile(spec, physics, policy, progress.monitor, {}, progress.started));
      adom::cli::end_progress_line();
      spdlog::info(
          "generated {} boxes from seed {} with {} (certified at rest: {}, {} resettles, {} "
          "redraws, {:.2f} s simulated): {}",
          pile.pile.boxes.size(), spec.seed, physics.engine, pile.rest, pile.resettles,
          pile.redraws, pile.settle_time, adom::describe_phases(pile.phases));
      if (gen->parsed() && !out_path.empty())
        write_or_print(out_path, adom::scene_to_json(pile.pile));
      if (gen->parsed() && out_path.empty())
        write_or_print("", adom::scene_to_json(pile.pile));
      else
        write_or_print("", adom::io::to_json(summary_of(pile, physics.engine)));
    } else if (set->parsed()) {
      const auto scene = need(adom::load_scene(scene_path));
      const auto settled =
          adom::settle(scene, physics, adom::cli::generation_progress("settling the scene"));
      const auto certificate =
          settled.rest ? adom::certify_rest(settled.scene, physics,
                                            adom::cli::generation_progress("certifying its rest"))
                       : adom::RestCertificate{};
      adom::cli::end_progress_line();
      if (!out_path.empty()) write_or_print(out_path, adom::scene_to_json(settled.scene));
      write_or_print("", adom::io::to_json(adom::io::to_proto(settled, certificate)));
    } else if (rem->parsed()) {
      if (hold_option->count() && hold <= 0) throw BadInput{adom::bad_held_id(hold)};
      if (release && !hold_option->count())
        throw BadInput{"--release needs --hold: there is no held box to let go"};
      const adom::Hold held{hold, release};
      const auto scene = need(adom::load_scene(scene_path));
      if (!scene.find(object))
        throw BadInput{"no box with id " + std::to_string(object) + " in the scene"};
      if (auto why = adom::invalid_hold_reason(scene, object, held); !why.empty())
        throw BadInput{why};
      const bool at_rest = adom::cli::accept_input(adom::check_input(scene, physics), strict);
      adom::v1::PoseRecording recording;
      adom::GenerationClock clock;  // the settle and its certificate, one after the other
      double next = 0.0;
      const adom::SettleMonitor progress =
          adom::cli::generation_progress("removing box " + std::to_string(object));
      const auto record = [&](const adom::Simulation& sim) {
        (void)progress(sim);
        if (const double t = clock(sim); !record_poses.empty() && t >= next) {
          next = t + 0.05;
          adom::v1::PoseFrame* frame = recording.add_frames();
          frame->set_sim_time(t);
          *frame->mutable_scene() = adom::io::to_proto(sim.scene());
        }
        return true;
      };
      const auto removal = need(adom::remove_box(scene, object, held, physics, record));
      adom::cli::end_progress_line();
      if (!out_path.empty()) write_or_print(out_path, adom::scene_to_json(removal.after));
      if (!record_poses.empty()) {
        recording.set_removed(object);
        *recording.mutable_before() = adom::io::to_proto(scene);
        adom::v1::PoseFrame* last = recording.add_frames();  // where the pile came to rest
        last->set_sim_time(adom::simulated_time(removal.phases));
        *last->mutable_scene() = adom::io::to_proto(removal.after);
        need(adom::write_text_file(record_poses, adom::io::to_json(recording)));
      }
      adom::v1::RemoveResult result = adom::io::to_proto(removal);
      result.set_input_at_rest(at_rest);
      write_or_print("", adom::io::to_json(result));
    } else if (sel->parsed()) {
      adom::ParamValues values;
      for (const std::string& t : param_texts) need(adom::parse_param(t, values));
      const auto selector = need(adom::default_registry().create(selector_name, values, {physics}));
      const auto scene = need(adom::load_scene(scene_path));
      if (views < 1 || views > 64) throw BadInput{"--views must be in [1, 64]"};
      const bool at_rest = adom::cli::accept_input(adom::check_input(scene), strict);
      observe_options.knowledge = need(adom::knowledge_from_string(knowledge));
      set_viewpoints(viewpoint, observe_options);
      const auto looked = need(adom::select_with_views(scene, observe_options, *selector, views, {},
                                                       adom::StopCondition{}));
      adom::v1::SelectResult result =
          adom::io::to_proto(selector_name, looked.observation, looked.selection, unknown_cells);
      result.set_input_at_rest(at_rest);
      write_or_print("", select_json(result));
    } else if (pile_stats.run->parsed()) {
      return adom::cli::run_pile_stats_command(pile_stats);
    } else if (view.run->parsed()) {
      view.strict = strict;
      return adom::cli::run_view_command(view, physics);
    } else if (rig.parsed()) {
      rig.strict = strict;
      return adom::cli::run_rig_command(rig);
    } else if (tasks.parsed()) {
      tasks.strict = strict;
      return adom::cli::run_task_command(tasks, physics);
    } else if (experiment.run->parsed()) {
      return adom::cli::run_experiment_command(experiment);
    } else if (engines->parsed()) {
      write_or_print("", adom::io::to_json(adom::io::to_proto(adom::engine_registry())));
    } else if (list->parsed()) {
      write_or_print("", adom::io::to_json(adom::io::to_proto(adom::default_registry().list())));
    } else if (con->parsed()) {
      if (!(tolerance >= 0.0) || tolerance > 0.1)
        throw BadInput{"--tolerance must be in [0, 0.1] m"};
      adom::SceneLimits limits;
      limits.overlap_tolerance = std::max(limits.overlap_tolerance, tolerance);
      const auto scene = need(adom::load_scene(scene_path, limits));
      adom::v1::ContactsResult result = adom::io::to_proto(adom::find_contacts(scene, tolerance));
      result.set_input_at_rest(adom::cli::accept_input(adom::check_input(scene), strict));
      write_or_print("", adom::io::to_json(result));
    }
  } catch (const BadInput& e) {
    adom::cli::end_progress_line();
    std::cerr << "adom: " << e.message << "\n";
    return e.exit_code;
  } catch (const adom::SimulationDiverged& e) {  // the physics asked for: bad input
    adom::cli::end_progress_line();
    std::cerr << "adom: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    adom::cli::end_progress_line();
    std::cerr << "adom: failed: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
