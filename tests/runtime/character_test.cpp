// Loading cooked files into the runtime, and the runtime's animation and
// skinning against the importer's reference evaluation of the same file.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>

#include <nlohmann/json.hpp>

#include "cooked_files.h"
#include "rigcook/pipeline.h"
#include "rigcook/runtime/character.h"
#include "rigcook/runtime/jobs.h"
#include "rigcook/runtime/skinning_job.h"
#include "rigcook/scene_evaluation.h"
#include "support/test_support.h"

namespace rigcook::runtime {
namespace {

using nlohmann::json;

std::vector<uint8_t> Bytes(const std::string& path) {
  const std::string text = testing::ReadFileBytes(path);
  return std::vector<uint8_t>(text.begin(), text.end());
}

Character Load(const std::string& path) {
  Character character;
  const LoadResult result = LoadCharacterFile(path, &character);
  EXPECT_TRUE(result.ok()) << result.message;
  return character;
}

// The runtime's whole chain at time t: sampling, local-to-model, palette, skinning.
std::vector<SkinnedVertex> Pose(const Character& character, size_t clip, float t, SkinningPath path) {
  const size_t joints = static_cast<size_t>(character.skeleton.joint_count());
  std::vector<Transform> locals(joints);
  std::vector<Float4x4> models(joints), palette(joints);
  std::vector<uint32_t> cursors(character.animations[clip].tracks().size(), 0);
  SamplingJob sampling;
  sampling.animation = &character.animations[clip];
  sampling.rest_pose = character.skeleton.rest_pose();
  sampling.context.cursors = cursors;
  sampling.time_s = t;
  sampling.output = locals;
  EXPECT_TRUE(sampling.Run());
  LocalToModelJob local_to_model;
  local_to_model.skeleton = &character.skeleton;
  local_to_model.locals = locals;
  local_to_model.models = models;
  EXPECT_TRUE(local_to_model.Run());
  SkinningPaletteJob palette_job;
  palette_job.models = models;
  palette_job.inverse_bind_matrices = character.mesh.inverse_bind_matrices();
  palette_job.palette = palette;
  EXPECT_TRUE(palette_job.Run());
  std::vector<SkinnedVertex> skinned(character.mesh.vertices().size());
  SkinningJob skinning;
  skinning.palette = palette;
  skinning.vertices = character.mesh.vertices();
  skinning.output = skinned;
  skinning.path = path;
  EXPECT_TRUE(skinning.Run());
  return skinned;
}

// The importer's evaluation of every skinned primitive, in the runtime's order.
std::vector<Float3> ReferencePose(const Scene& scene, size_t clip, float t) {
  const std::vector<Matrix4> world = PoseWorldMatrices(scene, &scene.animations[clip], t);
  std::vector<Float3> positions;
  for (size_t n = 0; n < scene.nodes.size(); ++n) {
    if (scene.nodes[n].mesh < 0 || scene.nodes[n].skin != 0) continue;
    const Mesh& mesh = scene.meshes[static_cast<size_t>(scene.nodes[n].mesh)];
    for (size_t p = 0; p < mesh.primitives.size(); ++p) {
      for (const auto& q : SkinPositions(scene, static_cast<int>(n), static_cast<int>(p), world)) positions.push_back({q[0], q[1], q[2]});
    }
  }
  return positions;
}

void ExpectMatchesImporter(const std::string& path) {
  const Character character = Load(path);
  ASSERT_FALSE(character.animations.empty());
  PluginRegistry registry = PluginRegistry::Discover({testing::PluginDirectory()});
  Reporter reporter;
  StatusOr<Scene> scene = ReadScene(registry, path, {}, reporter);
  ASSERT_TRUE(scene.ok()) << scene.status().message();
  ASSERT_EQ(scene->animations.size(), character.animations.size());
  const Float3& low = character.mesh.bounds_min();
  const Float3& high = character.mesh.bounds_max();
  const double size = std::max({high.x - low.x, high.y - low.y, high.z - low.z});
  for (size_t clip = 0; clip < character.animations.size(); ++clip) {
    const float duration = character.animations[clip].duration_s();
    for (const float fraction : {0.0f, 0.13f, 0.37f, 0.5f, 0.91f, 1.0f}) {
      const float t = fraction * duration;
      const std::vector<Float3> expected = ReferencePose(*scene, clip, t);
      for (const SkinningPath skinning_path : {SkinningPath::kScalar, SkinningPath::kAuto}) {
        const std::vector<SkinnedVertex> skinned = Pose(character, clip, t, skinning_path);
        ASSERT_EQ(skinned.size(), expected.size());
        double worst = 0;
        for (size_t v = 0; v < skinned.size(); ++v) {
          const double dx = skinned[v].position[0] - expected[v].x, dy = skinned[v].position[1] - expected[v].y,
                       dz = skinned[v].position[2] - expected[v].z;
          worst = std::max(worst, std::sqrt(dx * dx + dy * dy + dz * dz));
        }
        EXPECT_LT(worst, 1e-5 * size) << "clip " << clip << " at " << t << " s, path " << ToString(skinning_path);
      }
    }
  }
}

TEST(Character, LoadsTheCookedHumanoid) {
  const std::string& path = testing::CookedHumanoid();
  ASSERT_FALSE(path.empty());
  const Character character = Load(path);
  const Skeleton& skeleton = character.skeleton;
  ASSERT_EQ(skeleton.joint_count(), 23);
  EXPECT_EQ(skeleton.names()[0], "hips");
  EXPECT_EQ(skeleton.parents()[0], -1);
  for (int j = 1; j < skeleton.joint_count(); ++j) {
    EXPECT_LT(skeleton.parents()[static_cast<size_t>(j)], j) << "parents come before children";
    EXPECT_GE(skeleton.parents()[static_cast<size_t>(j)], 0);
  }
  EXPECT_GE(skeleton.Find("l_knee"), 0);
  EXPECT_EQ(skeleton.Find("no such joint"), -1);
  ASSERT_EQ(character.animations.size(), 2u);
  EXPECT_EQ(character.animations[0].name(), "walk");
  EXPECT_EQ(character.animations[1].name(), "dance");
  EXPECT_FLOAT_EQ(character.animations[0].duration_s(), 1.0f);
  const SkinnedMesh& mesh = character.mesh;
  ASSERT_GT(mesh.vertices().size(), 100u);
  ASSERT_EQ(mesh.indices().size() % 3, 0u);
  for (uint32_t index : mesh.indices()) ASSERT_LT(index, mesh.vertices().size());
  for (const SkinVertex& v : mesh.vertices()) {
    uint32_t sum = 0;
    for (int k = 0; k < 4; ++k) {
      sum += v.weights[k];
      ASSERT_LT(v.joints[k], skeleton.joint_count());
    }
    ASSERT_EQ(sum, 65535u);
  }
  EXPECT_NEAR(mesh.bounds_max().y - mesh.bounds_min().y, 1.75, 0.05);
}

TEST(Character, HumanoidPlaysAsTheImporterEvaluatesIt) {
  const std::string& path = testing::CookedHumanoid();
  ASSERT_FALSE(path.empty());
  ExpectMatchesImporter(path);
}

TEST(Character, CesiumManPlaysAsTheImporterEvaluatesIt) {
  if (!testing::CookedCesiumMan()) GTEST_SKIP() << "../shared/assets/khronos/cesium_man.gltf is absent: skipping";
  ExpectMatchesImporter(*testing::CookedCesiumMan());
}

// ---- malformed files: refused with a status and a message, never a crash ----

struct Glb {
  json gltf;
  std::vector<uint8_t> bin;
};

Glb Split(const std::vector<uint8_t>& bytes) {
  uint32_t json_size = 0, bin_size = 0;
  std::memcpy(&json_size, bytes.data() + 12, 4);
  Glb glb;
  glb.gltf = json::parse(bytes.begin() + 20, bytes.begin() + 20 + json_size);
  const size_t bin_at = 20 + ((json_size + 3) & ~3u);
  std::memcpy(&bin_size, bytes.data() + bin_at, 4);
  glb.bin.assign(bytes.begin() + static_cast<std::ptrdiff_t>(bin_at + 8),
                 bytes.begin() + static_cast<std::ptrdiff_t>(bin_at + 8 + bin_size));
  return glb;
}

std::vector<uint8_t> Join(const Glb& glb) {
  std::string text = glb.gltf.dump();
  while (text.size() % 4) text += ' ';
  std::vector<uint8_t> bin = glb.bin;
  while (bin.size() % 4) bin.push_back(0);
  std::vector<uint8_t> out(28 + text.size() + bin.size());
  auto put = [&](size_t at, uint32_t value) { std::memcpy(out.data() + at, &value, 4); };
  put(0, 0x46546C67);
  put(4, 2);
  put(8, static_cast<uint32_t>(out.size()));
  put(12, static_cast<uint32_t>(text.size()));
  put(16, 0x4E4F534A);
  std::memcpy(out.data() + 20, text.data(), text.size());
  put(20 + text.size(), static_cast<uint32_t>(bin.size()));
  put(24 + text.size(), 0x004E4942);
  std::memcpy(out.data() + 28 + text.size(), bin.data(), bin.size());
  return out;
}

LoadResult LoadBytes(const std::vector<uint8_t>& bytes) {
  Character character;
  const LoadResult result = LoadCharacter(Span<const uint8_t>(bytes.data(), bytes.size()), &character);
  if (!result.ok()) {
    EXPECT_FALSE(result.message.empty());
    EXPECT_EQ(character.skeleton.joint_count(), 0) << "a refused file leaves the character empty";
    EXPECT_TRUE(character.mesh.vertices().empty());
  }
  return result;
}

// --compression none: the same character from plain accessors. Its vertices
// are the source's, exactly and in order (Draco would quantize and reorder).
TEST(Character, UncompressedFilesPlayAsTheImporterEvaluatesThem) {
  const std::string& path = testing::UncompressedHumanoid();
  ASSERT_FALSE(path.empty());
  ExpectMatchesImporter(path);
  PluginRegistry registry = PluginRegistry::Discover({testing::PluginDirectory()});
  Reporter reporter;
  StatusOr<Scene> source = ReadScene(registry, testing::HumanoidSource(), {}, reporter);
  ASSERT_TRUE(source.ok()) << source.status().message();
  std::vector<Float3> positions;
  for (const Mesh& mesh : source->meshes) {
    for (const Primitive& primitive : mesh.primitives) {
      for (const auto& p : primitive.positions) positions.push_back({p[0], p[1], p[2]});
    }
  }
  const Character character = Load(path);
  ASSERT_EQ(character.mesh.vertices().size(), positions.size());
  for (size_t v = 0; v < positions.size(); ++v) {
    const auto& loaded = character.mesh.vertices()[v].position;
    ASSERT_TRUE(loaded[0] == positions[v].x && loaded[1] == positions[v].y && loaded[2] == positions[v].z) << v;
  }
  const Character draco = Load(testing::CookedHumanoid());
  EXPECT_EQ(character.skeleton.joint_count(), draco.skeleton.joint_count());
  EXPECT_EQ(character.animations.size(), draco.animations.size());
  EXPECT_EQ(character.mesh.indices().size(), draco.mesh.indices().size());
  if (const std::optional<std::string> cesium = testing::UncompressedCesiumMan()) ExpectMatchesImporter(*cesium);
}

TEST(Character, RefusesTruncatedFiles) {
  const std::vector<uint8_t> bytes = Bytes(testing::CookedHumanoid());
  ASSERT_TRUE(LoadBytes(bytes).ok());
  std::vector<size_t> lengths = {0, 1, 11, 12, 19, 20, 21, 27, 28, 100};
  for (size_t k = 1; k < 64; ++k) lengths.push_back(bytes.size() * k / 64);
  lengths.push_back(bytes.size() - 1);
  for (size_t length : lengths) {
    const std::vector<uint8_t> cut(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(length));
    const LoadResult result = LoadBytes(cut);
    EXPECT_FALSE(result.ok()) << "cut at " << length << " of " << bytes.size();
  }
}

TEST(Character, SurvivesCorruptedBytes) {
  const std::vector<uint8_t> bytes = Bytes(testing::CookedHumanoid());
  uint32_t state = 12345;
  auto next = [&] { return state = state * 1664525u + 1013904223u; };
  int refused = 0;
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<uint8_t> corrupted = bytes;
    for (int flips = 0; flips < 4; ++flips) corrupted[next() % corrupted.size()] ^= static_cast<uint8_t>(1u + next() % 255u);
    refused += LoadBytes(corrupted).ok() ? 0 : 1;  // either loads or is refused; never crashes
  }
  EXPECT_GT(refused, 0);
}

void ExpectRefused(const std::function<void(Glb&)>& mutate, LoadStatus expected, const char* what) {
  Glb glb = Split(Bytes(testing::CookedHumanoid()));
  mutate(glb);
  const LoadResult result = LoadBytes(Join(glb));
  EXPECT_EQ(result.status, expected) << what << ": " << result.message;
}

TEST(Character, RefusesFilesOutsideTheContract) {
  ASSERT_TRUE(LoadBytes(Join(Split(Bytes(testing::CookedHumanoid())))).ok()) << "splitting and joining keeps the file";
  ExpectRefused([](Glb& g) { g.gltf.erase("skins"); }, LoadStatus::kOutsideContract, "no skin");
  ExpectRefused([](Glb& g) { g.gltf["skins"].push_back(g.gltf["skins"][0]); }, LoadStatus::kOutsideContract, "two skins");
  ExpectRefused([](Glb& g) { g.gltf["skins"][0]["joints"][3] = 999; }, LoadStatus::kBadData, "a missing joint node");
  ExpectRefused([](Glb& g) { g.gltf["skins"][0]["joints"][3] = g.gltf["skins"][0]["joints"][2]; }, LoadStatus::kBadData,
                "a repeated joint");
  ExpectRefused(
      [](Glb& g) { g.gltf["accessors"][g.gltf["skins"][0]["inverseBindMatrices"].get<size_t>()]["count"] = 10000000; },
      LoadStatus::kTruncated, "an accessor of 10 million elements in a small buffer");
  ExpectRefused(
      [](Glb& g) { g.gltf["accessors"][g.gltf["animations"][0]["samplers"][0]["input"].get<size_t>()]["count"] = 1u << 30; },
      LoadStatus::kTooLarge, "an accessor of a billion keys");
  ExpectRefused([](Glb& g) { g.gltf["bufferViews"][0]["byteLength"] = 1u << 30; }, LoadStatus::kTruncated,
                "a bufferView past the BIN chunk");
  ExpectRefused([](Glb& g) { g.gltf["buffers"][0]["uri"] = "../../etc/passwd"; }, LoadStatus::kOutsideContract,
                "an external buffer");
  ExpectRefused([](Glb& g) { g.gltf["meshes"][0]["primitives"][0].erase("extensions"); }, LoadStatus::kBadData,
                "a primitive without Draco whose accessors hold no data");
  ExpectRefused([](Glb& g) { g.gltf["animations"][0]["samplers"][0]["interpolation"] = "BEZIER"; }, LoadStatus::kBadData,
                "an unknown interpolation");
  ExpectRefused([](Glb& g) { g.gltf.erase("animations"); }, LoadStatus::kOutsideContract, "no clip");
  ExpectRefused([](Glb& g) { g.gltf["nodes"][0]["name"] = 7; }, LoadStatus::kBadJson, "a name that is a number");
  ExpectRefused(
      [](Glb& g) {
        const json& draco = g.gltf["meshes"][0]["primitives"][0]["extensions"]["KHR_draco_mesh_compression"];
        const size_t view = draco["bufferView"].get<size_t>();
        const size_t at = g.gltf["bufferViews"][view].value("byteOffset", size_t{0});
        for (size_t i = 0; i < 64; ++i) g.bin[at + i] ^= 0x5a;
      },
      LoadStatus::kBadData, "a corrupted Draco stream");
  ExpectRefused(
      [](Glb& g) {
        const size_t input = g.gltf["animations"][0]["samplers"][0]["input"].get<size_t>();
        g.gltf["animations"][0]["samplers"][0]["output"] = input;  // times are SCALAR, not VEC3/VEC4
      },
      LoadStatus::kOutsideContract, "keys of the wrong type");
}

TEST(Character, RefusesWhatIsNotAGlb) {
  const std::string text = "{\"asset\": {\"version\": \"2.0\"}}";
  EXPECT_EQ(LoadBytes(std::vector<uint8_t>(text.begin(), text.end())).status, LoadStatus::kNotGlb);
  Character character;
  const LoadResult missing = LoadCharacterFile(testing::ScratchPath("absent.glb"), &character);
  EXPECT_FALSE(missing.ok());
  EXPECT_NE(missing.message.find("absent.glb"), std::string::npos) << missing.message;
}

}  // namespace
}  // namespace rigcook::runtime
