// SPDX-License-Identifier: Apache-2.0
#pragma once
// Long work made visible on the command line: a line rewritten in place on a terminal, a log
// line every few seconds otherwise. Silent for work shorter than the first interval.

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <memory>
#include <string>

#include "adom/generator.h"

namespace adom::cli {

/// A settle monitor reporting the simulated time of long work (a generation, a settle, a
/// removal): silent for the first interval. It never stops the work. `detail`, when given, is
/// read at each report (what is running now, what is left).
inline SettleMonitor generation_progress(std::string what,
                                         std::shared_ptr<const std::string> detail = nullptr) {
  struct State {
    std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now(), last = start;
    GenerationClock clock;
    bool tty = isatty(STDERR_FILENO) != 0;
  };
  auto state = std::make_shared<State>();
  return [state, what = std::move(what), detail](const Simulation& sim) {
    State& s = *state;
    const double simulated = s.clock(sim);
    const auto now = std::chrono::steady_clock::now();
    const double interval = s.tty ? 0.5 : 5.0;
    if (std::chrono::duration<double>(now - s.last).count() < interval) return true;
    s.last = now;
    const double wall = std::chrono::duration<double>(now - s.start).count();
    const std::string more = detail ? *detail : "";
    if (s.tty)
      std::fprintf(stderr, "\r%s: %.1f s simulated in %.0f s%s\033[K", what.c_str(), simulated,
                   wall, more.c_str());
    else
      spdlog::info("{}: {:.1f} s simulated in {:.0f} s{}", what, simulated, wall, more);
    return true;
  };
}

/// generate_pile's progress: the line says which engine runs which phase and what is left.
struct GenerationProgress {
  SettleMonitor monitor;
  PhaseStarted started;
};
inline GenerationProgress generation_progress(std::string what, const PhysicsParams& params,
                                              const CertifyPolicy& policy) {
  auto detail = std::make_shared<std::string>();
  return {generation_progress(std::move(what), detail),
          [detail, params, policy](const std::string& phase, const std::string& engine) {
            const std::string left = generation_left(phase, params, policy);
            *detail = ", " + engine + " " + phase + " now" + (left.empty() ? "" : "; " + left);
          }};
}

/// Ends a terminal's progress line (after generation_progress printed one).
inline void end_progress_line() {
  if (isatty(STDERR_FILENO)) std::fprintf(stderr, "\r\033[K");
}

}  // namespace adom::cli
