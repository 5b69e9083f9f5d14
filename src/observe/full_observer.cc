// SPDX-License-Identifier: Apache-2.0
// Full knowledge: every box, its true pose, size, density and contacts.
#include "adom/observe.h"

namespace adom {
namespace {

class FullObserver final : public Observer {
 public:
  explicit FullObserver(ObserveOptions options) : options_(std::move(options)) {}
  Result<Observation> observe(const Scene& truth) const override {
    if (auto e = invalid_options_reason(options_); !e.empty()) return Error{e};
    Observation obs;  // no camera: a viewpoint given is recorded, not used
    obs.knowledge = Knowledge::kFull;
    obs.friction = truth.friction;
    obs.walls = truth.walls;
    obs.viewpoint = options_.viewpoint.value_or(default_viewpoint(truth));
    for (const Box& b : truth.boxes) obs.boxes.emplace_back().box = b;
    infer_contacts(obs, options_.contact_tolerance);
    return obs;
  }

 private:
  ObserveOptions options_;
};

}  // namespace

void register_full_observer(ObserverRegistry& registry) {
  (void)registry.add({"full", "every box, its true pose, size, density and contacts",
                      Knowledge::kFull,
                      [](const ObserveOptions& o) { return std::make_unique<FullObserver>(o); }});
}

}  // namespace adom
