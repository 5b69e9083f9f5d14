// SPDX-License-Identifier: Apache-2.0
#include "plugins.h"

#include <dlfcn.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <filesystem>

#include "adom/plugin.h"

namespace adom::server {

Result<int> load_plugins(const std::string& dir, SelectorRegistry& registry) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec))
    return Error{"--plugin-dir: " + dir + " is not a directory"};
  std::vector<std::filesystem::path> libraries;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec))
    if (entry.path().extension() == ".so") libraries.push_back(entry.path());
  std::sort(libraries.begin(), libraries.end());
  for (const auto& path : libraries) {
    // Kept loaded for the life of the process: the registry holds its factories.
    void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle) return Error{"cannot load plug-in " + path.string() + ": " + dlerror()};
    auto entry = reinterpret_cast<AdomRegisterSelectors>(dlsym(handle, kPluginEntryPoint));
    if (!entry)
      return Error{"plug-in " + path.string() + " has no " + kPluginEntryPoint + " entry point"};
    const size_t before = registry.list().size();
    const int abi = entry(&registry);
    if (abi != kPluginAbiVersion)
      return Error{"plug-in " + path.string() + " was built for plug-in ABI " +
                   std::to_string(abi) + ", this server has " + std::to_string(kPluginAbiVersion)};
    if (registry.list().size() == before)
      return Error{"plug-in " + path.string() + " registered no selector"};
    for (size_t i = before; i < registry.list().size(); ++i)
      spdlog::info("plug-in {}: selector '{}'", path.filename().string(), registry.list()[i].name);
  }
  return static_cast<int>(libraries.size());
}

}  // namespace adom::server
