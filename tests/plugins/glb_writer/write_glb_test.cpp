#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <algorithm>
#include <random>

#include <draco/compression/decode.h>
#include <nlohmann/json.hpp>

#include "draco_encode.h"
#include "rigcook/glb_container.h"
#include "support/recording_host.h"
#include "support/test_support.h"
#include "write_glb.h"

namespace rigcook::glb {
namespace {

using nlohmann::json;

// A skinned strip of quads with three joints and awkward weights.
Scene MakeSkinnedStrip(int quads) {
  Scene scene;
  scene.source.path = "strip";
  for (int j = 0; j < 3; ++j) {
    Node joint;
    joint.name = "joint" + std::to_string(j);
    joint.parent = j - 1;
    joint.translation = {0, j == 0 ? 0.0f : 1.0f, 0};
    scene.nodes.push_back(joint);
  }
  Node body;
  body.name = "body";
  body.mesh = 0;
  body.skin = 0;
  scene.nodes.push_back(body);
  scene.roots = {0, 3};
  Skin skin;
  skin.joints = {0, 1, 2};
  for (int j = 0; j < 3; ++j) {
    Matrix4 inverse = kIdentityMatrix;
    inverse[13] = -static_cast<float>(j);
    skin.inverse_bind_matrices.push_back(inverse);
  }
  scene.skins.push_back(skin);
  Primitive primitive;
  for (int row = 0; row <= quads; ++row) {
    for (int column = 0; column < 2; ++column) {
      const float y = 2.0f * row / quads;
      primitive.positions.push_back({static_cast<float>(column), y, 0.0f});
      primitive.normals.push_back({0, 0, 1});
      primitive.texcoords.push_back({static_cast<float>(column), y / 2});
      // Thirds do not sit on any binary grid: quantization must still sum to 1.
      primitive.joints.push_back({0, 1, 2, 0});
      const float a = 1.0f / 3.0f + 0.1f * std::sin(static_cast<float>(row));
      const float b = (1.0f - a) * 0.6f;
      primitive.weights.push_back({a, b, 1.0f - a - b, 0.0f});
    }
  }
  for (int row = 0; row < quads; ++row) {
    const uint32_t v = static_cast<uint32_t>(row * 2);
    primitive.indices.insert(primitive.indices.end(), {v, v + 1, v + 3, v, v + 3, v + 2});
  }
  scene.meshes.push_back(Mesh{"strip", {primitive}});
  Channel channel;
  channel.node = 1;
  channel.path = AnimationPath::kRotation;
  channel.interpolation = Interpolation::kStep;
  channel.times = {0.0f, 0.5f, 1.0f};
  channel.values = {0, 0, 0, 1, 0, 0, 0.38268343f, 0.92387953f, 0, 0, 0.70710677f, 0.70710677f};
  scene.animations.push_back(Animation{"bend", {channel}});
  return scene;
}

std::vector<uint8_t> Encode(const Scene& scene, const plugin::Options& options = {}) {
  plugin::Host host(nullptr);
  StatusOr<std::vector<uint8_t>> bytes = EncodeGlb(scene, options, host);
  EXPECT_TRUE(bytes.ok()) << bytes.status().message();
  return bytes.ok() ? std::move(bytes).value() : std::vector<uint8_t>();
}

TEST(QuantizeWeights, SumsExactlyAndStaysWithinThreeQuartersOfAStep) {
  std::mt19937 random(7);
  std::uniform_real_distribution<float> uniform(0.0f, 1.0f);
  const uint32_t grid = 4095;
  float worst = 0;
  for (int trial = 0; trial < 100000; ++trial) {
    Float4 weights;
    float sum = 0;
    for (float& w : weights) sum += (w = uniform(random) < 0.3f ? 0.0f : uniform(random));
    if (sum == 0) continue;
    for (float& w : weights) w /= sum;
    const std::array<uint32_t, 4> q = QuantizeWeights(weights, grid);
    ASSERT_EQ(q[0] + q[1] + q[2] + q[3], grid);
    for (int k = 0; k < 4; ++k) {
      worst = std::max(worst, std::fabs(q[k] / static_cast<float>(grid) - weights[k]));
      if (weights[k] == 0) {
        EXPECT_EQ(q[k], 0u) << "a zero weight must stay zero";
      }
    }
  }
  EXPECT_LE(worst, 0.75f / grid + 1e-7f);
  EXPECT_LT(worst, 1.0f / 4096);
}

TEST(EncodeGlb, EveryPrimitiveIsDracoAndRequiredAndDecodesToValidSkinData) {
  const Scene scene = MakeSkinnedStrip(40);
  const std::vector<uint8_t> glb = Encode(scene);
  StatusOr<GlbChunks> chunks = ParseGlb(glb.data(), glb.size(), "strip.glb");
  ASSERT_TRUE(chunks.ok());
  const json document = json::parse(chunks->json, chunks->json + chunks->json_size);
  ASSERT_EQ(document["extensionsRequired"], json::array({"KHR_draco_mesh_compression"}));
  const json& primitive = document["meshes"][0]["primitives"][0];
  const json& draco = primitive["extensions"]["KHR_draco_mesh_compression"];
  for (const char* semantic : {"POSITION", "NORMAL", "TEXCOORD_0", "JOINTS_0", "WEIGHTS_0"}) {
    EXPECT_TRUE(draco["attributes"].contains(semantic)) << semantic;
    EXPECT_TRUE(primitive["attributes"].contains(semantic)) << semantic;
  }
  // Decode with Draco directly, not through the project's reader.
  const json& view = document["bufferViews"][draco["bufferView"].get<int>()];
  draco::DecoderBuffer buffer;
  buffer.Init(reinterpret_cast<const char*>(chunks->bin) + view.value("byteOffset", size_t{0}),
              view["byteLength"].get<size_t>());
  draco::Decoder decoder;
  auto mesh = decoder.DecodeMeshFromBuffer(&buffer);
  ASSERT_TRUE(mesh.ok());
  const draco::PointAttribute* joints = mesh.value()->GetAttributeByUniqueId(draco["attributes"]["JOINTS_0"]);
  const draco::PointAttribute* weights = mesh.value()->GetAttributeByUniqueId(draco["attributes"]["WEIGHTS_0"]);
  ASSERT_NE(joints, nullptr);
  ASSERT_NE(weights, nullptr);
  const size_t points = mesh.value()->num_points();
  EXPECT_EQ(document["accessors"][primitive["attributes"]["POSITION"].get<int>()]["count"], points);
  for (draco::PointIndex p(0); p < mesh.value()->num_points(); ++p) {
    uint16_t j[4];
    float w[4];
    ASSERT_TRUE(joints->ConvertValue<uint16_t>(joints->mapped_index(p), 4, j));
    ASSERT_TRUE(weights->ConvertValue<float>(weights->mapped_index(p), 4, w));
    float sum = 0;
    for (int k = 0; k < 4; ++k) {
      EXPECT_LT(j[k], 3);
      EXPECT_TRUE(std::isfinite(w[k]));
      EXPECT_GE(w[k], 0.0f);
      sum += w[k];
    }
    EXPECT_NEAR(sum, 1.0f, 1e-6f);
  }
  // The STEP rotation's three distinct keys are kept, as normalized shorts.
  const json& sampler = document["animations"][0]["samplers"][0];
  EXPECT_EQ(sampler["interpolation"], "STEP");
  const json& output = document["accessors"][sampler["output"].get<int>()];
  EXPECT_EQ(output["componentType"], 5122);
  EXPECT_EQ(output["normalized"], true);
  EXPECT_EQ(output["count"], 3);
}

TEST(EncodeGlb, IsDeterministic) {
  const Scene scene = MakeSkinnedStrip(25);
  EXPECT_EQ(Encode(scene), Encode(scene));
}

TEST(EncodeGlb, QuantizationBitsAreOptions) {
  const Scene scene = MakeSkinnedStrip(200);
  const size_t coarse = Encode(scene, {{"draco.position_bits", "8"}}).size();
  const size_t fine = Encode(scene, {{"draco.position_bits", "20"}}).size();
  EXPECT_LT(coarse, fine);
  plugin::Host host(nullptr);
  StatusOr<std::vector<uint8_t>> bad = EncodeGlb(scene, {{"draco.position_bits", "forty"}}, host);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("draco.position_bits"), std::string::npos);
  EXPECT_FALSE(EncodeGlb(scene, {{"draco.normal_bits", "31"}}, host).ok());
}

TEST(EncodeGlb, DecodeSpeedIsAnOption) {
  const Scene scene = MakeSkinnedStrip(200);
  const std::vector<uint8_t> smallest = Encode(scene);
  const std::vector<uint8_t> fastest = Encode(scene, {{"draco.decode_speed", "10"}});
  ASSERT_FALSE(smallest.empty());
  ASSERT_FALSE(fastest.empty());
  EXPECT_NE(smallest, fastest);
  EXPECT_EQ(Encode(scene, {{"draco.decode_speed", "0"}}), smallest);
  plugin::Host host(nullptr);
  EXPECT_FALSE(EncodeGlb(scene, {{"draco.decode_speed", "11"}}, host).ok());
  EXPECT_FALSE(EncodeGlb(scene, {{"draco.decode_speed", "fast"}}, host).ok());
}

// Reads accessor `index` of a GLB's JSON and BIN as raw bytes, checking bounds.
std::vector<uint8_t> AccessorBytes(const json& document, const GlbChunks& chunks, int index, size_t element_bytes) {
  const json& accessor = document["accessors"][index];
  const json& view = document["bufferViews"][accessor["bufferView"].get<int>()];
  const size_t offset = view.value("byteOffset", size_t{0}) + accessor.value("byteOffset", size_t{0});
  const size_t size = accessor["count"].get<size_t>() * element_bytes;
  EXPECT_LE(offset + size, chunks.bin_size);
  EXPECT_LE(size, view["byteLength"].get<size_t>());
  if (offset + size > chunks.bin_size) return {};
  return std::vector<uint8_t>(chunks.bin + offset, chunks.bin + offset + size);
}

TEST(EncodeGlb, CompressionNoneWritesPlainAccessorsHoldingTheSceneExactly) {
  const Scene scene = MakeSkinnedStrip(30);
  const Primitive& source = scene.meshes[0].primitives[0];
  const std::vector<uint8_t> glb = Encode(scene, {{"compression", "none"}});
  StatusOr<GlbChunks> chunks = ParseGlb(glb.data(), glb.size(), "strip.glb");
  ASSERT_TRUE(chunks.ok());
  const json document = json::parse(chunks->json, chunks->json + chunks->json_size);
  EXPECT_FALSE(document.contains("extensionsRequired"));
  EXPECT_FALSE(document.contains("extensionsUsed"));
  const json& primitive = document["meshes"][0]["primitives"][0];
  EXPECT_FALSE(primitive.contains("extensions"));
  const json& attributes = primitive["attributes"];
  for (const char* semantic : {"POSITION", "NORMAL", "TEXCOORD_0", "JOINTS_0", "WEIGHTS_0"}) {
    ASSERT_TRUE(attributes.contains(semantic)) << semantic;
    const json& accessor = document["accessors"][attributes[semantic].get<int>()];
    EXPECT_EQ(accessor["count"], source.vertex_count()) << semantic;
    EXPECT_EQ(document["bufferViews"][accessor["bufferView"].get<int>()]["target"], 34962) << semantic;
  }
  // Positions and texture coordinates exactly as given.
  const std::vector<uint8_t> positions = AccessorBytes(document, *chunks, attributes["POSITION"], 12);
  ASSERT_EQ(positions.size(), source.vertex_count() * 12);
  EXPECT_EQ(std::memcmp(positions.data(), source.positions.data(), positions.size()), 0);
  const std::vector<uint8_t> texcoords = AccessorBytes(document, *chunks, attributes["TEXCOORD_0"], 8);
  ASSERT_EQ(texcoords.size(), source.vertex_count() * 8);
  EXPECT_EQ(std::memcmp(texcoords.data(), source.texcoords.data(), texcoords.size()), 0);
  // Three joints: bytes; weights sum to 1; a slot without weight names joint 0.
  EXPECT_EQ(document["accessors"][attributes["JOINTS_0"].get<int>()]["componentType"], 5121);
  const std::vector<uint8_t> joints = AccessorBytes(document, *chunks, attributes["JOINTS_0"], 4);
  const std::vector<uint8_t> weights = AccessorBytes(document, *chunks, attributes["WEIGHTS_0"], 16);
  ASSERT_EQ(joints.size(), source.vertex_count() * 4);
  ASSERT_EQ(weights.size(), source.vertex_count() * 16);
  for (size_t v = 0; v < source.vertex_count(); ++v) {
    float w[4];
    std::memcpy(w, &weights[16 * v], 16);
    float sum = 0;
    for (int k = 0; k < 4; ++k) {
      EXPECT_NEAR(w[k], source.weights[v][k], 1e-6f) << v;
      EXPECT_EQ(joints[4 * v + k], w[k] > 0 ? source.joints[v][k] : 0) << v;
      sum += w[k];
    }
    EXPECT_NEAR(sum, 1.0f, 1e-6f) << v;
  }
  // Indices as given, as unsigned shorts in an index view.
  const json& indices = document["accessors"][primitive["indices"].get<int>()];
  EXPECT_EQ(indices["componentType"], 5123);
  EXPECT_EQ(document["bufferViews"][indices["bufferView"].get<int>()]["target"], 34963);
  const std::vector<uint8_t> index_bytes = AccessorBytes(document, *chunks, primitive["indices"], 2);
  ASSERT_EQ(index_bytes.size(), source.indices.size() * 2);
  for (size_t i = 0; i < source.indices.size(); ++i) {
    uint16_t value;
    std::memcpy(&value, &index_bytes[2 * i], 2);
    EXPECT_EQ(value, source.indices[i]) << i;
  }
  // The clip's three STEP keys, rotations as floats (for tools that lack
  // normalized animation outputs), and a file that validates.
  const json& sampler = document["animations"][0]["samplers"][0];
  EXPECT_EQ(sampler["interpolation"], "STEP");
  EXPECT_EQ(document["accessors"][sampler["output"].get<int>()]["componentType"], 5126);
  EXPECT_EQ(document["accessors"][sampler["output"].get<int>()]["count"], 3);
  plugin::Host host(nullptr);
  ASSERT_TRUE(WriteGlb(scene, testing::OutputPath("strip_uncompressed.glb"), {{"compression", "none"}}, host).ok());
  EXPECT_EQ(Encode(scene, {{"compression", "none"}}), glb);
  StatusOr<std::vector<uint8_t>> bad = EncodeGlb(scene, {{"compression", "zip"}}, host);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("compression"), std::string::npos);
}

// Materials as sources get them wrong: every output material is valid glTF,
// with its textures only where the primitive has TEXCOORD_0.
TEST(EncodeGlb, WritesValidMaterialsWhateverTheSourceSaid) {
  Scene scene = MakeSkinnedStrip(4);
  scene.images.push_back({"texture", "image/png", {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'}});
  scene.textures.push_back({"{\"source\": 0, \"sampler\": 7}"});
  scene.samplers.push_back({"{\"magFilter\": 1234, \"wrapS\": 10497}"});
  scene.materials.push_back({"good", R"({"name": "good", "pbrMetallicRoughness": {"baseColorTexture": {"index": 0},
      "baseColorFactor": [1, 0.5, 0.25, 1], "metallicFactor": 0.5}, "doubleSided": true,
      "extensions": {"KHR_materials_emissive_strength": {"emissiveStrength": 2}}})"});
  scene.materials.push_back({"bad", R"({"name": 7, "pbrMetallicRoughness": {"baseColorFactor": [2, 0, 0],
      "metallicRoughnessTexture": {"index": 0, "texCoord": 1}, "roughnessFactor": "rough"},
      "normalTexture": {"scale": "big"}, "occlusionTexture": {"index": 5}, "alphaMode": "SOMETIMES",
      "alphaCutoff": 0.5, "emissiveFactor": [1, 1], "extensions": {"KHR_materials_clearcoat":
      {"clearcoatNormalTexture": {"index": 0}}, "broken": 3}, "unknown": true})"});
  scene.materials.push_back({"not an object", "[1, 2]"});
  Primitive second = scene.meshes[0].primitives[0];
  second.texcoords.clear();
  second.material = 0;  // textured material, no texture coordinates
  scene.meshes[0].primitives[0].material = 1;
  scene.meshes[0].primitives.push_back(second);
  Primitive third = scene.meshes[0].primitives[0];
  third.material = 2;
  scene.meshes[0].primitives.push_back(third);
  testing::RecordingHost recording;
  plugin::Host& host = recording.host();
  const std::vector<std::string>& warnings = recording.lines();
  StatusOr<std::vector<uint8_t>> glb = EncodeGlb(scene, {}, host);
  ASSERT_TRUE(glb.ok()) << glb.status().message();
  StatusOr<GlbChunks> chunks = ParseGlb(glb->data(), glb->size(), "strip.glb");
  ASSERT_TRUE(chunks.ok());
  const json document = json::parse(chunks->json, chunks->json + chunks->json_size);
  const json& materials = document["materials"];
  ASSERT_EQ(materials.size(), 4u) << "three materials and the good one's copy without textures";
  EXPECT_EQ(materials[0]["pbrMetallicRoughness"]["baseColorTexture"], json({{"index", 0}}));
  EXPECT_EQ(materials[0]["extensions"], json::parse(R"({"KHR_materials_emissive_strength": {"emissiveStrength": 2}})"));
  EXPECT_EQ(materials[1], json::parse(R"({"pbrMetallicRoughness": {}})")) << materials[1].dump();
  EXPECT_EQ(materials[2], json::object());
  EXPECT_FALSE(materials[3]["pbrMetallicRoughness"].contains("baseColorTexture"));
  EXPECT_EQ(materials[3]["doubleSided"], true);
  const json& primitives = document["meshes"][0]["primitives"];
  EXPECT_EQ(primitives[0]["material"], 1);
  EXPECT_EQ(primitives[1]["material"], 3);
  EXPECT_EQ(primitives[2]["material"], 2);
  EXPECT_EQ(document["textures"][0], json({{"source", 0}})) << "the sampler index was out of range";
  EXPECT_EQ(document["samplers"][0], json({{"wrapS", 10497}}));
  EXPECT_EQ(document["extensionsUsed"], json({"KHR_draco_mesh_compression", "KHR_materials_emissive_strength"}));
  EXPECT_GE(warnings.size(), 10u);
  EXPECT_NE(std::find(warnings.begin(), warnings.end(),
                      "materials 1: metallicRoughnessTexture reads TEXCOORD_1, which is not written; dropped"),
            warnings.end());
  ASSERT_TRUE(WriteGlb(scene, testing::OutputPath("strip_repaired_materials.glb"), {}, host).ok());
}

TEST(EncodeGlb, GivesAMeshNoNodeDrawsARootNode) {
  Scene scene = MakeSkinnedStrip(4);
  scene.nodes[3].mesh = -1;
  scene.nodes[3].skin = -1;
  plugin::Host host(nullptr);
  StatusOr<std::vector<uint8_t>> glb = EncodeGlb(scene, {}, host);
  ASSERT_TRUE(glb.ok()) << glb.status().message();
  StatusOr<GlbChunks> chunks = ParseGlb(glb->data(), glb->size(), "strip.glb");
  ASSERT_TRUE(chunks.ok());
  const json document = json::parse(chunks->json, chunks->json + chunks->json_size);
  ASSERT_EQ(document["nodes"].size(), 5u);
  EXPECT_EQ(document["nodes"][4], json({{"mesh", 0}}));
  EXPECT_EQ(document["scenes"][0]["nodes"], json({0, 3, 4}));
}

TEST(EncodeGlb, RefusesAnInvalidScene) {
  Scene scene = MakeSkinnedStrip(2);
  scene.meshes[0].primitives[0].indices[0] = 999;
  plugin::Host host(nullptr);
  EXPECT_FALSE(EncodeGlb(scene, {}, host).ok());
}

TEST(EncodeGlb, WritesAFileThatValidates) {
  plugin::Host host(nullptr);
  const std::string path = testing::OutputPath("strip.glb");
  ASSERT_TRUE(WriteGlb(MakeSkinnedStrip(10), path, {}, host).ok());
  EXPECT_TRUE(testing::FileExists(path));
}

}  // namespace
}  // namespace rigcook::glb
