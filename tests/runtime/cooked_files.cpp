#include "cooked_files.h"

#include <gtest/gtest.h>

#include "rigcook/pipeline.h"
#include "rigcook/procedural/humanoid.h"
#include "support/humanoid_files.h"
#include "support/test_support.h"

namespace rigcook::testing {
namespace {

std::string Cook(const std::string& source, const std::string& name, const Options& writer_options = {}) {
  PluginRegistry registry = PluginRegistry::Discover({PluginDirectory()});
  Reporter reporter;
  StatusOr<Scene> scene = ReadScene(registry, source, {}, reporter);
  if (!scene.ok()) {
    ADD_FAILURE() << source << ": " << scene.status().message();
    return {};
  }
  const std::string output = OutputPath(name);
  const Status written = WriteSceneAtomically(registry, *scene, output, writer_options, reporter);
  if (!written.ok()) {
    ADD_FAILURE() << output << ": " << written.message();
    return {};
  }
  return output;
}

}  // namespace

const std::string& HumanoidSource() {
  static const std::string path = [] {
    procedural::HumanoidFilesOptions files;
    files.reference_meshing.cell_size_m = 0.03;
    files.variants = {};
    const std::string& folder = HumanoidFiles("humanoid_source", files);
    return folder.empty() ? folder : folder + "/reference.gltf";
  }();
  return path;
}

const std::string& CookedHumanoid() {
  static const std::string path = HumanoidSource().empty() ? std::string() : Cook(HumanoidSource(), "humanoid_reference.glb");
  return path;
}

const std::string& UncompressedHumanoid() {
  static const std::string path = HumanoidSource().empty()
                                      ? std::string()
                                      : Cook(HumanoidSource(), "humanoid_uncompressed.glb", {{"compression", "none"}});
  return path;
}

std::optional<std::string> UncompressedCesiumMan() {
  const std::optional<std::string> source = SharedAsset("khronos/cesium_man.gltf");
  if (!source) return std::nullopt;
  static const std::string path = Cook(*source, "cesium_man_uncompressed.glb", {{"compression", "none"}});
  return path;
}

std::optional<std::string> CookedCesiumMan() {
  const std::optional<std::string> source = SharedAsset("khronos/cesium_man.gltf");
  if (!source) return std::nullopt;
  static const std::string path = Cook(*source, "cesium_man.glb");
  return path;
}

}  // namespace rigcook::testing
