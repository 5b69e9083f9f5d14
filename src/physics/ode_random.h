// SPDX-License-Identifier: Apache-2.0
// ODE's quickstep shuffles its constraint rows with dRand(), one generator for the whole process,
// so two simulations stepping at once would draw from each other's sequence. adom defines dRand
// itself, ODE 0.16's generator with one state per thread; libode calls it through its PLT, so the
// definition in the program is the one ODE's own dRandInt reaches.
#pragma once

#include <cstdint>

namespace adom::ode_random {

/// This thread's generator state: what ODE's draws advance while this thread steps.
std::uint32_t& thread_state();

/// Whether ODE's own draws reach the per-thread generator in this program (checked once, by
/// calling libode's dRandInt). When not, the engine steps quickstep under a process-wide lock.
bool per_thread();

}  // namespace adom::ode_random
