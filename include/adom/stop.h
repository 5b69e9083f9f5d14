// SPDX-License-Identifier: Apache-2.0
#pragma once
// When long work must give up: a deadline, a cancel test ("the client went away", "the session
// was closed", "the server is shutting down"), or both. Every loop that does work polls it per
// unit of work (an engine step, a force evaluation, a decoded row), never per unit of simulated
// time, so that no input can keep a loop from reaching its next check.

#include <chrono>
#include <functional>
#include <optional>
#include <utility>

namespace adom {

class StopCondition {
 public:
  StopCondition() = default;
  explicit StopCondition(std::optional<std::chrono::steady_clock::time_point> deadline,
                         std::function<bool()> cancelled = {})
      : deadline_(deadline), cancelled_(std::move(cancelled)) {}
  bool should_stop() const {
    return (cancelled_ && cancelled_()) ||
           (deadline_ && std::chrono::steady_clock::now() >= *deadline_);
  }
  bool past_deadline() const { return deadline_ && std::chrono::steady_clock::now() >= *deadline_; }
  /// False for the default condition, which never stops: loops may skip polling it.
  bool can_stop() const { return deadline_.has_value() || static_cast<bool>(cancelled_); }

 private:
  std::optional<std::chrono::steady_clock::time_point> deadline_;
  std::function<bool()> cancelled_;
};

}  // namespace adom
