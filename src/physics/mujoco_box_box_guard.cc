// SPDX-License-Identifier: Apache-2.0
#include "physics/mujoco_box_box_guard.h"

#include <mujoco/mujoco.h>
#include <spdlog/spdlog.h>

#include <atomic>
#include <cmath>
#include <mutex>

namespace adom::mujoco {
namespace {

mjfCollision mujoco_box_box = nullptr;
std::atomic<long> dropped{0};

// Rounding allowance on the depth bound: real contacts meet it to ~1e-15 m, phantoms exceed it
// by a box's width.
constexpr double kDepthSlack = 1e-6;  // m

// Half the extent of box geom `g` along the unit vector n (world frame).
double support(const mjModel* m, const mjData* d, int g, const mjtNum* n) {
  const mjtNum* r = d->geom_xmat + 9 * g;  // row-major; column j is the box's axis j
  double s = 0.0;
  for (int j = 0; j < 3; ++j)
    s += m->geom_size[3 * g + j] * std::fabs(n[0] * r[j] + n[1] * r[3 + j] + n[2] * r[6 + j]);
  return s;
}

// How far the two boxes overlap along n (which points from g1 to g2): the deepest any contact
// with that normal can be.
double overlap_along(const mjModel* m, const mjData* d, int g1, int g2, const mjtNum* n) {
  const mjtNum* p1 = d->geom_xpos + 3 * g1;
  const mjtNum* p2 = d->geom_xpos + 3 * g2;
  const double gap = n[0] * (p2[0] - p1[0]) + n[1] * (p2[1] - p1[1]) + n[2] * (p2[2] - p1[2]);
  return support(m, d, g1, n) + support(m, d, g2, n) - gap;
}

int guarded_box_box(const mjModel* m, const mjData* d, mjContact* con, int g1, int g2,
                    mjtNum margin) {
  const int found = mujoco_box_box(m, d, con, g1, g2, margin);
  int kept = 0;
  for (int i = 0; i < found; ++i) {
    const double bound = overlap_along(m, d, g1, g2, con[i].frame);
    if (-con[i].dist > bound + kDepthSlack) {
      dropped.fetch_add(1, std::memory_order_relaxed);
      spdlog::debug(
          "mujoco: dropped a phantom box-box contact {:.4g} m deep (the boxes overlap "
          "{:.4g} m along its normal) at t = {:.4g} s",
          -con[i].dist, bound, d->time);
      continue;
    }
    if (kept != i) con[kept] = con[i];
    ++kept;
  }
  return kept;
}

}  // namespace

void guard_box_box_collider() {
  static std::once_flag once;
  std::call_once(once, [] {
    mujoco_box_box = mjCOLLISIONFUNC[mjGEOM_BOX][mjGEOM_BOX];
    mjCOLLISIONFUNC[mjGEOM_BOX][mjGEOM_BOX] = guarded_box_box;
  });
}

long phantom_contacts_dropped() { return dropped.load(std::memory_order_relaxed); }

}  // namespace adom::mujoco
