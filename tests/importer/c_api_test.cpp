// The C import hook (rigcook.h) as an engine would call it, and the editor
// integration example that watches a folder.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "rigcook/procedural/humanoid.h"
#include "rigcook/rigcook.h"
#include "support/humanoid_files.h"
#include "support/test_support.h"

namespace {

namespace fs = std::filesystem;

const std::string& Assets() {
  rigcook::procedural::HumanoidFilesOptions files;
  files.reference_meshing.cell_size_m = 0.04;
  files.variant_meshing.cell_size_m = 0.035;
  files.variants = {"heavy", "child"};
  return rigcook::testing::HumanoidFiles("c_api_assets", files);
}

struct Messages {
  std::vector<std::string> received;
  static void Receive(void* user, rigcook_severity, const char* message) {
    static_cast<Messages*>(user)->received.emplace_back(message);
  }
};

rigcook_context* Create(Messages* messages) {
  const std::string plugins = rigcook::testing::PluginDirectory();
  const char* folders[] = {plugins.c_str()};
  rigcook_context_desc desc = RIGCOOK_CONTEXT_DESC_INIT;
  desc.plugin_folders = folders;
  desc.plugin_folder_count = 1;
  desc.on_message = &Messages::Receive;
  desc.user = messages;
  rigcook_context* context = nullptr;
  EXPECT_EQ(rigcook_context_create(&desc, &context), RIGCOOK_OK);
  return context;
}

TEST(CApi, RefusesBadArguments) {
  EXPECT_EQ(rigcook_api_version(), RIGCOOK_API_VERSION);
  EXPECT_STRNE(rigcook_version_string(), "");
  rigcook_context* context = reinterpret_cast<rigcook_context*>(1);
  EXPECT_EQ(rigcook_context_create(nullptr, &context), RIGCOOK_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(context, nullptr);
  rigcook_context_desc small = RIGCOOK_CONTEXT_DESC_INIT;
  small.struct_size = 4;
  EXPECT_EQ(rigcook_context_create(&small, &context), RIGCOOK_ERROR_INVALID_ARGUMENT);
  rigcook_context_desc no_folders = RIGCOOK_CONTEXT_DESC_INIT;
  no_folders.plugin_folder_count = 2;
  EXPECT_EQ(rigcook_context_create(&no_folders, &context), RIGCOOK_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(rigcook_clone(nullptr, nullptr), RIGCOOK_ERROR_INVALID_ARGUMENT);
  Messages messages;
  context = Create(&messages);
  ASSERT_NE(context, nullptr);
  rigcook_clone_desc incomplete = RIGCOOK_CLONE_DESC_INIT;
  EXPECT_EQ(rigcook_clone(context, &incomplete), RIGCOOK_ERROR_INVALID_ARGUMENT);
  EXPECT_STRNE(rigcook_last_error(context), "");
  EXPECT_EQ(rigcook_cook_manifest(context, nullptr, nullptr), RIGCOOK_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(rigcook_message_count(nullptr), 0u);
  EXPECT_STREQ(rigcook_message(context, 1000), "");
  rigcook_context_destroy(context);
  rigcook_context_destroy(nullptr);
}

TEST(CApi, ClonesAMeshAndReportsAMissingOne) {
  Messages messages;
  rigcook_context* context = Create(&messages);
  ASSERT_NE(context, nullptr);
  const std::string output = rigcook::testing::OutputPath("c_api_heavy.glb");
  const std::string reference = Assets() + "/reference.gltf";
  const std::string target = Assets() + "/heavy.obj";
  rigcook_clone_desc clone = RIGCOOK_CLONE_DESC_INIT;
  clone.reference = reference.c_str();
  clone.target = target.c_str();
  clone.output = output.c_str();
  ASSERT_EQ(rigcook_clone(context, &clone), RIGCOOK_OK) << rigcook_last_error(context);
  EXPECT_STREQ(rigcook_last_error(context), "");
  EXPECT_TRUE(fs::exists(output));

  const std::string missing = Assets() + "/nobody.obj";
  const std::string nothing = rigcook::testing::ScratchPath("c_api_nothing.glb");
  clone.target = missing.c_str();
  clone.output = nothing.c_str();
  EXPECT_EQ(rigcook_clone(context, &clone), RIGCOOK_ERROR_INPUT);
  EXPECT_NE(std::string(rigcook_last_error(context)).find("nobody"), std::string::npos) << rigcook_last_error(context);
  ASSERT_GE(rigcook_message_count(context), 1u);
  EXPECT_STREQ(rigcook_message(context, rigcook_message_count(context) - 1), rigcook_last_error(context));
  EXPECT_FALSE(messages.received.empty()) << "the callback hears every message";
  EXPECT_FALSE(fs::exists(nothing));
  rigcook_context_destroy(context);
}

TEST(CApi, CooksAManifestAndSaysWhenSomeVariantsFailed) {
  const std::string folder = rigcook::testing::ScratchPath("c_api_cook");
  fs::remove_all(folder);
  fs::create_directories(folder);
  const nlohmann::json manifest = {
      {"reference", {{"asset", Assets() + "/reference.gltf"}}},
      {"variants",
       {{{"name", "heavy"}, {"asset", Assets() + "/heavy.obj"}},
        {{"name", "child"}, {"asset", Assets() + "/child.obj"}},
        {{"name", "ghost"}, {"asset", Assets() + "/ghost.obj"}}}},
      {"output_dir", folder + "/cooked"}};
  rigcook::testing::WriteFileBytes(folder + "/manifest.json", manifest.dump());
  Messages messages;
  rigcook_context* context = Create(&messages);
  ASSERT_NE(context, nullptr);
  rigcook_cook_result result = RIGCOOK_COOK_RESULT_INIT;
  EXPECT_EQ(rigcook_cook_manifest(context, (folder + "/manifest.json").c_str(), &result), RIGCOOK_ERROR_PARTIAL);
  EXPECT_EQ(result.variants, 3u);
  EXPECT_EQ(result.cooked, 2u);
  EXPECT_EQ(result.failed, 1u);
  ASSERT_NE(result.summary_path, nullptr);
  EXPECT_TRUE(fs::exists(result.summary_path));
  EXPECT_NE(std::string(rigcook_last_error(context)).find("1 of 3"), std::string::npos) << rigcook_last_error(context);
  rigcook_cook_result again = RIGCOOK_COOK_RESULT_INIT;
  rigcook_cook_manifest(context, (folder + "/manifest.json").c_str(), &again);
  EXPECT_EQ(again.skipped, 2u) << "unchanged variants are skipped";
  rigcook_context_destroy(context);
}

TEST(EditorWatch, CooksEachMeshThatHasItsLandmarks) {
  if (std::string(RIGCOOK_EDITOR_WATCH).empty()) GTEST_SKIP() << "the sample project is not built (RIGCOOK_BUILD_SAMPLE=OFF)";
  const std::string watch = rigcook::testing::ScratchPath("watched");
  const std::string out = rigcook::testing::OutputPath("watched_cooked");
  fs::remove_all(watch);
  fs::create_directories(watch);
  fs::create_directories(out);
  fs::copy_file(Assets() + "/heavy.obj", watch + "/heavy.obj");
  fs::copy_file(Assets() + "/heavy.landmarks.json", watch + "/heavy.landmarks.json");
  fs::copy_file(Assets() + "/child.obj", watch + "/child.obj");  // its landmarks have not arrived
  const std::string arguments = "--reference " + rigcook::testing::ShellQuote(Assets() + "/reference.gltf") + " --watch " +
                                rigcook::testing::ShellQuote(watch) + " --out " + rigcook::testing::ShellQuote(out) +
                                " --plugins " + rigcook::testing::ShellQuote(rigcook::testing::PluginDirectory()) + " --once";
  const rigcook::testing::CommandResult result = rigcook::testing::RunProgram(RIGCOOK_EDITOR_WATCH, arguments);
  EXPECT_EQ(result.exit_code, 0) << result.standard_output << result.standard_error;
  EXPECT_NE(result.standard_output.find("cooked"), std::string::npos) << result.standard_output;
  EXPECT_TRUE(fs::exists(out + "/heavy.glb"));
  EXPECT_FALSE(fs::exists(out + "/child.glb")) << "a mesh waits for its landmarks";
}

}  // namespace
