// Landmarks without typing coordinates, from the command line: `rigcook
// landmarks`, `--like`, a clone with no landmarks files, and a shape that is
// not a humanoid.
#include <gtest/gtest.h>

#include <filesystem>
#include <set>
#include <string>

#include <nlohmann/json.hpp>

#include "rigcook/pipeline.h"
#include "rigcook/plugin_host.h"
#include "rigcook/procedural/humanoid.h"
#include "support/humanoid_files.h"
#include "support/test_support.h"

namespace rigcook::testing {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// The procedural reference and two variants, copied into `folder` without
// their landmarks files.
std::string Characters(const std::string& name) {
  procedural::HumanoidFilesOptions files;
  files.reference_meshing.cell_size_m = 0.03;
  files.variant_meshing.cell_size_m = 0.03;
  files.variants = {"child", "heavy"};
  const std::string& assets = HumanoidFiles("landmarks_cli_assets", files);
  const std::string folder = OutputPath(name);
  fs::remove_all(folder);
  fs::create_directories(folder);
  for (const char* file : {"reference.gltf", "child.obj", "heavy.obj"}) {
    fs::copy_file(assets + "/" + file, folder + "/" + file);
  }
  return folder;
}

json ReadJson(const std::string& path) { return json::parse(ReadFileBytes(path)); }

std::set<std::string> Names(const json& landmarks) {
  std::set<std::string> names;
  for (const json& landmark : landmarks["landmarks"]) names.insert(landmark["name"].get<std::string>());
  return names;
}

TEST(LandmarksCli, PlacesTheStandardLayoutOnAStaticAndARiggedMesh) {
  const std::string folder = Characters("landmarks_cli_place");
  for (const std::string mesh : {"child.obj", "reference.gltf"}) {
    const std::string out = folder + "/" + mesh + ".landmarks.json";
    const CommandResult placed = RunCli("landmarks " + ShellQuote(folder + "/" + mesh) + " --out " + ShellQuote(out));
    ASSERT_EQ(placed.exit_code, 0) << placed.standard_error;
    const json landmarks = ReadJson(out);
    EXPECT_EQ(landmarks["landmarks"].size(), 27u) << mesh;
    EXPECT_TRUE(Names(landmarks).count("l_knee_cap")) << mesh;
    ASSERT_EQ(landmarks["cuts"].size(), 1u);
    EXPECT_EQ(landmarks["cuts"][0].size(), 6u);
  }
  // The same command gives the same bytes.
  const std::string again = folder + "/again.landmarks.json";
  ASSERT_EQ(RunCli("landmarks " + ShellQuote(folder + "/child.obj") + " --out " + ShellQuote(again)).exit_code, 0);
  EXPECT_EQ(ReadFileBytes(again), ReadFileBytes(folder + "/child.obj.landmarks.json"));
}

TEST(LandmarksCli, LikeGivesTheNamesToPlace) {
  const std::string folder = Characters("landmarks_cli_like");
  // A file of standard names alone, with no asset beside it: those names.
  const std::string subset = folder + "/subset.landmarks.json";
  WriteFileBytes(subset, json({{"landmarks",
                                {{{"name", "head_top"}, {"position", {0, 1.7, 0}}},
                                 {{"name", "crotch"}, {"position", {0, 0.8, 0}}},
                                 {{"name", "l_toe"}, {"position", {0.1, 0, 0.1}}}}},
                               {"cuts", json::array()}})
                             .dump());
  const std::string out = folder + "/child.landmarks.json";
  CommandResult placed = RunCli("landmarks " + ShellQuote(folder + "/child.obj") + " --out " + ShellQuote(out) +
                                " --like " + ShellQuote(subset));
  ASSERT_EQ(placed.exit_code, 0) << placed.standard_error;
  EXPECT_EQ(Names(ReadJson(out)), (std::set<std::string>{"head_top", "crotch", "l_toe"}));
  // A user's own layout on the reference (the procedural humanoid's names),
  // beside its asset: carried over to the target, same names and loops.
  const std::string own = folder + "/reference.landmarks.json";
  const CommandResult reference_placed =
      RunCli("landmarks " + ShellQuote(folder + "/reference.gltf") + " --out " + ShellQuote(own));
  ASSERT_EQ(reference_placed.exit_code, 0) << reference_placed.standard_error;
  json layout = ReadJson(own);
  for (json& landmark : layout["landmarks"]) landmark["name"] = "my_" + landmark["name"].get<std::string>();
  for (json& loop : layout["cuts"]) {
    for (json& name : loop) name = "my_" + name.get<std::string>();
  }
  WriteFileBytes(own, layout.dump());
  std::filesystem::remove(out);
  placed = RunCli("landmarks " + ShellQuote(folder + "/child.obj") + " --out " + ShellQuote(out) + " --like " +
                  ShellQuote(own));
  ASSERT_EQ(placed.exit_code, 0) << placed.standard_error;
  const json carried = ReadJson(out);
  EXPECT_EQ(Names(carried), Names(layout));
  EXPECT_EQ(carried["cuts"], layout["cuts"]);
  // And the clone takes that layout on both sides.
  const CommandResult cloned = RunCli("clone --reference " + ShellQuote(folder + "/reference.gltf") + " --target " +
                                      ShellQuote(folder + "/child.obj") + " --target-landmarks " + ShellQuote(out) +
                                      " --out " + ShellQuote(folder + "/child.glb"));
  EXPECT_EQ(cloned.exit_code, 0) << cloned.standard_error;
}

TEST(LandmarksCli, AZeroTouchCloneListsTheLandmarksItPlaced) {
  const std::string folder = Characters("landmarks_cli_clone");
  const std::string out = folder + "/heavy.glb", report = folder + "/heavy.report.json";
  const CommandResult cloned = RunCli("clone --reference " + ShellQuote(folder + "/reference.gltf") + " --target " +
                                      ShellQuote(folder + "/heavy.obj") + " --out " + ShellQuote(out) + " --report " +
                                      ShellQuote(report));
  ASSERT_EQ(cloned.exit_code, 0) << cloned.standard_error;
  EXPECT_TRUE(FileExists(out));
  const json landmarks = ReadJson(report)["landmarks"];
  for (const char* side : {"reference", "target"}) {
    EXPECT_TRUE(landmarks[side]["placed_automatically"].get<bool>()) << side;
    EXPECT_EQ(landmarks[side]["landmarks"].size(), 27u) << side;
  }
  // The target's were placed again on the first clone's skeleton.
  const json& refined = landmarks["target"]["refined"];
  ASSERT_TRUE(refined.is_object()) << landmarks["target"].dump();
  EXPECT_TRUE(refined["placed_on_clone"].get<bool>());
  EXPECT_GT(refined["moved_max_distance"].get<double>(), 0.0);
  EXPECT_LT(refined["moved_max_distance"].get<double>(), 0.1);  // metres: not a different body
  EXPECT_LE(refined["moved_mean_distance"].get<double>(), refined["moved_max_distance"].get<double>());
  EXPECT_FALSE(landmarks["reference"].contains("refined"));
  // No landmarks file was written beside the inputs.
  EXPECT_FALSE(FileExists(folder + "/heavy.landmarks.json"));
  EXPECT_FALSE(FileExists(folder + "/reference.landmarks.json"));
}

// The asset a landmarks file goes with: any format a reader plugin declares
// (hero.3ds through Assimp), glTF before FBX when both lie there.
TEST(LandmarksCli, TheAssetBesideALandmarksFileIsAnyReadersFormat) {
  PluginRegistry registry = PluginRegistry::Discover({PluginDirectory()});
  const std::string folder = ScratchPath("asset_beside");  // empty stand-ins: not validated
  fs::remove_all(folder);
  fs::create_directories(folder);
  const std::string landmarks = folder + "/hero.landmarks.json";
  WriteFileBytes(landmarks, "{}");
  EXPECT_EQ(AssetBesideLandmarks(registry, landmarks), "");
  WriteFileBytes(folder + "/hero.3ds", "");
  EXPECT_EQ(AssetBesideLandmarks(registry, landmarks), folder + "/hero.3ds");
  WriteFileBytes(folder + "/hero.fbx", "");
  EXPECT_EQ(AssetBesideLandmarks(registry, landmarks), folder + "/hero.fbx");
  WriteFileBytes(folder + "/hero.glb", "");
  EXPECT_EQ(AssetBesideLandmarks(registry, landmarks), folder + "/hero.glb");
  WriteFileBytes(folder + "/hero.unknown", "");
  EXPECT_EQ(AssetBesideLandmarks(registry, folder + "/hero.json"), "");
}

TEST(LandmarksCli, AShapeThatIsNotAHumanoidIsRefusedWithOneLine) {
  const std::string folder = Characters("landmarks_cli_refuse");
  // A box, 0.5 by 1 by 0.3.
  std::string obj;
  for (int corner = 0; corner < 8; ++corner) {
    obj += "v " + std::to_string(corner & 1 ? 0.5 : 0.0) + " " + std::to_string(corner & 2 ? 1.0 : 0.0) + " " +
           std::to_string(corner & 4 ? 0.3 : 0.0) + "\n";
  }
  obj += "f 1 3 4 2\nf 5 6 8 7\nf 1 2 6 5\nf 3 7 8 4\nf 1 5 7 3\nf 2 4 8 6\n";
  WriteFileBytes(folder + "/box.obj", obj);
  const std::string out = folder + "/box.landmarks.json";
  const CommandResult placed = RunCli("landmarks " + ShellQuote(folder + "/box.obj") + " --out " + ShellQuote(out));
  EXPECT_EQ(placed.exit_code, 1);
  EXPECT_NE(placed.standard_error.find("box.obj"), std::string::npos) << placed.standard_error;
  EXPECT_NE(placed.standard_error.find("landmarks"), std::string::npos) << placed.standard_error;
  EXPECT_FALSE(FileExists(out));
  const std::string glb = folder + "/box.glb";
  const CommandResult cloned = RunCli("clone --reference " + ShellQuote(folder + "/reference.gltf") + " --target " +
                                      ShellQuote(folder + "/box.obj") + " --out " + ShellQuote(glb));
  EXPECT_EQ(cloned.exit_code, 1);
  EXPECT_NE(cloned.standard_error.find("needs a landmarks file"), std::string::npos) << cloned.standard_error;
  EXPECT_NE(cloned.standard_error.find("--target-landmarks"), std::string::npos) << cloned.standard_error;
  EXPECT_FALSE(FileExists(glb));
}

}  // namespace
}  // namespace rigcook::testing
