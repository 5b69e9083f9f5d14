// SPDX-License-Identifier: Apache-2.0
#pragma once
// Seeded randomness that gives the same numbers on every machine: std::mt19937_64 (whose output
// the standard fixes) mapped to doubles with integer arithmetic and IEEE-exact operations only.
// Library distributions (std::uniform_real_distribution) and libm's transcendental functions
// may differ between standard libraries and CPUs, so they are not used.

#include <Eigen/Geometry>
#include <cstdint>
#include <random>

namespace adom {

class Rng {
 public:
  explicit Rng(uint64_t seed) : engine_(seed) {}

  /// Uniform in [0, 1), 53 random bits.
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Uniform integer in [lo, hi].
  int64_t uniform_int(int64_t lo, int64_t hi);
  /// A rotation uniformly distributed over SO(3).
  Eigen::Quaterniond rotation();
  uint64_t next() { return engine_(); }

 private:
  std::mt19937_64 engine_;
};

/// A child seed for item `index` of a run seeded with `seed` (SplitMix64 of both), so any item
/// can be regenerated alone.
uint64_t derive_seed(uint64_t seed, uint64_t index);

}  // namespace adom
