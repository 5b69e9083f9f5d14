// SPDX-License-Identifier: Apache-2.0
// Seconds per unit of engine work on a settled pile, through the library's own set-up
// (start_simulation): a Simbody force evaluation, a MuJoCo time step.

#include <benchmark/benchmark.h>

#include "bench_piles.h"

namespace {

void BM_EngineWork(benchmark::State& state, const std::string& engine) {
  adom::PhysicsParams params;
  params.engine = engine;
  const adom::Scene pile = adom::bench::cached_pile(adom::bench::pile_cache(),
                                                    static_cast<int>(state.range(0)), 2000, params);
  auto sim = std::move(adom::start_simulation(pile, params)).value();
  long work = 0;
  for (auto _ : state) {
    const long before = sim->work();
    sim->advance(0.01);
    work += sim->work() - before;
  }
  state.counters["s_per_unit"] = benchmark::Counter(
      static_cast<double>(work), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK_CAPTURE(BM_EngineWork, simbody, std::string("simbody"))
    ->Arg(5)
    ->Arg(15)
    ->Arg(25)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_EngineWork, mujoco, std::string("mujoco"))
    ->Arg(5)
    ->Arg(15)
    ->Arg(25)
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
