// What the benchmarks share: a scratch folder, the built plugins, the assets.
// The build defines RIGCOOK_BENCH_PLUGIN_DIR and RIGCOOK_BENCH_SHARED_DIR.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <string>

#include "rigcook/plugin_host.h"

namespace rigcook::bench {

// A path in this process's scratch folder under the system's temporary folder.
inline std::string Scratch(const std::string& name) {
  const auto folder = std::filesystem::temp_directory_path() / ("rigcook-bench-" + std::to_string(::getpid()));
  std::filesystem::create_directories(folder);
  return (folder / name).string();
}

inline PluginRegistry& Registry() {
  static PluginRegistry registry = PluginRegistry::Discover({RIGCOOK_BENCH_PLUGIN_DIR});
  return registry;
}

inline std::string CesiumMan() { return std::string(RIGCOOK_BENCH_SHARED_DIR) + "/assets/khronos/cesium_man.gltf"; }

}  // namespace rigcook::bench
