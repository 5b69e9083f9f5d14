// SPDX-License-Identifier: Apache-2.0
// Which way a lift leaves the pile (paper Section VI: the safest direction "as the centroid of
// the spherical polygon"): for each pile's KBA-family pick, is the gripper's sweep blocked
// straight up, along the centroid of the pick's free directions, or both? The simulated rig's
// sweep check (rig.h, sweep_blocker) decides. Figures for docs/results/two-hands.

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "adom/observe.h"
#include "adom/rig.h"
#include "adom/scene_io.h"
#include "adom/selector_registry.h"

int main(int argc, char** argv) {
  CLI::App app{"adom lift direction: straight up against the spherical polygon's centroid"};
  std::string dir;
  int piles = 500;
  std::vector<std::string> selectors{"kba", "kbar"}, modes{"full", "partial", "perceived"};
  app.add_option("--piles-from", dir, "an experiment directory (its piles/ folder)")->required();
  app.add_option("--piles", piles, "the first this many piles")->capture_default_str();
  app.add_option("--selectors", selectors)->delimiter(',')->capture_default_str();
  app.add_option("--knowledge", modes)->delimiter(',')->capture_default_str();
  bool list = false;
  app.add_flag("--list", list, "name every pick whose lift straight up is blocked, and by what");
  CLI11_PARSE(app, argc, argv);

  std::printf("%9s %9s %6s %8s %14s %14s %10s %14s\n", "selector", "knowledge", "picks", "tilted",
              "blocked up", "blocked along", "both", "mean tilt deg");
  for (const std::string& name : selectors)
    for (const std::string& mode : modes) {
      const auto selector = adom::default_registry().create(name);
      if (!selector) return std::fprintf(stderr, "%s\n", selector.error().c_str()), 2;
      int picks = 0, tilted = 0, up_blocked = 0, along_blocked = 0, both = 0;
      double tilt_sum = 0.0;
      for (int k = 1; k <= piles; ++k) {
        char file[64];
        std::snprintf(file, sizeof file, "/piles/pile-%05d.json", k);
        const auto scene = adom::load_scene(dir + file);
        if (!scene) continue;
        adom::ObserveOptions o;
        o.knowledge = *adom::knowledge_from_string(mode);
        const auto seen = adom::observe(*scene, o);
        if (!seen) continue;
        const adom::Selection s = (*selector)->rank(*seen, {});
        if (!s.selected || !s.direction) continue;
        ++picks;
        const double tilt = std::acos(std::clamp(s.direction->z(), -1.0, 1.0)) * 180.0 / M_PI;
        tilt_sum += tilt;
        tilted += tilt > 1.0;
        // The truth decides whether the way is clear, whatever the sensor saw.
        const auto blocker = adom::sweep_blocker(*scene, *s.selected, Eigen::Vector3d::UnitZ());
        const bool up = blocker.has_value();
        if (list && up)
          std::printf("  pile %d: %s's pick %d is blocked straight up by %d\n", k, name.c_str(),
                      *s.selected, *blocker);
        const bool along =
            adom::sweep_blocker(*scene, *s.selected, s.direction->normalized()).has_value();
        up_blocked += up, along_blocked += along, both += up && along;
      }
      std::printf("%9s %9s %6d %8d %14d %14d %10d %14.1f\n", name.c_str(), mode.c_str(), picks,
                  tilted, up_blocked, along_blocked, both, picks ? tilt_sum / picks : 0.0);
      std::fflush(stdout);
    }
}
