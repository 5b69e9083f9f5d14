// SPDX-License-Identifier: Apache-2.0
#pragma once
// Planners and tasks across the protobuf boundary (proto/adom/v1/task.proto).

#include <string>

#include "adom/planner.h"
#include "adom/task.h"
#include "adom/v1/task.pb.h"

namespace adom::io {

v1::PlannerList to_proto(const std::vector<PlannerInfo>& planners);
v1::PlannerTraits to_proto(const PlannerTraits& traits);
v1::TaskKind to_proto(Task task);
/// A requested task kind (UNSPECIFIED reads as clear).
Task task_from_proto(v1::TaskKind kind);
v1::TaskStep to_proto(const TaskStep& step);

/// What a task was asked to do, for its result.
struct TaskHeader {
  std::string planner;  // PlannerChoice::label()
  PlannerTraits traits;
  Goal goal;
  Knowledge knowledge = Knowledge::kFull;
  std::optional<Scene> before;
};
v1::TaskResult to_proto(const TaskHeader& header, const TaskOutcome& outcome);

}  // namespace adom::io
