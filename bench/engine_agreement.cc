// SPDX-License-Identifier: Apache-2.0
// Cross-engine agreement of two engines (--engines, simbody and mujoco unless told): on seeded
// piles certified at rest by both engines, every box is removed
// in each engine from the same pile (settled to that engine's contact equilibrium first), and the
// outcomes are compared: the confusion matrix of safe
// (max dU < 0.5 J) / in between / unsafe (> 5 J), the safe<->unsafe flips, and the per-pile rank
// correlation (Spearman) of max dU. Targets (issue 9): >= 95% same class, <= 1% flips.

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>

#include "adom/generator.h"
#include "adom/removal.h"

namespace {

int outcome_class(double max_du) { return max_du < 0.5 ? 0 : (max_du > 5.0 ? 2 : 1); }

std::vector<double> ranks_of(const std::vector<double>& v) {
  std::vector<size_t> order(v.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return v[a] < v[b]; });
  std::vector<double> r(v.size());
  for (size_t i = 0; i < order.size();) {  // ties share their mean rank
    size_t j = i;
    while (j + 1 < order.size() && v[order[j + 1]] == v[order[i]]) ++j;
    for (size_t k = i; k <= j; ++k) r[order[k]] = 0.5 * static_cast<double>(i + j);
    i = j + 1;
  }
  return r;
}

double spearman(const std::vector<double>& a, const std::vector<double>& b) {
  const std::vector<double> ra = ranks_of(a), rb = ranks_of(b);
  const double n = static_cast<double>(a.size());
  const double ma = std::accumulate(ra.begin(), ra.end(), 0.0) / n,
               mb = std::accumulate(rb.begin(), rb.end(), 0.0) / n;
  double sab = 0, saa = 0, sbb = 0;
  for (size_t i = 0; i < ra.size(); ++i) {
    sab += (ra[i] - ma) * (rb[i] - mb);
    saa += (ra[i] - ma) * (ra[i] - ma);
    sbb += (rb[i] - mb) * (rb[i] - mb);
  }
  return saa > 0 && sbb > 0 ? sab / std::sqrt(saa * sbb) : 1.0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"adom cross-engine agreement"};
  int piles = 30, first_seed = 4001, min_objects = 5, max_objects = 25;
  std::string generator = "mujoco";
  std::vector<std::string> engines{"simbody", "mujoco"};
  app.add_option("--piles", piles)->capture_default_str();
  app.add_option("--first-seed", first_seed)->capture_default_str();
  app.add_option("--min-objects", min_objects)->capture_default_str();
  app.add_option("--max-objects", max_objects)->capture_default_str();
  app.add_option("--generator", generator, "engine that generates the piles")
      ->capture_default_str();
  app.add_option("--engines", engines, "the two engines compared")
      ->delimiter(',')
      ->expected(2)
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  adom::PhysicsParams a, b;
  a.engine = engines[0];
  b.engine = engines[1];
  for (const adom::PhysicsParams* p : {&a, &b})
    if (const std::string why = p->invalid_reason(); !why.empty()) {
      std::fprintf(stderr, "%s\n", why.c_str());
      return 2;
    }
  int confusion[3][3] = {};
  int candidates = 0, skipped = 0;
  std::vector<double> correlations;
  std::printf("%6s %6s %8s %8s %10s\n", "seed", "boxes", "same", "flips", "spearman");
  for (int k = 0; k < piles; ++k) {
    adom::PileSpec spec;
    spec.seed = static_cast<uint64_t>(first_seed + k);
    spec.min_objects = min_objects;
    spec.max_objects = max_objects;
    adom::PhysicsParams gen;
    gen.engine = generator;
    const auto g = adom::generate_pile(spec, gen);
    if (!g || !adom::certify_rest(g->pile, a).at_rest || !adom::certify_rest(g->pile, b).at_rest) {
      std::printf("%6d  not certified at rest by both engines: skipped\n", first_seed + k);
      ++skipped;
      continue;
    }
    // Each engine removes from its own equilibrium of the shared pile: the engines' contacts differ
    // in compliance (a 170 kg box sinks 0.3 mm more in simbody, 0.5 J), which is not what the
    // comparison is about.
    const adom::Scene pile_a = adom::settle(g->pile, a).scene,
                      pile_b = adom::settle(g->pile, b).scene;
    std::vector<double> du_a, du_b;
    int same = 0, flips = 0;
    for (const adom::Box& box : g->pile.boxes) {
      const double x = adom::remove_box(pile_a, box.id, a)->disturbance.max_dU;
      const double y = adom::remove_box(pile_b, box.id, b)->disturbance.max_dU;
      du_a.push_back(x);
      du_b.push_back(y);
      const int ca = outcome_class(x), cb = outcome_class(y);
      ++confusion[ca][cb];
      same += ca == cb;
      flips += std::abs(ca - cb) == 2;
    }
    candidates += static_cast<int>(du_a.size());
    correlations.push_back(spearman(du_a, du_b));
    std::printf("%6d %6zu %8d %8d %10.3f\n", first_seed + k, du_a.size(), same, flips,
                correlations.back());
    std::fflush(stdout);
  }
  const char* names[3] = {"safe", "between", "unsafe"};
  std::printf("\nrows %s, columns %s (%d candidates on %d piles, %d skipped)\n%10s",
              a.engine.c_str(), b.engine.c_str(), candidates, piles - skipped, skipped, "");
  for (const char* n : names) std::printf(" %9s", n);
  std::printf("\n");
  int same = 0;
  for (int i = 0; i < 3; ++i) {
    std::printf("%10s", names[i]);
    for (int j = 0; j < 3; ++j) std::printf(" %9d", confusion[i][j]);
    std::printf("\n");
    same += confusion[i][i];
  }
  const int flips = confusion[0][2] + confusion[2][0];
  std::sort(correlations.begin(), correlations.end());
  std::printf(
      "same class %.1f%% (target >= 95%%), safe<->unsafe flips %.2f%% (target <= 1%%), median "
      "spearman %.3f\n",
      candidates ? 100.0 * same / candidates : 0.0, candidates ? 100.0 * flips / candidates : 0.0,
      correlations.empty() ? 0.0 : correlations[correlations.size() / 2]);
}
