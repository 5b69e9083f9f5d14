// SPDX-License-Identifier: Apache-2.0
#pragma once
// The observe stage: what a sensor can know of the truth. One small interface, one
// implementation per knowledge mode (full, partial, perceived), a registry, and a conformance
// suite over every registered observer (test/observer_conformance_test.cc). observe() in
// observation.h picks the observer of ObserveOptions::knowledge.

#include <functional>
#include <memory>
#include <string>

#include "adom/observation.h"
#include "adom/registry.h"

namespace adom {

class Observer {
 public:
  virtual ~Observer() = default;
  /// Fails on an invalid viewpoint or options; never sees more than its mode allows.
  virtual Result<Observation> observe(const Scene& truth) const = 0;
};

struct ObserverInfo {
  std::string name;  // to_string of its Knowledge
  std::string description;
  Knowledge knowledge;
  std::function<std::unique_ptr<Observer>(const ObserveOptions&)> make;
};

using ObserverRegistry = Registry<ObserverInfo>;
/// full, partial and perceived.
const ObserverRegistry& observer_registry();

/// Shared by the observers: why the options cannot be used (empty when they can), and the
/// options checked with the viewpoint a camera looks from (default_viewpoint when none).
std::string invalid_options_reason(const ObserveOptions& options);
Result<Eigen::Vector3d> checked_viewpoint(const Scene& truth, const ObserveOptions& options);
/// The first viewpoint and the more_viewpoints, each checked.
Result<std::vector<Eigen::Vector3d>> checked_viewpoints(const Scene& truth,
                                                        const ObserveOptions& options);

void register_full_observer(ObserverRegistry& registry);
void register_partial_observer(ObserverRegistry& registry);
void register_perceived_observer(ObserverRegistry& registry);

}  // namespace adom
