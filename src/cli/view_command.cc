// SPDX-License-Identifier: Apache-2.0
#include "cli/view_command.h"

#include "adom/io/proto.h"
#include "adom/observation.h"
#include "adom/scene_io.h"
#include "adom/selector_registry.h"
#include "cli/bad_input.h"
#include "cli/input_warning.h"

namespace adom::cli {

void add_view_command(CLI::App& app, ViewCommand& c) {
  c.run = app.add_subcommand(
      "view", "write a pile as a 3-D page that opens offline in a browser (docs/view.md)");
  c.run->add_option("--scene", c.scene, "scene file")->required();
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
}

int run_view_command(const ViewCommand& c, const PhysicsParams& physics) {
  check_writable(c.out, "--out");
  PageContent page;
  page.scene = need(load_scene(c.scene));
  (void)accept_input(check_input(page.scene), c.strict);
  page.title = c.scene;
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
