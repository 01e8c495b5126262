// rigcook cook: manifests, incremental and parallel cooking, the shared cache,
// the hermetic plan, and failures that stay with their variant.
#include <gtest/gtest.h>

#include <cstdlib>

#include <filesystem>
#include <fstream>
#include <set>
#include <thread>

#include <nlohmann/json.hpp>

#include "rigcook/cook.h"
#include "rigcook/glb_container.h"
#include "rigcook/procedural/humanoid.h"
#include "support/humanoid_files.h"
#include "support/test_support.h"

namespace rigcook {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// The procedural reference and three variants, coarse so the cooks are quick.
const std::string& Assets() {
  procedural::HumanoidFilesOptions files;
  files.reference_meshing.cell_size_m = 0.04;
  files.variant_meshing.cell_size_m = 0.035;
  files.variants = {"heavy", "child", "long_arms"};
  return testing::HumanoidFiles("cook_assets", files);
}

// A fresh folder (emptied: tests may run again over an old output folder).
std::string Fresh(const std::string& folder) {
  fs::remove_all(folder);
  fs::create_directories(folder);
  return folder;
}

// A manifest in `folder` cooking the variants into folder/cooked.
std::string WriteManifest(const std::string& folder, const std::vector<std::string>& variants,
                          const std::string& output_dir = "cooked") {
  fs::create_directories(folder);
  json manifest = {{"reference", {{"asset", Assets() + "/reference.gltf"}, {"landmarks", Assets() + "/reference.landmarks.json"}}},
                   {"output_dir", output_dir},
                   {"options", {{"draco", {{"position_bits", 14}, {"generic_bits", 12}}}}}};
  json list = json::array();
  for (const std::string& name : variants) list.push_back({{"name", name}, {"asset", Assets() + "/" + name + ".obj"}});
  manifest["variants"] = list;
  const std::string path = folder + "/manifest.json";
  testing::WriteFileBytes(path, manifest.dump(2));
  return path;
}

StatusOr<CookSummary> Cook(const std::string& manifest, CookOptions options = {}) {
  PluginRegistry registry = PluginRegistry::Discover({testing::PluginDirectory()});
  Reporter reporter;
  return CookManifest(registry, manifest, options, reporter);
}

TEST(CookManifest, CooksThenSkipsWhatIsUnchanged) {
  const std::string folder = Fresh(testing::OutputPath("incremental"));
  const std::string manifest = WriteManifest(folder, {"heavy", "child", "long_arms"});
  StatusOr<CookSummary> first = Cook(manifest);
  ASSERT_TRUE(first.ok()) << first.status().message();
  EXPECT_EQ(first->cooked.size(), 3u);
  EXPECT_TRUE(first->failed.empty());
  for (const char* name : {"heavy", "child", "long_arms"}) {
    EXPECT_TRUE(testing::FileExists(folder + "/cooked/" + std::string(name) + ".glb"));
    EXPECT_TRUE(testing::FileExists(folder + "/cooked/" + std::string(name) + ".report.json"));
  }
  const json summary = json::parse(testing::ReadFileBytes(folder + "/cooked/cook_summary.json"));
  EXPECT_EQ(summary["cooked"].size(), 3u);
  EXPECT_GT(summary["stage_seconds"]["conformal_map"].get<double>(), 0.0) << "per-stage times are summed";

  StatusOr<CookSummary> again = Cook(manifest);
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(again->skipped.size(), 3u) << "nothing changed";
  EXPECT_TRUE(again->cooked.empty());

  // A changed landmarks file re-cooks that variant only.
  const std::string landmarks = Assets() + "/child.landmarks.json";
  const std::string original = testing::ReadFileBytes(landmarks);
  testing::WriteFileBytes(landmarks, original + "\n");
  StatusOr<CookSummary> changed = Cook(manifest);
  testing::WriteFileBytes(landmarks, original);
  ASSERT_TRUE(changed.ok());
  EXPECT_EQ(changed->cooked, std::vector<std::string>{"child"});
  EXPECT_EQ(changed->skipped.size(), 2u);

  // A deleted or edited output is cooked again; --force cooks everything.
  fs::remove(folder + "/cooked/heavy.glb");
  testing::WriteFileBytes(folder + "/cooked/long_arms.glb", "edited by hand");
  StatusOr<CookSummary> repaired = Cook(manifest);
  ASSERT_TRUE(repaired.ok());
  EXPECT_EQ(repaired->cooked.size(), 3u) << "child's record is for the original landmarks; heavy and long_arms lost their outputs";
  CookOptions force;
  force.force = true;
  StatusOr<CookSummary> forced = Cook(manifest, force);
  ASSERT_TRUE(forced.ok());
  EXPECT_EQ(forced->cooked.size(), 3u);
}

TEST(CookManifest, OutputsAreByteIdenticalAcrossJobCounts) {
  const std::string one = Fresh(testing::ScratchPath("jobs1"));
  const std::string three = Fresh(testing::ScratchPath("jobs3"));
  CookOptions serial, parallel;
  serial.jobs = 1;
  parallel.jobs = 3;
  ASSERT_TRUE(Cook(WriteManifest(one, {"heavy", "child", "long_arms"}), serial).ok());
  ASSERT_TRUE(Cook(WriteManifest(three, {"heavy", "child", "long_arms"}), parallel).ok());
  for (const char* name : {"heavy", "child", "long_arms"}) {
    const std::string a = testing::ReadFileBytes(one + "/cooked/" + std::string(name) + ".glb");
    const std::string b = testing::ReadFileBytes(three + "/cooked/" + std::string(name) + ".glb");
    ASSERT_FALSE(a.empty());
    EXPECT_EQ(a, b) << name;
  }
}

TEST(CookManifest, IsolatedCooksGiveTheSameBytesAndKeepFailuresApart) {
  const std::string threads = Fresh(testing::ScratchPath("in_threads"));
  const std::string processes = Fresh(testing::ScratchPath("in_processes"));
  ASSERT_TRUE(Cook(WriteManifest(threads, {"heavy", "child"})).ok());
  CookOptions isolated;
  isolated.isolate_with = testing::CliPath();
  const std::string manifest_path = WriteManifest(processes, {"heavy", "child"});
  json manifest = json::parse(testing::ReadFileBytes(manifest_path));
  manifest["variants"].push_back({{"name", "missing"}, {"asset", processes + "/missing.obj"}});
  // An existing file no reader takes: it fails inside its own process.
  testing::WriteFileBytes(processes + "/broken.obj", "f 1 2 3\n");
  testing::WriteFileBytes(processes + "/broken.landmarks.json", testing::ReadFileBytes(Assets() + "/heavy.landmarks.json"));
  manifest["variants"].push_back({{"name", "broken"}, {"asset", processes + "/broken.obj"}});
  testing::WriteFileBytes(manifest_path, manifest.dump());
  StatusOr<CookSummary> summary = Cook(manifest_path, isolated);
  ASSERT_TRUE(summary.ok()) << summary.status().message();
  EXPECT_EQ(summary->cooked.size(), 2u);
  ASSERT_EQ(summary->failed, (std::vector<std::string>{"missing", "broken"}));
  EXPECT_NE(summary->variants[2].error.find("missing.obj"), std::string::npos) << summary->variants[2].error;
  EXPECT_NE(summary->variants[3].error.find("broken.obj"), std::string::npos)
      << "the child's error comes back: " << summary->variants[3].error;
  for (const char* name : {"heavy", "child"}) {
    EXPECT_EQ(testing::ReadFileBytes(threads + "/cooked/" + name + ".glb"), testing::ReadFileBytes(processes + "/cooked/" + name + ".glb"))
        << name;
  }
}

TEST(CookManifest, TheClipErrorOptionReachesTheWriterInThreadsAndInProcesses) {
  // 0 keeps every key as floats; the default stores compact rotations as shorts.
  auto rotation_types = [](const std::string& glb_path) {
    const std::string bytes = testing::ReadFileBytes(glb_path);
    StatusOr<GlbChunks> chunks = ParseGlb(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size(), glb_path);
    EXPECT_TRUE(chunks.ok());
    std::set<int> types;
    if (!chunks.ok()) return types;
    const json gltf = json::parse(std::string(reinterpret_cast<const char*>(chunks->json), chunks->json_size));
    for (const json& animation : gltf["animations"]) {
      for (const json& channel : animation["channels"]) {
        if (channel["target"]["path"] != "rotation") continue;
        const json& sampler = animation["samplers"][channel["sampler"].get<int>()];
        types.insert(gltf["accessors"][sampler["output"].get<int>()]["componentType"].get<int>());
      }
    }
    return types;
  };
  const std::string threads = Fresh(testing::ScratchPath("clip_error_threads"));
  const std::string processes = Fresh(testing::ScratchPath("clip_error_processes"));
  const std::string compact = Fresh(testing::ScratchPath("clip_error_default"));
  for (const std::string& folder : {threads, processes}) {
    const std::string path = WriteManifest(folder, {"child"});
    json manifest = json::parse(testing::ReadFileBytes(path));
    manifest["options"]["clips"] = {{"max_error", 0}};
    testing::WriteFileBytes(path, manifest.dump());
  }
  ASSERT_TRUE(Cook(threads + "/manifest.json").ok());
  CookOptions isolated;
  isolated.isolate_with = testing::CliPath();
  ASSERT_TRUE(Cook(processes + "/manifest.json", isolated).ok());
  ASSERT_TRUE(Cook(WriteManifest(compact, {"child"})).ok());
  EXPECT_EQ(rotation_types(threads + "/cooked/child.glb"), (std::set<int>{5126}));
  // (a track whose joint reaches far enough that shorts would cost half the bound stays float)
  EXPECT_EQ(rotation_types(compact + "/cooked/child.glb").count(5122), 1u);
  EXPECT_EQ(testing::ReadFileBytes(threads + "/cooked/child.glb"), testing::ReadFileBytes(processes + "/cooked/child.glb"));
  EXPECT_LT(testing::ReadFileBytes(compact + "/cooked/child.glb").size(),
            testing::ReadFileBytes(threads + "/cooked/child.glb").size());
}

// options.compression "none" in the manifest, or --compression on the command
// line (which wins, and is part of the key): no Draco in the output.
TEST(CookManifest, CompressionNoneComesFromTheManifestOrTheCommandLine) {
  auto draco = [](const std::string& glb_path) {
    const std::string bytes = testing::ReadFileBytes(glb_path);
    StatusOr<GlbChunks> chunks = ParseGlb(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size(), glb_path);
    EXPECT_TRUE(chunks.ok()) << glb_path;
    if (!chunks.ok()) return false;
    const json gltf = json::parse(std::string(reinterpret_cast<const char*>(chunks->json), chunks->json_size));
    return gltf.contains("extensionsRequired");
  };
  const std::string threads = Fresh(testing::OutputPath("uncompressed_threads"));
  const std::string processes = Fresh(testing::OutputPath("uncompressed_processes"));
  for (const std::string& folder : {threads, processes}) {
    const std::string path = WriteManifest(folder, {"child"});
    json manifest = json::parse(testing::ReadFileBytes(path));
    manifest["options"]["compression"] = "none";
    testing::WriteFileBytes(path, manifest.dump());
  }
  ASSERT_TRUE(Cook(threads + "/manifest.json").ok());
  CookOptions isolated;
  isolated.isolate_with = testing::CliPath();
  ASSERT_TRUE(Cook(processes + "/manifest.json", isolated).ok());
  EXPECT_FALSE(draco(threads + "/cooked/child.glb"));
  EXPECT_EQ(testing::ReadFileBytes(threads + "/cooked/child.glb"), testing::ReadFileBytes(processes + "/cooked/child.glb"));
  // The command line over the manifest: Draco again, cooked anew (a new key).
  const std::string quoted = testing::ShellQuote(threads + "/manifest.json");
  testing::CommandResult cli = testing::RunCli("-q cook --compression draco " + quoted);
  ASSERT_EQ(cli.exit_code, 0) << cli.standard_error;
  EXPECT_TRUE(draco(threads + "/cooked/child.glb"));
  cli = testing::RunCli("-q cook " + quoted);
  ASSERT_EQ(cli.exit_code, 0) << cli.standard_error;
  EXPECT_FALSE(draco(threads + "/cooked/child.glb"));
  cli = testing::RunCli("-q cook --compression zip " + quoted);
  EXPECT_NE(cli.exit_code, 0);
  EXPECT_NE(cli.standard_error.find("--compression"), std::string::npos) << cli.standard_error;
}

TEST(CookManifest, AFailingVariantDoesNotStopTheOthers) {
  const std::string folder = Fresh(testing::OutputPath("with_failure"));
  fs::create_directories(folder);
  json manifest = json::parse(testing::ReadFileBytes(WriteManifest(folder, {"heavy", "child"})));
  manifest["variants"].push_back({{"name", "missing"}, {"asset", folder + "/missing.obj"}});
  manifest["variants"].push_back({{"name", "not_a_mesh"}, {"asset", folder + "/manifest.json"}});
  testing::WriteFileBytes(folder + "/manifest.json", manifest.dump());
  StatusOr<CookSummary> summary = Cook(folder + "/manifest.json");
  ASSERT_TRUE(summary.ok()) << summary.status().message();
  EXPECT_EQ(summary->cooked.size(), 2u);
  EXPECT_EQ(summary->failed, (std::vector<std::string>{"missing", "not_a_mesh"}));
  EXPECT_FALSE(testing::FileExists(folder + "/cooked/missing.glb"));
  const testing::CommandResult cli = testing::RunCli("-q cook " + testing::ShellQuote(folder + "/manifest.json"));
  EXPECT_EQ(cli.exit_code, 1);
  EXPECT_NE(cli.standard_error.find("variant missing"), std::string::npos) << cli.standard_error;
  EXPECT_NE(cli.standard_error.find("missing.obj"), std::string::npos) << cli.standard_error;
}

// A variant's reference_pose: it is cloned from the reference posed at that
// time of that clip (its report says so), in the cook and in the hermetic
// command alike; a clip that does not exist fails that variant alone.
TEST(CookManifest, AVariantsReferencePoseIsClonedFromThatPose) {
  const std::string folder = Fresh(testing::OutputPath("reference_pose"));
  json manifest = json::parse(testing::ReadFileBytes(WriteManifest(folder, {"heavy", "child"})));
  manifest["variants"][0]["reference_pose"] = "0:0.25";
  manifest["variants"][1]["reference_pose"] = "no_such_clip:1";
  testing::WriteFileBytes(folder + "/manifest.json", manifest.dump());
  StatusOr<CookSummary> summary = Cook(folder + "/manifest.json");
  ASSERT_TRUE(summary.ok()) << summary.status().message();
  EXPECT_EQ(summary->failed, (std::vector<std::string>{"child"}));
  const json report = json::parse(testing::ReadFileBytes(folder + "/cooked/heavy.report.json"));
  EXPECT_NE(report["reference_pose"]["source"].get<std::string>().find("at 0.25"), std::string::npos) << report["reference_pose"].dump();
  const testing::CommandResult planned = testing::RunCli("cook " + testing::ShellQuote(folder + "/manifest.json") + " --plan " +
                                                         testing::ShellQuote(folder + "/plan.json"));
  ASSERT_EQ(planned.exit_code, 0) << planned.standard_error;
  const json plan = json::parse(testing::ReadFileBytes(folder + "/plan.json"));
  const std::string command = plan["steps"][0]["command"].dump();
  EXPECT_NE(command.find("\"--reference-pose\",\"0:0.25\""), std::string::npos) << command;
  // Not CLIP:SECONDS at all: the manifest is refused, naming the member.
  manifest["variants"][1]["reference_pose"] = "walk";
  testing::WriteFileBytes(folder + "/bad.json", manifest.dump());
  StatusOr<CookSummary> refused = Cook(folder + "/bad.json");
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.status().message().find("variants[1].reference_pose"), std::string::npos) << refused.status().message();
}

TEST(CookManifest, ASharedCacheServesAnotherOutputFolder) {
  const std::string cache = Fresh(testing::ScratchPath("shared_cache"));
  CookOptions options;
  options.cache_dir = cache;
  const std::string first = Fresh(testing::ScratchPath("machine_a"));
  StatusOr<CookSummary> cooked = Cook(WriteManifest(first, {"heavy", "child"}), options);
  ASSERT_TRUE(cooked.ok());
  EXPECT_EQ(cooked->cooked.size(), 2u);
  size_t entries = 0;
  for (const auto& entry : fs::recursive_directory_iterator(cache)) entries += entry.path().extension() == ".glb" ? 1 : 0;
  EXPECT_EQ(entries, 2u);
  const std::string second = Fresh(testing::ScratchPath("machine_b"));
  StatusOr<CookSummary> served = Cook(WriteManifest(second, {"heavy", "child"}), options);
  ASSERT_TRUE(served.ok());
  EXPECT_EQ(served->from_cache.size(), 2u);
  EXPECT_TRUE(served->cooked.empty());
  EXPECT_EQ(testing::ReadFileBytes(first + "/cooked/heavy.glb"), testing::ReadFileBytes(second + "/cooked/heavy.glb"));
  EXPECT_TRUE(testing::FileExists(second + "/cooked/heavy.report.json"));
}

TEST(CookManifest, TwoCooksWritingOneSharedCacheAtOnceBothSucceed) {
  const std::string cache = Fresh(testing::ScratchPath("concurrent_cache"));
  const std::string a = WriteManifest(Fresh(testing::ScratchPath("concurrent_a")), {"heavy", "child", "long_arms"});
  const std::string b = WriteManifest(Fresh(testing::ScratchPath("concurrent_b")), {"heavy", "child", "long_arms"});
  CookOptions options;
  options.cache_dir = cache;
  options.jobs = 2;
  StatusOr<CookSummary> first = Internal("not cooked"), second = Internal("not cooked");
  std::thread other([&] { second = Cook(b, options); });
  first = Cook(a, options);
  other.join();
  ASSERT_TRUE(first.ok()) << first.status().message();
  ASSERT_TRUE(second.ok()) << second.status().message();
  EXPECT_TRUE(first->failed.empty());
  EXPECT_TRUE(second->failed.empty());
  // Whoever wrote each entry, it is whole and identical to both outputs.
  for (const char* name : {"heavy", "child", "long_arms"}) {
    const std::string from_a = testing::ReadFileBytes(fs::path(a).parent_path().string() + "/cooked/" + name + ".glb");
    EXPECT_EQ(from_a, testing::ReadFileBytes(fs::path(b).parent_path().string() + "/cooked/" + name + ".glb")) << name;
  }
  size_t entries = 0, temporaries = 0;
  for (const auto& entry : fs::recursive_directory_iterator(cache)) {
    if (!entry.is_regular_file()) continue;
    const std::string file = entry.path().filename().string();
    entries += entry.path().extension() == ".glb" ? 1 : 0;
    temporaries += file.find(".tmp-") != std::string::npos ? 1 : 0;
  }
  EXPECT_EQ(entries, 3u);
  EXPECT_EQ(temporaries, 0u) << "no half-written entry is left";
}

TEST(CookManifest, ThePlanNamesOneHermeticCommandPerVariant) {
  const std::string folder = Fresh(testing::ScratchPath("plan"));
  const std::string manifest = WriteManifest(folder, {"heavy"});
  const testing::CommandResult planned =
      testing::RunCli("cook " + testing::ShellQuote(manifest) + " --plan " + testing::ShellQuote(folder + "/plan.json"));
  ASSERT_EQ(planned.exit_code, 0) << planned.standard_error;
  const json plan = json::parse(testing::ReadFileBytes(folder + "/plan.json"));
  ASSERT_EQ(plan["steps"].size(), 1u);
  const json& step = plan["steps"][0];
  EXPECT_EQ(step["name"], "heavy");
  EXPECT_EQ(step["key"].get<std::string>().size(), 64u);
  EXPECT_FALSE(testing::FileExists(folder + "/cooked/heavy.glb")) << "--plan cooks nothing";
  // Running the step's command by hand gives the bytes the cook gives.
  std::string arguments;
  for (size_t i = 1; i < step["command"].size(); ++i) arguments += " " + testing::ShellQuote(step["command"][i].get<std::string>());
  fs::create_directories(folder + "/cooked");
  const testing::CommandResult ran = testing::RunCli(arguments);
  ASSERT_EQ(ran.exit_code, 0) << ran.standard_error;
  const std::string by_hand = testing::ReadFileBytes(folder + "/cooked/heavy.glb");
  fs::remove(folder + "/cooked/heavy.glb");
  ASSERT_TRUE(Cook(manifest).ok());
  EXPECT_EQ(by_hand, testing::ReadFileBytes(folder + "/cooked/heavy.glb"));
}

// A manifest that names no landmarks, over assets with none beside them: the
// cook places them (the report lists them), in threads and in the hermetic
// command alike; a landmarks file put beside a variant later is used and
// cooks it again.
TEST(CookManifest, LandmarksArePlacedWhereNoFileGivesThem) {
  const std::string folder = Fresh(testing::OutputPath("automatic_landmarks"));
  for (const char* file : {"reference.gltf", "heavy.obj", "child.obj"}) fs::copy_file(Assets() + "/" + file, folder + "/" + file);
  json manifest = {{"reference", {{"asset", "reference.gltf"}}},
                   {"variants", {{{"name", "heavy"}, {"asset", "heavy.obj"}}, {{"name", "child"}, {"asset", "child.obj"}}}},
                   {"output_dir", "cooked"}};
  testing::WriteFileBytes(folder + "/manifest.json", manifest.dump());
  StatusOr<CookSummary> summary = Cook(folder + "/manifest.json");
  ASSERT_TRUE(summary.ok()) << summary.status().message();
  ASSERT_EQ(summary->cooked.size(), 2u) << (summary->failed.empty() ? "" : summary->variants[0].error);
  const json report = json::parse(testing::ReadFileBytes(folder + "/cooked/heavy.report.json"));
  EXPECT_TRUE(report["landmarks"]["reference"]["placed_automatically"].get<bool>());
  EXPECT_TRUE(report["landmarks"]["target"]["placed_automatically"].get<bool>());
  const std::string threaded = testing::ReadFileBytes(folder + "/cooked/heavy.glb");
  // The hermetic command names no landmarks file and gives the same bytes.
  const testing::CommandResult planned = testing::RunCli("cook " + testing::ShellQuote(folder + "/manifest.json") +
                                                         " --plan " + testing::ShellQuote(folder + "/plan.json"));
  ASSERT_EQ(planned.exit_code, 0) << planned.standard_error;
  const json step = json::parse(testing::ReadFileBytes(folder + "/plan.json"))["steps"][0];
  std::string arguments;
  for (size_t i = 1; i < step["command"].size(); ++i) {
    const std::string argument = step["command"][i].get<std::string>();
    EXPECT_TRUE(argument != "--reference-landmarks" && argument != "--target-landmarks") << argument;
    arguments += " " + testing::ShellQuote(argument);
  }
  fs::remove(folder + "/cooked/heavy.glb");
  const testing::CommandResult ran = testing::RunCli(arguments);
  ASSERT_EQ(ran.exit_code, 0) << ran.standard_error;
  EXPECT_EQ(threaded, testing::ReadFileBytes(folder + "/cooked/heavy.glb"));
  // Unchanged: skipped. A landmarks file beside heavy: heavy is cooked again.
  summary = Cook(folder + "/manifest.json");
  ASSERT_TRUE(summary.ok());
  EXPECT_EQ(summary->skipped.size(), 2u);
  // Its layout (the generator's own names) is carried over to the reference.
  fs::copy_file(Assets() + "/heavy.landmarks.json", folder + "/heavy.landmarks.json");
  summary = Cook(folder + "/manifest.json");
  ASSERT_TRUE(summary.ok());
  EXPECT_EQ(summary->cooked, (std::vector<std::string>{"heavy"}));
  EXPECT_EQ(summary->skipped, (std::vector<std::string>{"child"}));
  const json again = json::parse(testing::ReadFileBytes(folder + "/cooked/heavy.report.json"));
  EXPECT_TRUE(again["landmarks"]["reference"]["placed_automatically"].get<bool>());
  EXPECT_FALSE(again["landmarks"]["target"]["placed_automatically"].get<bool>());
  const json given = json::parse(testing::ReadFileBytes(folder + "/heavy.landmarks.json"));
  EXPECT_EQ(again["landmarks"]["reference"]["landmarks"].size(), given["landmarks"].size());
}

TEST(CookManifest, BadManifestsAreClearErrors) {
  struct Case {
    const char* what;
    json manifest;
    const char* expected;
  };
  const json reference = {{"asset", Assets() + "/reference.gltf"}};
  const json variant = {{"name", "heavy"}, {"asset", Assets() + "/heavy.obj"}};
  const std::vector<Case> cases = {
      {"no reference", {{"variants", {variant}}}, "reference"},
      {"a variant named twice", {{"reference", reference}, {"variants", {variant, variant}}}, "names a variant twice"},
      {"an unsafe name", {{"reference", reference}, {"variants", {{{"name", "../up"}, {"asset", "x.obj"}}}}}, "not a plain file name"},
      {"variants not an array", {{"reference", reference}, {"variants", "heavy"}}, "variants"},
      {"bits out of range",
       {{"reference", reference}, {"variants", {variant}}, {"options", {{"draco", {{"position_bits", 40}}}}}},
       "options.draco.position_bits"},
      {"a negative clip error",
       {{"reference", reference}, {"variants", {variant}}, {"options", {{"clips", {{"max_error", -0.1}}}}}},
       "options.clips.max_error"},
      {"a clip error that is text",
       {{"reference", reference}, {"variants", {variant}}, {"options", {{"clips", {{"max_error", "small"}}}}}},
       "options.clips.max_error"},
      {"an unknown compression", {{"reference", reference}, {"variants", {variant}}, {"options", {{"compression", "zip"}}}},
       "options.compression"},
      {"a compression that is not text",
       {{"reference", reference}, {"variants", {variant}}, {"options", {{"compression", false}}}},
       "options.compression"},
      {"an asset that is a number", {{"reference", {{"asset", 7}}}, {"variants", {variant}}}, "reference.asset"},
  };
  for (const Case& c : cases) {
    const std::string path = testing::ScratchPath(std::string("bad_manifest_") + std::to_string(&c - cases.data()) + ".json");
    testing::WriteFileBytes(path, c.manifest.dump());
    StatusOr<CookSummary> summary = Cook(path);
    ASSERT_FALSE(summary.ok()) << c.what;
    EXPECT_NE(summary.status().message().find(c.expected), std::string::npos) << c.what << ": " << summary.status().message();
    EXPECT_NE(summary.status().message().find(path), std::string::npos) << c.what << ": the message names the file";
  }
  const std::string not_json = testing::ScratchPath("not_json.json");
  testing::WriteFileBytes(not_json, "{ this is not json");
  EXPECT_FALSE(Cook(not_json).ok());
}

// Big-endian 32 bits at `at`.
uint32_t BigEndian(const std::string& bytes, size_t at) {
  return (uint32_t(uint8_t(bytes[at])) << 24) | (uint32_t(uint8_t(bytes[at + 1])) << 16) |
         (uint32_t(uint8_t(bytes[at + 2])) << 8) | uint32_t(uint8_t(bytes[at + 3]));
}

TEST(CookManifest, PreviewsAreRenderedAndLinkedFromTheSummary) {
#if defined(__SANITIZE_ADDRESS__)
  // Sanitized builds: Mesa's llvmpipe keeps allocations it never frees (in its
  // JIT-compiled code, no frames to suppress by name); they are not rigcook's.
  setenv("ASAN_OPTIONS", "detect_leaks=0", 1);
#endif
  const std::string folder = Fresh(testing::ScratchPath("previews"));
  const std::string manifest = WriteManifest(folder, {"heavy", "child"});
  const testing::CommandResult cooked = testing::RunCli("-q cook " + testing::ShellQuote(manifest) + " --previews");
  ASSERT_EQ(cooked.exit_code, 0) << cooked.standard_error;
  const json summary = json::parse(testing::ReadFileBytes(folder + "/cooked/cook_summary.json"));
  ASSERT_EQ(summary["previews"].size(), 2u);
  for (const json& variant : summary["variants"]) {
    const std::string png = testing::ReadFileBytes(variant["preview"].get<std::string>());
    ASSERT_GT(png.size(), 1000u);
    EXPECT_EQ(png.substr(1, 3), "PNG");
    EXPECT_EQ(BigEndian(png, 16), 8u * 300u) << "bind pose, heat map and six frames side by side";
    EXPECT_EQ(BigEndian(png, 20), 300u);
  }
  // The preview subcommand alone, and its clear error on a file that is not cooked.
  const std::string single = folder + "/single.png";
  const testing::CommandResult preview = testing::RunCli("preview " + testing::ShellQuote(folder + "/cooked/heavy.glb") +
                                                         " --png " + testing::ShellQuote(single) + " --frames 2");
  ASSERT_EQ(preview.exit_code, 0) << preview.standard_error;
  EXPECT_EQ(BigEndian(testing::ReadFileBytes(single), 16), 4u * 300u);
  const testing::CommandResult refused =
      testing::RunCli("preview " + testing::ShellQuote(manifest) + " --png " + testing::ShellQuote(folder + "/no.png"));
  EXPECT_NE(refused.exit_code, 0);
  EXPECT_NE(refused.standard_error.find("manifest.json"), std::string::npos) << refused.standard_error;
  EXPECT_FALSE(testing::FileExists(folder + "/no.png"));
}

}  // namespace
}  // namespace rigcook
