// SPDX-License-Identifier: Apache-2.0
#pragma once
// Named camera and arm drivers, so that a real device plugs in the way a selector does: one
// shared library, one registration entry (ADOM_RIG_DRIVER_PLUGIN below), loaded by adom-server
// --plugin-dir. A driver is opened with text settings (a device path, a serial number, a
// recording folder), which it validates itself.

#include <functional>
#include <map>
#include <memory>
#include <string>

#include "adom/camera.h"
#include "adom/registry.h"
#include "adom/rig.h"

namespace adom {

using DriverSettings = std::map<std::string, std::string>;

/// Adds one "key=value" setting (a flag's text) to `settings`; fails on text without a key.
Result<bool> add_driver_setting(const std::string& text, DriverSettings& settings);

struct CameraDriver {
  std::string name;  // lower case, unique
  std::string description;
  std::function<Result<std::unique_ptr<Camera>>(const DriverSettings&)> open;
};

struct ArmDriver {
  std::string name;
  std::string description;
  std::function<Result<std::unique_ptr<Arm>>(const DriverSettings&)> open;
};

struct RigDrivers {
  Registry<CameraDriver> cameras;
  Registry<ArmDriver> arms;
};

/// The built-in drivers: the arm "replay" (every removal succeeds) and the camera "kinect" (a
/// Kinect v1 on libfreenect). More come from plug-ins (server/plugins/one_box_camera.cc is an
/// example); recorded frames have their own rig.
RigDrivers builtin_rig_drivers();

inline constexpr int kRigPluginAbiVersion = 1;
inline constexpr const char* kRigPluginEntryPoint = "adom_register_rig_drivers";
using AdomRegisterRigDrivers = int (*)(RigDrivers*);

}  // namespace adom

#define ADOM_RIG_DRIVER_PLUGIN(drivers)                                            \
  static void adom_rig_plugin_register(adom::RigDrivers& drivers);                 \
  extern "C" __attribute__((visibility("default"))) int adom_register_rig_drivers( \
      adom::RigDrivers* d) {                                                       \
    adom_rig_plugin_register(*d);                                                  \
    return adom::kRigPluginAbiVersion;                                             \
  }                                                                                \
  static void adom_rig_plugin_register(adom::RigDrivers& drivers)
