// SPDX-License-Identifier: Apache-2.0
// `view`: a live session's pile as adom view's 3-D page (docs/view.md), with a selector's ranks
// when one is named.

#include <stdexcept>

#include "adom/io/proto.h"
#include "adom/scene_io.h"
#include "adom/view_page.h"
#include "commands.h"

namespace adom::client {

int view(Connection& c, const Options& o) {
  v1::GetSceneRequest get;
  get.set_session_id(o.session);
  const auto now = c.call<v1::GetSceneRequest, v1::GetSceneResponse>(
      "GetScene", get, &v1::PileService::Stub::GetScene);
  PageContent page;
  auto scene = io::from_proto(now.scene());
  if (!scene) throw std::runtime_error("the server's scene: " + scene.error());
  page.scene = std::move(scene).value();
  page.title = "session " + o.session;
  if (!o.poses.empty() && !o.view_selector.empty())
    throw std::invalid_argument(
        "--poses shows the pile before the recorded removal and --selector ranks the pile now: "
        "give one of them");
  if (!o.poses.empty()) {  // a removal recorded by `watch --record-poses`, played back
    auto playback = io::load_removal_playback(o.poses);
    if (!playback) throw std::invalid_argument("--poses: " + playback.error());
    page.scene = std::move(playback->before);
    page.removed = playback->removed;
    page.frames = std::move(playback->frames);
  }
  if (!o.view_selector.empty()) {
    Options chosen = o;
    chosen.selector = o.view_selector;
    const auto listed = c.call<v1::ListSelectorsRequest, v1::ListSelectorsResponse>(
        "ListSelectors", {}, &v1::PileService::Stub::ListSelectors);
    for (const auto& d : listed.selectors())
      if (d.name() == chosen.selector)
        page.higher_wins = d.higher_wins(), page.rank_unit = d.rank_unit();
    const v1::SelectResult r = c.call<v1::SelectObjectRequest, v1::SelectObjectResponse>(
                                    "SelectObject", select_request(chosen, o.session),
                                    &v1::PileService::Stub::SelectObject)
                                   .result();
    for (const v1::SelectorRank& rank : r.ranks()) page.ranks[rank.id()] = rank.rank();
    if (r.has_selected()) page.selected = r.selected();
    if (r.has_direction())
      page.direction = Eigen::Vector3d(r.direction().x(), r.direction().y(), r.direction().z());
    page.title += ", " + chosen.selector + " (" +
                  (o.knowledge.empty() ? std::string("the session's knowledge") : o.knowledge) +
                  ")";
  }
  if (auto written = write_text_file(o.view_out, view_page(page)); !written)
    throw std::runtime_error(written.error());
  return 0;
}

}  // namespace adom::client
