// SPDX-License-Identifier: Apache-2.0
// The second look: an unsure pick, the ring viewpoint that sees most of the unknown space
// beside it, and the loop that looks again until sure or out of views.
#include "adom/second_look.h"

#include <cmath>

namespace adom {
namespace {

constexpr double kPi = 3.14159265358979323846;

const ObservedBox* picked(const Observation& obs, const Selection& selection) {
  return selection.selected ? obs.find(*selection.selected) : nullptr;
}

}  // namespace

std::string SecondLookOptions::invalid_reason() const {
  if (ring < 1 || ring > 360) return "the viewpoint ring must have 1 to 360 viewpoints";
  if (!(elevation_deg > 0.0 && elevation_deg < 90.0))
    return "the ring's elevation must be in (0, 90) deg";
  if (!(distance >= 0.0 && distance <= 1000.0)) return "the ring's distance must be in [0, 1000] m";
  if (!(unsure_mass >= 0.0 && unsure_mass <= 1e6)) return "unsure_mass must be in [0, 1e6] kg";
  return "";
}

Result<SecondLook> second_look(const Observation& obs, const Selection& selection,
                               const SecondLookOptions& options,
                               const std::vector<Eigen::Vector3d>& used) {
  if (auto e = options.invalid_reason(); !e.empty()) return Error{e};
  SecondLook out;
  const ObservedBox* pick = picked(obs, selection);
  if (!pick || !obs.unknown || pick->carried_mass_bound <= options.unsure_mass) return out;
  out.unsure = true;
  std::vector<Box> known;
  for (const ObservedBox& b : obs.boxes) known.push_back(b.box);
  std::vector<Eigen::Vector3d> targets;
  for (int face : pick->hidden_faces)
    for (const Eigen::Vector3d& p :
         unknown_points_beside(*obs.unknown, pick->box, face, HiddenOptions{}.reach))
      targets.push_back(p);
  // The ring: about the observed boxes' centre, as far as the default camera is from the pile.
  const Scene seen = obs.as_scene();
  const Eigen::Vector3d centre = seen.bounds().center();
  const double distance =
      options.distance > 0 ? options.distance : (default_viewpoint(seen) - centre).norm();
  const double elevation = options.elevation_deg * kPi / 180.0;
  for (int k = 0; k < options.ring; ++k) {
    const double azimuth = 2 * kPi * k / options.ring;
    const Eigen::Vector3d eye =
        centre + distance * Eigen::Vector3d(std::cos(elevation) * std::cos(azimuth),
                                            std::cos(elevation) * std::sin(azimuth),
                                            std::sin(elevation));
    if (!invalid_viewpoint_reason(seen, eye).empty()) continue;
    bool taken = false;
    for (const Eigen::Vector3d& u : used) taken |= (u - eye).norm() < 1e-6;
    if (taken) continue;
    int clear = 0;
    for (const Eigen::Vector3d& t : targets) clear += !sight_blocked(known, eye, t);
    if (!out.viewpoint || clear > out.cells_seen) out.viewpoint = eye, out.cells_seen = clear;
  }
  if (!out.viewpoint)
    return Error{"no viewpoint of the ring (" + std::to_string(options.ring) +
                 " around the pile) is free, above the ground and not yet used"};
  return out;
}

Result<LookedSelection> select_with_views(const Scene& truth, ObserveOptions options,
                                          const Selector& selector, int views,
                                          const SecondLookOptions& look,
                                          const StopCondition& stop) {
  if (views < 1 || views > 64) return Error{"views must be in [1, 64]"};
  if (auto e = look.invalid_reason(); !e.empty()) return Error{e};
  auto observation = observe(truth, options);
  if (!observation) return observation.failure();
  LookedSelection out{std::move(observation).value(), {}};
  out.selection = selector.rank(out.observation, stop);
  while (1 + static_cast<int>(out.observation.more_viewpoints.size()) < views &&
         !out.selection.stopped) {
    std::vector<Eigen::Vector3d> used{out.observation.viewpoint};
    used.insert(used.end(), out.observation.more_viewpoints.begin(),
                out.observation.more_viewpoints.end());
    auto next = second_look(out.observation, out.selection, look, used);
    if (!next) return next.failure();
    if (!next->unsure) break;
    options.more_viewpoints.push_back(*next->viewpoint);
    auto again = observe(truth, options);
    if (!again) return again.failure();
    out.observation = std::move(again).value();
    const double seconds = out.selection.seconds;
    out.selection = selector.rank(out.observation, stop);
    out.selection.seconds += seconds;  // a selection's time is every ranking it took
  }
  return out;
}

}  // namespace adom
