// Read -> Draco GLB -> read back, through the real plugins: geometry within the
// quantization steps, clips within the writer's pose error bound, everything
// else exact, and byte-identical re-encodes.
#include <gtest/gtest.h>

#include <filesystem>

#include "rigcook/pipeline.h"
#include "rigcook/procedural/test_character.h"
#include "rigcook/plugin_host.h"
#include "support/scene_compare.h"
#include "support/test_support.h"

namespace rigcook::testing {
namespace {

namespace fs = std::filesystem;

constexpr float kNormalToleranceDegrees = 0.5f;  // 10-bit octahedral normals

class RoundTrip : public ::testing::Test {
 protected:
  RoundTrip() : registry_(PluginRegistry::Discover({PluginDirectory()})) {}

  Scene Read(const std::string& path) {
    StatusOr<Scene> scene = ReadScene(registry_, path, {}, reporter_);
    EXPECT_TRUE(scene.ok()) << scene.status().message();
    return scene.ok() ? std::move(scene).value() : Scene();
  }

  void Convert(const std::string& input, const std::string& output, const Options& writer = {}) {
    const Status status = rigcook::Convert(registry_, input, output, {}, writer, reporter_);
    ASSERT_TRUE(status.ok()) << status.message();
  }

  // Converts, reads back and checks every primitive and the exact parts.
  void ExpectFaithful(const std::string& input, const std::string& output) {
    Convert(input, output);
    const Scene before = Read(input);
    const Scene after = Read(output);
    EXPECT_TRUE(after.source.draco_compressed);
    EXPECT_EQ(CompareExactParts(before, after), "");
    // The writer compacts clips within 1e-4 of the diagonal (its default).
    EXPECT_LE(LargestClipError(before, after), 1e-4 * (1 + 1e-3));
    ASSERT_EQ(before.meshes.size(), after.meshes.size());
    for (size_t m = 0; m < before.meshes.size(); ++m) {
      ASSERT_EQ(before.meshes[m].primitives.size(), after.meshes[m].primitives.size());
      EXPECT_EQ(before.meshes[m].name, after.meshes[m].name);
      for (size_t p = 0; p < before.meshes[m].primitives.size(); ++p) {
        const Primitive& a = before.meshes[m].primitives[p];
        const Primitive& b = after.meshes[m].primitives[p];
        const PrimitiveComparison comparison =
            ComparePrimitives(a, b, DracoTolerance(a, 14, 12, 12, kNormalToleranceDegrees));
        EXPECT_EQ(comparison.unmatched_vertices, 0u) << comparison.first_problem;
        EXPECT_EQ(comparison.attribute_mismatches, 0u) << comparison.first_problem;
        EXPECT_EQ(comparison.unmatched_triangles, 0u) << comparison.first_problem;
        EXPECT_EQ(a.triangle_count(), b.triangle_count());
        EXPECT_EQ(a.material, b.material);
        RecordProperty("max_weight_error", std::to_string(comparison.max_weight_error));
      }
    }
  }

  PluginRegistry registry_;
  Reporter reporter_;
};

TEST_F(RoundTrip, CesiumMan) {
  RIGCOOK_REQUIRE_SHARED_ASSET(input, "khronos/cesium_man.gltf");
  ExpectFaithful(input, OutputPath("cesium_man.glb"));
  // The source has about 210 vertices whose weights do not sum to 1: reported.
  EXPECT_GE(reporter_.warning_count(), 1u);
}

TEST_F(RoundTrip, RiggedSimple) {
  RIGCOOK_REQUIRE_SHARED_ASSET(input, "khronos/rigged_simple.gltf");
  ExpectFaithful(input, OutputPath("rigged_simple.glb"));
}

TEST_F(RoundTrip, ArtistRigGlb) {
  RIGCOOK_REQUIRE_SHARED_ASSET(input, "pab/arnaud.glb");
  ExpectFaithful(input, OutputPath("arnaud.glb"));
}

TEST_F(RoundTrip, ReencodingACookedFileKeepsItWithinOneQuantizationStep) {
  RIGCOOK_REQUIRE_SHARED_ASSET(input, "khronos/cesium_man.gltf");
  const std::string once = OutputPath("once.glb");
  Convert(input, once);
  ExpectFaithful(once, OutputPath("twice.glb"));
}

// The character built in code, plain and with each kind of mess the reader
// repairs; the cooked file must hold the repaired data.
struct CharacterCase {
  const char* name;
  procedural::TestCharacterOptions options;
  const char* expected_warning;  // nullptr: none expected
};

void PrintTo(const CharacterCase& character, std::ostream* out) { *out << character.name; }

class RoundTripCharacter : public RoundTrip, public ::testing::WithParamInterface<CharacterCase> {};

TEST_P(RoundTripCharacter, IsFaithfulAfterRepair) {
  const CharacterCase& character = GetParam();
  const std::string input = ScratchPath(std::string(character.name) + ".gltf");
  std::string error;
  ASSERT_TRUE(procedural::WriteTestCharacter(character.options, input, &error)) << error;
  std::vector<std::string> warnings;
  reporter_ = Reporter([&](Severity, const std::string&, const std::string&, const std::string& message) {
    warnings.push_back(message);
  });
  ExpectFaithful(input, OutputPath(std::string(character.name) + ".glb"));
  if (character.expected_warning != nullptr) {
    bool found = false;
    for (const std::string& warning : warnings) {
      found = found || warning.find(character.expected_warning) != std::string::npos;
    }
    EXPECT_TRUE(found) << "expected a warning containing '" << character.expected_warning << "'";
  }
  const Scene cooked = Read(OutputPath(std::string(character.name) + ".glb"));
  for (const Primitive& primitive : cooked.meshes.at(0).primitives) {
    EXPECT_EQ(primitive.normals.size(), primitive.vertex_count());
    EXPECT_TRUE(primitive.skinned());
  }
}

procedural::TestCharacterOptions CharacterOptions(bool normals, bool unnormalized, bool eight) {
  procedural::TestCharacterOptions options;
  options.with_normals = normals;
  options.unnormalized_weights = unnormalized;
  options.eight_influences = eight;
  return options;
}

INSTANTIATE_TEST_SUITE_P(
    Variants, RoundTripCharacter,
    ::testing::Values(CharacterCase{"plain", CharacterOptions(true, false, false), nullptr},
                      CharacterCase{"no_normals", CharacterOptions(false, false, false), "no normals"},
                      CharacterCase{"unnormalized", CharacterOptions(true, true, false), "did not sum to 1"},
                      CharacterCase{"eight_influences", CharacterOptions(true, false, true), "more than 4"}),
    [](const ::testing::TestParamInfo<CharacterCase>& param) { return std::string(param.param.name); });

TEST_F(RoundTrip, ClipErrorZeroKeepsEveryKeyExactly) {
  RIGCOOK_REQUIRE_SHARED_ASSET(input, "khronos/cesium_man.gltf");
  const std::string exact = OutputPath("cesium_man_exact_clips.glb");
  const std::string compact = OutputPath("cesium_man_compact_clips.glb");
  Convert(input, exact, {{"clips.max_error", "0"}});
  Convert(input, compact);
  const Scene before = Read(input);
  const Scene after = Read(exact);
  ASSERT_EQ(before.animations.size(), after.animations.size());
  for (size_t a = 0; a < before.animations.size(); ++a) {
    const std::vector<Channel>& x = before.animations[a].channels;
    const std::vector<Channel>& y = after.animations[a].channels;
    ASSERT_EQ(x.size(), y.size());
    for (size_t c = 0; c < x.size(); ++c) {
      EXPECT_EQ(x[c].node, y[c].node);
      EXPECT_EQ(x[c].path, y[c].path);
      EXPECT_EQ(x[c].times, y[c].times) << "channel " << c;
      EXPECT_EQ(x[c].values, y[c].values) << "channel " << c;
    }
  }
  EXPECT_EQ(LargestClipError(before, after), 0.0);
  // The default compacts: fewer bytes, within its bound.
  EXPECT_LT(ReadFileBytes(compact).size(), ReadFileBytes(exact).size());
  EXPECT_LE(LargestClipError(before, Read(compact)), 1e-4 * (1 + 1e-3));
  Reporter quiet;
  EXPECT_FALSE(rigcook::Convert(registry_, input, OutputPath("bad.glb"), {}, {{"clips.max_error", "-1"}}, quiet).ok());
  EXPECT_FALSE(rigcook::Convert(registry_, input, OutputPath("bad.glb"), {}, {{"clips.max_error", "x"}}, quiet).ok());
}

// --compression none: the same scene from plain accessors, in the same order:
// positions, texture coordinates and triangles exact, normals and weights
// within 1e-6 (both normalized again on reading).
TEST_F(RoundTrip, CompressionNoneKeepsEveryVertexExactly) {
  for (const char* name : {"khronos/cesium_man.gltf", "pab/arnaud.glb", "khronos/rigged_simple.gltf"}) {
    RIGCOOK_REQUIRE_SHARED_ASSET(input, name);
    const std::string output = OutputPath(std::string("uncompressed_") + fs::path(name).stem().string() + ".glb");
    Convert(input, output, {{"compression", "none"}});
    const Scene before = Read(input);
    const Scene after = Read(output);
    EXPECT_FALSE(after.source.draco_compressed) << name;
    EXPECT_EQ(CompareExactParts(before, after), "") << name;
    EXPECT_LE(LargestClipError(before, after), 1e-4 * (1 + 1e-3)) << name;
    ASSERT_EQ(before.meshes.size(), after.meshes.size());
    for (size_t m = 0; m < before.meshes.size(); ++m) {
      ASSERT_EQ(before.meshes[m].primitives.size(), after.meshes[m].primitives.size());
      for (size_t p = 0; p < before.meshes[m].primitives.size(); ++p) {
        const Primitive& a = before.meshes[m].primitives[p];
        const Primitive& b = after.meshes[m].primitives[p];
        EXPECT_EQ(a.positions, b.positions) << name;
        // (the reader normalizes normals again: within a float's last bits)
        ASSERT_EQ(a.normals.size(), b.normals.size()) << name;
        for (size_t v = 0; v < a.normals.size(); ++v) {
          for (int k = 0; k < 3; ++k) ASSERT_NEAR(a.normals[v][k], b.normals[v][k], 1e-6f) << name << " vertex " << v;
        }
        EXPECT_EQ(a.texcoords, b.texcoords) << name;
        EXPECT_EQ(a.indices, b.indices) << name;
        ASSERT_EQ(a.weights.size(), b.weights.size()) << name;
        for (size_t v = 0; v < a.weights.size(); ++v) {
          for (int k = 0; k < 4; ++k) {
            ASSERT_NEAR(a.weights[v][k], b.weights[v][k], 1e-6f) << name << " vertex " << v;
            if (a.weights[v][k] > 0) {
              ASSERT_EQ(a.joints[v][k], b.joints[v][k]) << name << " vertex " << v;
            }
          }
        }
      }
    }
  }
}

TEST_F(RoundTrip, StaticObj) {
  const std::string input = ScratchPath("box.obj");
  WriteFileBytes(input,
                 "v -1 -1 -1\nv 1 -1 -1\nv 1 1 -1\nv -1 1 -1\nv -1 -1 1\nv 1 -1 1\nv 1 1 1\nv -1 1 1\n"
                 "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n");
  ExpectFaithful(input, OutputPath("box.glb"));
}

TEST_F(RoundTrip, SameInputGivesByteIdenticalOutput) {
  RIGCOOK_REQUIRE_SHARED_ASSET(input, "khronos/cesium_man.gltf");
  const std::string first = OutputPath("first.glb");
  const std::string second = OutputPath("second.glb");
  Convert(input, first);
  Convert(input, second);
  EXPECT_EQ(ReadFileBytes(first), ReadFileBytes(second));
}

TEST_F(RoundTrip, MorePositionBitsMeanSmallerErrors) {
  RIGCOOK_REQUIRE_SHARED_ASSET(input, "khronos/cesium_man.gltf");
  const Scene before = Read(input);
  float errors[2];
  const int bits[2] = {8, 16};
  for (int i = 0; i < 2; ++i) {
    const std::string output = OutputPath("bits" + std::to_string(bits[i]) + ".glb");
    Convert(input, output, {{"draco.position_bits", std::to_string(bits[i])}});
    const Scene after = Read(output);
    const Primitive& a = before.meshes[0].primitives[0];
    const PrimitiveComparison comparison = ComparePrimitives(
        a, after.meshes[0].primitives[0], DracoTolerance(a, bits[i], 12, 12, kNormalToleranceDegrees));
    EXPECT_EQ(comparison.unmatched_vertices, 0u) << comparison.first_problem;
    errors[i] = comparison.max_position_error;
  }
  EXPECT_LT(errors[1] * 64, errors[0]) << "16-bit positions should be ~256x finer than 8-bit";
}

}  // namespace
}  // namespace rigcook::testing
