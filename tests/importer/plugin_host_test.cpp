#include <gtest/gtest.h>

#include <filesystem>

#include "rigcook/pipeline.h"
#include "rigcook/plugin_host.h"
#include "support/test_support.h"

namespace rigcook {
namespace {

PluginRegistry ProjectPlugins() { return PluginRegistry::Discover({testing::PluginDirectory()}); }

TEST(PluginRegistry, ListsEveryProjectPluginWithoutLoadingIt) {
  PluginRegistry registry = ProjectPlugins();
  std::vector<std::string> names;
  for (const PluginManifest& plugin : registry.plugins()) names.push_back(plugin.name);
  EXPECT_NE(std::find(names.begin(), names.end(), "gltf_reader"), names.end());
  EXPECT_NE(std::find(names.begin(), names.end(), "obj_reader"), names.end());
  EXPECT_NE(std::find(names.begin(), names.end(), "draco_glb_writer"), names.end());
  EXPECT_TRUE(registry.problems().empty());
}

TEST(PluginRegistry, ChoosesPluginsByExtensionCaseInsensitively) {
  PluginRegistry registry = ProjectPlugins();
  StatusOr<LoadedPlugin*> reader = registry.ReaderFor("Hero.GLTF");
  ASSERT_TRUE(reader.ok()) << reader.status().message();
  EXPECT_EQ((*reader)->manifest().name, "gltf_reader");
  EXPECT_EQ(RIGCOOK_PLUGIN_ABI_VERSION, static_cast<int>((*reader)->abi().abi_version));
  StatusOr<LoadedPlugin*> writer = registry.WriterFor("out.glb");
  ASSERT_TRUE(writer.ok());
  EXPECT_EQ((*writer)->manifest().name, "draco_glb_writer");
}

TEST(PluginRegistry, UnknownExtensionIsAClearError) {
  PluginRegistry registry = ProjectPlugins();
  StatusOr<LoadedPlugin*> reader = registry.ReaderFor("model.xyz");
  ASSERT_FALSE(reader.ok());
  EXPECT_NE(reader.status().message().find("'.xyz'"), std::string::npos) << reader.status().message();
  EXPECT_NE(reader.status().message().find(".obj"), std::string::npos) << "should list the known extensions";
}

TEST(PluginRegistry, RefusesAPluginBuiltForAnotherAbiBeforeReadingAnythingElse) {
  PluginRegistry registry = PluginRegistry::Discover({RIGCOOK_TEST_PLUGIN_DIR});
  StatusOr<LoadedPlugin*> plugin = registry.ReaderFor("thing.wrongabi");
  ASSERT_FALSE(plugin.ok());
  EXPECT_EQ(plugin.status().code(), StatusCode::kUnsupported);
  EXPECT_NE(plugin.status().message().find("ABI version 999"), std::string::npos)
      << plugin.status().message();
  EXPECT_NE(plugin.status().message().find("rebuild"), std::string::npos);
}

TEST(PluginRegistry, SkipsAManifestThatDeclaresAnotherAbi) {
  PluginRegistry registry = PluginRegistry::Discover({RIGCOOK_TEST_PLUGIN_DIR});
  for (const PluginManifest& plugin : registry.plugins()) EXPECT_NE(plugin.name, "old_manifest");
  bool reported = false;
  for (const std::string& problem : registry.problems()) {
    reported = reported || problem.find("old_manifest") != std::string::npos;
  }
  EXPECT_TRUE(reported);
}

TEST(PluginManifest, RefusesALibraryPathOutsideItsFolder) {
  const std::string folder = testing::ScratchPath("evil");
  std::filesystem::create_directories(folder);
  const std::string path = folder + "/plugin.json";
  testing::WriteFileBytes(path, R"({"name":"evil","abi_version":1,"library":"../../libc.so.6","kinds":["reader"]})");
  StatusOr<PluginManifest> manifest = ReadPluginManifest(path);
  ASSERT_FALSE(manifest.ok());
  EXPECT_NE(manifest.status().message().find("library"), std::string::npos);
}

TEST(PluginManifest, RefusesMalformedJson) {
  const std::string path = testing::ScratchPath("plugin.json");
  testing::WriteFileBytes(path, "{\"name\": ");
  EXPECT_FALSE(ReadPluginManifest(path).ok());
  testing::WriteFileBytes(path, R"({"name":"x","abi_version":"1","library":"a.so","kinds":["reader"]})");
  EXPECT_FALSE(ReadPluginManifest(path).ok());
  testing::WriteFileBytes(path, R"({"name":"x","abi_version":1,"library":"a.so","kinds":["teleporter"]})");
  EXPECT_FALSE(ReadPluginManifest(path).ok());
}

TEST(Pipeline, RefusesAnOutputInAFolderThatDoesNotExist) {
  const Status status = CheckOutputPath("/nonexistent-folder-for-rigcook/out.glb", {});
  ASSERT_FALSE(status.ok());
  EXPECT_NE(status.message().find("does not exist"), std::string::npos);
}

}  // namespace
}  // namespace rigcook
