// SPDX-License-Identifier: Apache-2.0
#include "adom/plugin_loader.h"

#include <dlfcn.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <filesystem>
#include <set>

#include "adom/plugin.h"

namespace adom {

namespace {

std::string register_selectors(void* handle, const std::string& name, SelectorRegistry& registry) {
  auto entry = reinterpret_cast<AdomRegisterSelectors>(dlsym(handle, kPluginEntryPoint));
  if (!entry) return "";
  const size_t before = registry.list().size();
  const int abi = entry(&registry);
  if (abi != kPluginAbiVersion)
    return "plug-in " + name + " was built for plug-in ABI " + std::to_string(abi) +
           ", this server has " + std::to_string(kPluginAbiVersion);
  if (registry.list().size() == before) return "plug-in " + name + " registered no selector";
  for (size_t i = before; i < registry.list().size(); ++i)
    spdlog::info("plug-in {}: selector '{}'", name, registry.list()[i].name);
  return "";
}

std::string register_planners(void* handle, const std::string& name) {
  auto entry = reinterpret_cast<AdomRegisterPlanners>(dlsym(handle, kPlannerPluginEntryPoint));
  if (!entry) return "";
  PlannerRegistry& registry = default_planner_registry();
  const size_t before = registry.list().size();
  const int abi = entry(&registry);
  if (abi != kPlannerPluginAbiVersion)
    return "plug-in " + name + " was built for planner plug-in ABI " + std::to_string(abi) +
           ", this program has " + std::to_string(kPlannerPluginAbiVersion);
  if (registry.list().size() == before) return "plug-in " + name + " registered no planner";
  for (size_t i = before; i < registry.list().size(); ++i)
    spdlog::info("plug-in {}: planner '{}'", name, registry.list()[i].name);
  return "";
}

std::string register_drivers(void* handle, const std::string& name, RigDrivers& drivers) {
  auto entry = reinterpret_cast<AdomRegisterRigDrivers>(dlsym(handle, kRigPluginEntryPoint));
  if (!entry) return "";
  const size_t cameras = drivers.cameras.list().size(), arms = drivers.arms.list().size();
  const int abi = entry(&drivers);
  if (abi != kRigPluginAbiVersion)
    return "plug-in " + name + " was built for rig driver ABI " + std::to_string(abi) +
           ", this server has " + std::to_string(kRigPluginAbiVersion);
  if (drivers.cameras.list().size() + drivers.arms.list().size() == cameras + arms)
    return "plug-in " + name + " registered no driver";
  // Only what this plug-in added: the built-in drivers are not its.
  const auto added = [](const auto& list, size_t from) {
    std::string names;
    for (size_t i = from; i < list.size(); ++i) names += (names.empty() ? "" : ", ") + list[i].name;
    return names;
  };
  spdlog::info("plug-in {}: cameras [{}], arms [{}]", name, added(drivers.cameras.list(), cameras),
               added(drivers.arms.list(), arms));
  return "";
}

}  // namespace

Result<int> load_plugins(const std::string& dir, SelectorRegistry& registry, RigDrivers& drivers) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec))
    return Error{"--plugin-dir: " + dir + " is not a directory"};
  std::vector<std::filesystem::path> libraries;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec))
    if (entry.path().extension() == ".so") libraries.push_back(entry.path());
  std::sort(libraries.begin(), libraries.end());
  for (const auto& path : libraries) {
    // Kept loaded for the life of the process: the registries hold its factories.
    void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle) return Error{"cannot load plug-in " + path.string() + ": " + dlerror()};
    if (!dlsym(handle, kPluginEntryPoint) && !dlsym(handle, kRigPluginEntryPoint) &&
        !dlsym(handle, kPlannerPluginEntryPoint))
      return Error{"plug-in " + path.string() + " has none of " + kPluginEntryPoint + ", " +
                   kPlannerPluginEntryPoint + " and " + kRigPluginEntryPoint};
    const std::string name = path.filename().string();
    // Selectors go to the process-wide registry once per library, however many servers start.
    static std::set<void*> registered;
    if (!registered.count(handle)) {
      if (auto e = register_selectors(handle, path.string(), registry); !e.empty()) return Error{e};
      if (auto e = register_planners(handle, path.string()); !e.empty()) return Error{e};
    }
    registered.insert(handle);
    if (auto e = register_drivers(handle, name, drivers); !e.empty()) return Error{e};
  }
  return static_cast<int>(libraries.size());
}

}  // namespace adom
