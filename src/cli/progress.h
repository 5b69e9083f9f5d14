// SPDX-License-Identifier: Apache-2.0
#pragma once
// Long work made visible on the command line: a line rewritten in place on a terminal, a log
// line every few seconds otherwise. Silent for work shorter than the first interval.

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <string>

#include "adom/generator.h"

namespace adom::cli {

/// A settle monitor reporting the simulated time of long work (a generation, a settle, a
/// removal): silent for the first interval. It never stops the work.
inline SettleMonitor generation_progress(std::string what) {
  struct State {
    std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now(), last = start;
    GenerationClock clock;
    bool tty = isatty(STDERR_FILENO) != 0;
  };
  auto state = std::make_shared<State>();
  return [state, what = std::move(what)](const Simulation& sim) {
    State& s = *state;
    const double simulated = s.clock(sim);
    const auto now = std::chrono::steady_clock::now();
    const double interval = s.tty ? 0.5 : 5.0;
    if (std::chrono::duration<double>(now - s.last).count() < interval) return true;
    s.last = now;
    const double wall = std::chrono::duration<double>(now - s.start).count();
    if (s.tty)
      std::fprintf(stderr, "\r%s: %.1f s simulated in %.0f s  ", what.c_str(), simulated, wall);
    else
      spdlog::info("{}: {:.1f} s simulated in {:.0f} s", what, simulated, wall);
    return true;
  };
}

/// Ends a terminal's progress line (after generation_progress printed one).
inline void end_progress_line() {
  if (isatty(STDERR_FILENO)) std::fprintf(stderr, "\r\033[K");
}

}  // namespace adom::cli
