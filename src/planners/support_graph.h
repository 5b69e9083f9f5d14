// SPDX-License-Identifier: Apache-2.0
#pragma once
// What the planners read from an observation's contacts: which boxes rest on which, and the
// observation a removal would leave while it is safe (the other boxes where they were).

#include <vector>

#include "adom/observation.h"

namespace adom::planning {

/// `observation` without the boxes `removed`: their contacts with the others go too. While every
/// removal is safe the rest of the pile stays where it was, so this is the state after them.
Observation without_boxes(const Observation& observation, const std::vector<int>& removed);

/// The boxes resting on box `id`, directly or through others (ids, ascending): those its
/// contacts with a normal pointing up (z above `up_tolerance`) lead to.
std::vector<int> resting_on(const Observation& observation, int id, double up_tolerance = 0.05);

/// Their mass, kg.
double mass_resting_on(const Observation& observation, int id, double up_tolerance = 0.05);

/// The least bad of `candidates` when nothing is judged safe: the least mass resting on it,
/// then the highest top, then the lowest id. Candidates must be observed boxes; not empty.
int least_loaded(const Observation& observation, const std::vector<int>& candidates);

/// The observed boxes box `id` touches, the boxes a second hand could hold while it is lifted:
/// highest centroid first (the likeliest to fall), then the lowest id.
std::vector<int> touching(const Observation& observation, int id);

/// Every observed box's id, in observation order.
std::vector<int> observed_ids(const Observation& observation);

}  // namespace adom::planning
