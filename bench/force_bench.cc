// Microseconds per force evaluation: the contact model alone, and a whole Simbody step's worth
// (advance by a fixed number of evaluations) on a settled pile.

#include <benchmark/benchmark.h>

#include "bench_piles.h"
#include "physics/contact_forces.h"

namespace {

adom::Scene settled_pile(int n) { return adom::bench::cached_pile(adom::bench::pile_cache(), n, 2000); }

void BM_ContactForces(benchmark::State& state) {
  const adom::Scene pile = settled_pile(static_cast<int>(state.range(0)));
  std::vector<Eigen::Vector3d> halves;
  std::vector<adom::physics::BodyState> states;
  for (const adom::Box& b : pile.boxes) {
    halves.push_back(b.half_size());
    adom::physics::BodyState s{};
    const Eigen::Matrix3d r = b.rotation();
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) s.R[3 * i + j] = r(i, j);
      s.p[i] = b.position[i];
    }
    states.push_back(s);
  }
  const adom::physics::ContactForces forces(halves, pile.supports(), {1e7, 1.0, 0.6, 1e-3});
  std::vector<adom::physics::BodyWrench> total;
  for (auto _ : state) {
    forces.compute(states, total);
    benchmark::DoNotOptimize(total.data());
  }
}
BENCHMARK(BM_ContactForces)->Arg(5)->Arg(15)->Arg(25)->Unit(benchmark::kMicrosecond);

void BM_SimbodyEvaluation(benchmark::State& state) {
  const adom::Scene pile = settled_pile(static_cast<int>(state.range(0)));
  adom::PhysicsParams params;
  params.sleep = false;
  adom::Simulation sim(pile, params);
  long evals = 0;
  for (auto _ : state) {
    const long before = sim.force_evaluations();
    sim.advance(0.001);
    evals += sim.force_evaluations() - before;
  }
  state.counters["s_per_eval"] = benchmark::Counter(
      static_cast<double>(evals), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_SimbodyEvaluation)->Arg(5)->Arg(15)->Arg(25)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
