// SPDX-License-Identifier: Apache-2.0
#include "adom/random.h"

namespace adom {

int64_t Rng::uniform_int(int64_t lo, int64_t hi) {
  const uint64_t span = static_cast<uint64_t>(hi - lo) + 1;
  // Rejection keeps every value equally likely.
  const uint64_t limit = span == 0 ? 0 : UINT64_MAX - UINT64_MAX % span;
  uint64_t x = engine_();
  while (span != 0 && x >= limit) x = engine_();
  return lo + static_cast<int64_t>(span == 0 ? x : x % span);
}

Eigen::Quaterniond Rng::rotation() {
  // A point uniform in the 4-ball, projected to the sphere, is uniform on S^3 and so a uniform
  // rotation; only +, * and sqrt are involved.
  for (;;) {
    const Eigen::Vector4d v(uniform(-1, 1), uniform(-1, 1), uniform(-1, 1), uniform(-1, 1));
    const double n2 = v.squaredNorm();
    if (n2 > 1.0 || n2 < 1e-6) continue;
    const Eigen::Vector4d u = v / std::sqrt(n2);
    return Eigen::Quaterniond(u[0], u[1], u[2], u[3]);
  }
}

uint64_t derive_seed(uint64_t seed, uint64_t index) {
  uint64_t z = seed + 0x9e3779b97f4a7c15ULL * (index + 1);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

}  // namespace adom
