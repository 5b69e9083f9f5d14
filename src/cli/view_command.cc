// SPDX-License-Identifier: Apache-2.0
#include "cli/view_command.h"

#include "adom/io/proto.h"
#include "adom/observation.h"
#include "adom/scene_io.h"
#include "adom/selector_registry.h"
#include "adom/v1/task.pb.h"
#include "cli/bad_input.h"
#include "cli/input_warning.h"

namespace adom::cli {

void add_view_command(CLI::App& app, ViewCommand& c) {
  c.run = app.add_subcommand(
      "view", "write a pile as a 3-D page that opens offline in a browser (docs/view.md)");
  c.run->add_option("--scene", c.scene, "scene file (with --task: the task's own pile by default)");
  c.run->add_option("--out", c.out, "HTML file to write")->required();
  c.run->add_option("--selector", c.selector, "colour the boxes by this selector's ranks");
  c.run
      ->add_option("--knowledge", c.knowledge,
                   "--selector's knowledge: full|partial|perceived (partial and perceived also "
                   "show the unknown space)")
      ->capture_default_str();
  c.run->add_option("--viewpoint", c.viewpoint, "partial or perceived knowledge's camera x,y,z")
      ->delimiter(',');
  c.run->add_option("--poses", c.poses,
                    "a removal to play back: the file of `adom remove --record-poses`");
  c.run->add_option("--task", c.task,
                    "a clearing to play back step by step: the JSON of `adom clear --scenes --out "
                    "F` (or retrieve)");
}

namespace {

// The task's steps as frames: after step k, the pile its removal left and every box gone by then.
void add_clearing(const std::string& path, PageContent& page) {
  const std::string text = need(read_text_file(path));
  v1::TaskResult result;
  if (auto p = io::parse_json(text, result); !p)
    throw BadInput{"--task: " + path + ": " + p.error()};
  if (page.scene.boxes.empty() && result.has_before())
    page.scene = need(io::validated_scene(result.before()));
  std::vector<int> gone;
  for (const v1::TaskStep& s : result.steps()) {
    if (!s.has_after())
      throw BadInput{"--task: " + path + " has no pile after step " + std::to_string(s.step()) +
                     " (write it with adom clear --scenes)"};
    gone.push_back(s.removed());
    if (s.has_held()) gone.push_back(s.held());  // the second hand lifted it after
    PoseFrame f;
    f.sim_time = s.step() - 1;
    f.boxes = need(io::from_proto(s.after())).boxes;
    f.gone = gone;
    const std::string held = s.has_held() ? " holding box " + std::to_string(s.held()) : "";
    char label[200];
    std::snprintf(label, sizeof label, "step %d: removed box %d%s, max dU %.3g J, %d left",
                  s.step(), s.removed(), held.c_str(), s.max_du(), s.boxes_left());
    f.label = label;
    page.frames.push_back(std::move(f));
  }
  page.clearing = true;
  page.title += (page.title.empty() ? "" : ", ") + result.planner() + " clearing, " +
                std::to_string(result.steps_size()) + " steps";
}

}  // namespace

int run_view_command(const ViewCommand& c, const PhysicsParams& physics) {
  check_writable(c.out, "--out");
  if (c.scene.empty() && c.task.empty()) throw BadInput{"view needs --scene (or --task)"};
  if (!c.poses.empty() && !c.task.empty())
    throw BadInput{"--poses and --task: one playback a page"};
  PageContent page;
  if (!c.scene.empty()) {
    page.scene = need(load_scene(c.scene));
    (void)accept_input(check_input(page.scene), c.strict);
    page.title = c.scene;
  }
  if (!c.task.empty()) add_clearing(c.task, page);
  if (!c.selector.empty()) {
    const SelectorRegistry& registry = default_registry();
    const auto selector = need(registry.create(c.selector, {}, {physics}));
    ObserveOptions observing;
    observing.knowledge = need(knowledge_from_string(c.knowledge));
    observing.viewpoint = vector_option(c.viewpoint, "--viewpoint");
    const Observation seen = need(observe(page.scene, observing));
    const Selection s = selector->rank(seen, {});
    for (const Rank& r : s.ranks) page.ranks[r.id] = r.rank;
    if (const SelectorInfo* info = registry.find(c.selector))
      page.rank_unit = info->rank_unit, page.higher_wins = info->higher_wins;
    page.selected = s.selected;
    page.direction = s.direction;
    if (seen.unknown) {
      page.unknown_cells = seen.unknown->cells();
      page.unknown_resolution = seen.unknown->resolution();
    }
    page.title += ", " + c.selector + " (" + c.knowledge + " knowledge)";
  }
  if (!c.poses.empty()) {
    RemovalPlayback playback = need(io::load_removal_playback(c.poses));
    if (!page.scene.find(playback.removed))
      throw BadInput{"--poses: the recording removes box " + std::to_string(playback.removed) +
                     ", which the scene does not have"};
    page.removed = playback.removed;
    page.frames = std::move(playback.frames);
  }
  need(write_text_file(c.out, view_page(page)));
  return 0;
}

}  // namespace adom::cli
