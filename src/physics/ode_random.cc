// SPDX-License-Identifier: Apache-2.0
#include "physics/ode_random.h"

#include <ode/ode.h>

namespace {
thread_local std::uint32_t state = 0;
}  // namespace

// ODE 0.16's dRand (ode/src/misc.cpp: a 32-bit linear congruential generator), on this thread's
// state instead of the process's.
extern "C" unsigned long dRand() {
  state = 1664525u * state + 1013904223u;
  return state;
}

namespace adom::ode_random {

std::uint32_t& thread_state() { return state; }

bool per_thread() {
  static const bool reached = [] {
    const std::uint32_t before = state;
    const unsigned long global = dRandGetSeed();
    (void)dRandInt(1000);  // libode's, which draws through dRand
    const bool ours = state != before && dRandGetSeed() == global;
    state = before;
    return ours;
  }();
  return reached;
}

}  // namespace adom::ode_random
