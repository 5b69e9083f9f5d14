// SPDX-License-Identifier: Apache-2.0
#pragma once
// A call's deadline as a steady-clock time point, from gRPC's own timespec.

#include <grpc/support/time.h>

#include <chrono>
#include <cstdint>
#include <optional>

namespace adom::server {

/// None for an infinite deadline and for one more than a century away: Go clients send
/// "grpc-timeout: 2562047H" (the most an int64 of nanoseconds holds) for "no deadline", and
/// converting that to a system_clock time point (ServerContext::deadline) overflows and reads as
/// already passed.
inline std::optional<std::chrono::steady_clock::time_point> deadline_from(gpr_timespec raw) {
  if (gpr_time_cmp(raw, gpr_inf_future(raw.clock_type)) == 0) return std::nullopt;
  const gpr_timespec left =
      gpr_time_sub(gpr_convert_clock_type(raw, GPR_CLOCK_MONOTONIC), gpr_now(GPR_CLOCK_MONOTONIC));
  constexpr int64_t kCentury = 100LL * 365 * 24 * 3600;  // s
  if (left.tv_sec > kCentury) return std::nullopt;
  return std::chrono::steady_clock::now() + std::chrono::seconds(left.tv_sec) +
         std::chrono::nanoseconds(left.tv_nsec);
}

}  // namespace adom::server
