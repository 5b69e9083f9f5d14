// SPDX-License-Identifier: Apache-2.0
#pragma once
// The one entry point of a selector plug-in (a shared library that adom-server --plugin-dir
// loads). Write the selector like a built-in one (selector.h), then:
//
//   ADOM_SELECTOR_PLUGIN(registry) {
//     registry.add({"top", "removes the highest box first", {}, [](const adom::ParamValues&) {
//       return std::make_unique<TopFirst>(); }});
//   }
//
// Build it against these headers with -fPIC -shared; the server provides the adom symbols.
// server/plugins/top_first.cc is a complete example.

#include "adom/planner.h"
#include "adom/selector_registry.h"

namespace adom {

// 2: factories take a SelectorContext; 3: SelectorInfo says whether higher ranks win, and their
// unit.
inline constexpr int kPluginAbiVersion = 3;
inline constexpr const char* kPluginEntryPoint = "adom_register_selectors";
/// Registers the plug-in's selectors; returns the kPluginAbiVersion it was built with.
using AdomRegisterSelectors = int (*)(SelectorRegistry*);

/// A planner plug-in's entry point: registers its planners (planner.h) and returns
/// kPlannerPluginAbiVersion. server/plugins/highest_first.cc is a complete example.
inline constexpr int kPlannerPluginAbiVersion = 1;
inline constexpr const char* kPlannerPluginEntryPoint = "adom_register_planners";
using AdomRegisterPlanners = int (*)(PlannerRegistry*);

}  // namespace adom

#define ADOM_PLANNER_PLUGIN(registry)                                           \
  static void adom_planner_register(adom::PlannerRegistry& registry);           \
  extern "C" __attribute__((visibility("default"))) int adom_register_planners( \
      adom::PlannerRegistry* r) {                                               \
    adom_planner_register(*r);                                                  \
    return adom::kPlannerPluginAbiVersion;                                      \
  }                                                                             \
  static void adom_planner_register(adom::PlannerRegistry& registry)

#define ADOM_SELECTOR_PLUGIN(registry)                                           \
  static void adom_plugin_register(adom::SelectorRegistry& registry);            \
  extern "C" __attribute__((visibility("default"))) int adom_register_selectors( \
      adom::SelectorRegistry* r) {                                               \
    adom_plugin_register(*r);                                                    \
    return adom::kPluginAbiVersion;                                              \
  }                                                                              \
  static void adom_plugin_register(adom::SelectorRegistry& registry)
