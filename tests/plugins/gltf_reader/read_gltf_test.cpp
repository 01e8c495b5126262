#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "read_gltf.h"
#include "rigcook/plugin_abi.h"
#include "support/gltf_builder.h"
#include "support/recording_host.h"
#include "support/test_support.h"
#include "uri_policy.h"

namespace rigcook::gltf {
namespace {

using nlohmann::json;
using testing::Base64;
using testing::ScratchPath;
using testing::WriteFileBytes;

// Records the warnings a read produces.
using Warnings = testing::RecordingHost;

StatusOr<Scene> Read(const json& document, Warnings* warnings, const std::string& name = "test.gltf") {
  const std::string path = ScratchPath(name);
  WriteFileBytes(path, document.dump());
  return ReadGltf(path, {}, warnings->host());
}

// Appends raw bytes as a new buffer (data URI) and returns its index.
int AddBuffer(json* document, const std::vector<uint8_t>& bytes) {
  (*document)["buffers"].push_back(
      {{"byteLength", bytes.size()}, {"uri", "data:application/octet-stream;base64," + Base64(bytes)}});
  return static_cast<int>((*document)["buffers"].size() - 1);
}

// Adds an accessor over its own buffer and bufferView.
template <typename T>
int AddAccessor(json* document, const std::vector<T>& values, int component_type, const char* type,
                bool normalized = false) {
  std::vector<uint8_t> bytes(values.size() * sizeof(T));
  std::memcpy(bytes.data(), values.data(), bytes.size());
  const int buffer = AddBuffer(document, bytes);
  (*document)["bufferViews"].push_back({{"buffer", buffer}, {"byteLength", bytes.size()}});
  const int components = std::string(type) == "VEC4" ? 4 : std::string(type) == "VEC3" ? 3
                         : std::string(type) == "VEC2" ? 2 : 1;
  json accessor = {{"bufferView", (*document)["bufferViews"].size() - 1},
                   {"componentType", component_type},
                   {"count", values.size() / components},
                   {"type", type}};
  if (normalized) accessor["normalized"] = true;
  (*document)["accessors"].push_back(accessor);
  return static_cast<int>((*document)["accessors"].size() - 1);
}

// The single triangle with a two-joint skin attached.
json SkinnedTriangle(const std::vector<uint16_t>& joints, const std::vector<float>& weights) {
  json document = testing::SingleTriangleGltf();
  document["nodes"] = {{{"name", "root"}, {"children", {1}}}, {{"name", "tip"}, {"translation", {0, 1, 0}}},
                       {{"name", "mesh"}, {"mesh", 0}, {"skin", 0}}};
  document["scenes"][0]["nodes"] = {0, 2};
  const int matrices = AddAccessor<float>(&document,
      {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, -1, 0, 1},
      5126, "MAT4");
  document["accessors"][matrices]["type"] = "MAT4";
  document["accessors"][matrices]["count"] = 2;
  document["skins"] = {{{"joints", {0, 1}}, {"inverseBindMatrices", matrices}}};
  auto& attributes = document["meshes"][0]["primitives"][0]["attributes"];
  attributes["JOINTS_0"] = AddAccessor(&document, joints, 5123, "VEC4");
  attributes["WEIGHTS_0"] = AddAccessor(&document, weights, 5126, "VEC4");
  return document;
}

TEST(ReadGltf, ReadsATriangleAndComputesMissingNormals) {
  Warnings warnings;
  StatusOr<Scene> scene = Read(testing::SingleTriangleGltf(), &warnings);
  ASSERT_TRUE(scene.ok()) << scene.status().message();
  const Primitive& primitive = scene->meshes[0].primitives[0];
  EXPECT_EQ(primitive.vertex_count(), 3u);
  ASSERT_EQ(primitive.normals.size(), 3u);
  EXPECT_NEAR(primitive.normals[0][2], 1.0f, 1e-6f);
  EXPECT_TRUE(warnings.Warned("no normals"));
  EXPECT_EQ(scene->source.format, "glTF");
  EXPECT_FALSE(scene->source.draco_compressed);
}

TEST(ReadGltf, NormalizesWeightsAndWarns) {
  Warnings warnings;
  StatusOr<Scene> scene = Read(SkinnedTriangle({0, 1, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0},
                                               {0.4f, 0.4f, 0, 0, 0.5f, 0, 0, 0, 1, 0, 0, 0}),
                               &warnings);
  ASSERT_TRUE(scene.ok()) << scene.status().message();
  const Primitive& primitive = scene->meshes[0].primitives[0];
  EXPECT_NEAR(primitive.weights[0][0], 0.5f, 1e-6f);
  EXPECT_NEAR(primitive.weights[1][0], 1.0f, 1e-6f);
  EXPECT_TRUE(warnings.Warned("2 vertices had weights that did not sum to 1"));
  EXPECT_EQ(scene->nodes[2].skin, 0);
  EXPECT_EQ(scene->skins[0].inverse_bind_matrices[1][13], -1.0f);
}

TEST(ReadGltf, KeepsTheFourLargestOfEightInfluences) {
  json document = SkinnedTriangle({0, 1, 0, 1, 0, 1, 0, 1, 0, 1, 0, 1},
                                  {0.1f, 0.1f, 0.1f, 0.1f, 0.25f, 0.25f, 0.25f, 0.25f, 1, 0, 0, 0});
  // JOINTS_1/WEIGHTS_1 add four more influences per vertex (joints 0 and 1 again,
  // so the repeats must merge rather than count twice).
  document["skins"][0]["joints"] = {0, 1, 2};
  document["nodes"].push_back({{"name", "extra"}});
  document["nodes"][1]["children"] = {3};
  auto& attributes = document["meshes"][0]["primitives"][0]["attributes"];
  attributes["JOINTS_1"] = AddAccessor<uint16_t>(&document, {2, 2, 2, 2, 2, 0, 0, 0, 0, 0, 0, 0}, 5123, "VEC4");
  attributes["WEIGHTS_1"] = AddAccessor<float>(&document, {0.3f, 0.05f, 0.05f, 0.05f, 0.3f, 0, 0, 0, 0, 0, 0, 0}, 5126, "VEC4");
  document["accessors"][document["skins"][0]["inverseBindMatrices"].get<int>()]["count"] = 2;
  // Three joints need three matrices.
  const int matrices = AddAccessor<float>(&document,
      {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1,
       1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}, 5126, "MAT4");
  document["accessors"][matrices]["type"] = "MAT4";
  document["accessors"][matrices]["count"] = 3;
  document["skins"][0]["inverseBindMatrices"] = matrices;
  Warnings warnings;
  StatusOr<Scene> scene = Read(document, &warnings);
  ASSERT_TRUE(scene.ok()) << scene.status().message();
  const Primitive& primitive = scene->meshes[0].primitives[0];
  // Vertex 0: eight influences; the largest four are joint 2 at 0.3 then the 0.1s.
  EXPECT_EQ(primitive.joints[0][0], 2);
  float sum = 0;
  for (float w : primitive.weights[0]) sum += w;
  EXPECT_NEAR(sum, 1.0f, 1e-6f);
  EXPECT_TRUE(warnings.Warned("more than 4 influences"));
}

TEST(ReadGltf, RefusesAJointOutsideTheSkin) {
  Warnings warnings;
  StatusOr<Scene> scene = Read(SkinnedTriangle({0, 7, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0},
                                               {0.5f, 0.5f, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0}),
                               &warnings, "bad_joint.gltf");
  ASSERT_FALSE(scene.ok());
  EXPECT_NE(scene.status().message().find("bad_joint.gltf"), std::string::npos);
  EXPECT_NE(scene.status().message().find("joint 7"), std::string::npos) << scene.status().message();
}

TEST(ReadGltf, ReadsNormalizedTexcoordsStridedPositionsAndSparseAccessors) {
  json document = testing::SingleTriangleGltf();
  // Interleave positions with 4 bytes of padding: stride 16.
  std::vector<float> interleaved = {0, 0, 0, 99, 2, 0, 0, 99, 0, 2, 0, 99};
  const int position = AddAccessor(&document, interleaved, 5126, "SCALAR");
  const int view = document["accessors"][position]["bufferView"];
  document["bufferViews"][view]["byteStride"] = 16;
  document["accessors"][position]["type"] = "VEC3";
  document["accessors"][position]["count"] = 3;
  document["accessors"][position]["min"] = {0, 0, 0};
  document["accessors"][position]["max"] = {2, 2, 0};
  // Sparse: vertex 1 moves to x = 3.
  const int sparse_indices = AddBuffer(&document, {1, 0, 0, 0});
  document["bufferViews"].push_back({{"buffer", sparse_indices}, {"byteLength", 4}});
  std::vector<uint8_t> value(12);
  const float moved[3] = {3, 0, 0};
  std::memcpy(value.data(), moved, 12);
  const int sparse_values = AddBuffer(&document, value);
  document["bufferViews"].push_back({{"buffer", sparse_values}, {"byteLength", 12}});
  const size_t views = document["bufferViews"].size();
  document["accessors"][position]["sparse"] = {
      {"count", 1},
      {"indices", {{"bufferView", views - 2}, {"componentType", 5125}}},
      {"values", {{"bufferView", views - 1}}}};
  document["accessors"][position]["max"] = {3, 2, 0};
  auto& attributes = document["meshes"][0]["primitives"][0]["attributes"];
  attributes["POSITION"] = position;
  attributes["TEXCOORD_0"] = AddAccessor<uint16_t>(&document, {0, 0, 65535, 0, 0, 32768}, 5123, "VEC2", true);
  Warnings warnings;
  StatusOr<Scene> scene = Read(document, &warnings);
  ASSERT_TRUE(scene.ok()) << scene.status().message();
  const Primitive& primitive = scene->meshes[0].primitives[0];
  EXPECT_EQ(primitive.positions[1], (Float3{3, 0, 0}));
  EXPECT_EQ(primitive.positions[2], (Float3{0, 2, 0}));
  EXPECT_FLOAT_EQ(primitive.texcoords[1][0], 1.0f);
  EXPECT_NEAR(primitive.texcoords[2][1], 32768.0f / 65535.0f, 1e-7f);
}

TEST(ReadGltf, TurnsStripsAndFansIntoLists) {
  json document = testing::TriangleGltf({0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0}, {0, 1, 2, 3});
  document["meshes"][0]["primitives"][0]["mode"] = 5;
  Warnings warnings;
  StatusOr<Scene> strip = Read(document, &warnings);
  ASSERT_TRUE(strip.ok()) << strip.status().message();
  // glTF 2.0 3.7.2.1: odd strip triangles swap their last two corners.
  EXPECT_EQ(strip->meshes[0].primitives[0].indices, (std::vector<uint32_t>{0, 1, 2, 1, 3, 2}));
  document["meshes"][0]["primitives"][0]["mode"] = 6;
  StatusOr<Scene> fan = Read(document, &warnings);
  ASSERT_TRUE(fan.ok());
  EXPECT_EQ(fan->meshes[0].primitives[0].indices, (std::vector<uint32_t>{0, 1, 2, 0, 2, 3}));
}

TEST(ReadGltf, KeepsNodeTransformsExactlyAndNormalizesBadQuaternions) {
  json document = testing::SingleTriangleGltf();
  document["nodes"][0]["scale"] = {1, 2.5, 0.5};
  document["nodes"][0]["rotation"] = {0, 0, 0, 2};
  Warnings warnings;
  StatusOr<Scene> scene = Read(document, &warnings);
  ASSERT_TRUE(scene.ok()) << scene.status().message();
  EXPECT_EQ(scene->nodes[0].scale, (Float3{1, 2.5f, 0.5f}));
  EXPECT_EQ(scene->nodes[0].rotation, (Float4{0, 0, 0, 1}));
  EXPECT_TRUE(warnings.Warned("not unit length"));
}

TEST(ReadGltf, ReadsExternalBuffersInsideTheAssetFolder) {
  json document = testing::SingleTriangleGltf();
  const std::string uri = document["buffers"][0]["uri"];
  const std::string base64 = uri.substr(uri.find(',') + 1);
  // Decode by re-encoding a known buffer: rebuild the bytes from the data URI.
  std::vector<uint8_t> bytes;
  {
    const std::string alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    uint32_t accumulator = 0;
    int bits = 0;
    for (char c : base64) {
      if (c == '=') break;
      accumulator = (accumulator << 6) | static_cast<uint32_t>(alphabet.find(c));
      bits += 6;
      if (bits >= 8) {
        bits -= 8;
        bytes.push_back(static_cast<uint8_t>((accumulator >> bits) & 0xFF));
      }
    }
  }
  const std::string folder = ScratchPath("assets");
  std::filesystem::create_directories(folder + "/data");
  WriteFileBytes(folder + "/data/tri angle.bin", std::string(bytes.begin(), bytes.end()));
  document["buffers"][0]["uri"] = "data/tri%20angle.bin";
  const std::string path = folder + "/external.gltf";
  WriteFileBytes(path, document.dump());
  Warnings warnings;
  plugin::Host& host = warnings.host();
  StatusOr<Scene> scene = ReadGltf(path, {}, host);
  ASSERT_TRUE(scene.ok()) << scene.status().message();
  EXPECT_EQ(scene->meshes[0].primitives[0].positions[1], (Float3{1, 0, 0}));

  // A symbolic link inside the folder that points outside it is refused.
  std::filesystem::remove(folder + "/link.bin");
  std::filesystem::create_symlink("/etc/hostname", folder + "/link.bin");
  document["buffers"][0]["uri"] = "link.bin";
  WriteFileBytes(path, document.dump());
  StatusOr<Scene> linked = ReadGltf(path, {}, host);
  ASSERT_FALSE(linked.ok());
  EXPECT_NE(linked.status().message().find("outside"), std::string::npos) << linked.status().message();
}

TEST(ReadGltf, KeepsImageBytesAndMaterialJsonUntouched) {
  json document = testing::SingleTriangleGltf();
  const std::vector<uint8_t> png = {0x89, 'P', 'N', 'G', 13, 10, 26, 10, 1, 2, 3, 4};
  const int buffer = AddBuffer(&document, png);
  document["bufferViews"].push_back({{"buffer", buffer}, {"byteLength", png.size()}});
  document["images"] = {{{"bufferView", document["bufferViews"].size() - 1}, {"mimeType", "image/png"}}};
  document["textures"] = {{{"source", 0}, {"sampler", 0}}};
  document["samplers"] = {{{"magFilter", 9729}}};
  document["materials"] = {{{"name", "skin"},
                            {"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}},
                            {"extensions", {{"KHR_materials_unlit", json::object()}}}}};
  document["meshes"][0]["primitives"][0]["material"] = 0;
  Warnings warnings;
  StatusOr<Scene> scene = Read(document, &warnings);
  ASSERT_TRUE(scene.ok()) << scene.status().message();
  ASSERT_EQ(scene->images.size(), 1u);
  EXPECT_EQ(scene->images[0].bytes, png);
  EXPECT_EQ(scene->images[0].mime_type, "image/png");
  EXPECT_EQ(json::parse(scene->materials[0].json), document["materials"][0]);
  EXPECT_EQ(scene->materials[0].name, "skin");
  EXPECT_EQ(json::parse(scene->textures[0].json), document["textures"][0]);
}

TEST(ReadGltf, ReadsAnimationsWithEveryInterpolation) {
  json document = testing::SingleTriangleGltf();
  const int times = AddAccessor<float>(&document, {0, 1}, 5126, "SCALAR");
  const int linear = AddAccessor<float>(&document, {0, 0, 0, 1, 2, 3}, 5126, "VEC3");
  const int cubic = AddAccessor<float>(&document, {0, 0, 0, 1, 1, 1, 0, 0, 0, 0, 0, 0, 2, 2, 2, 0, 0, 0}, 5126, "VEC3");
  // Rotations as normalized shorts (KHR_mesh_quantization style).
  const int rotation = AddAccessor<int16_t>(&document, {0, 0, 0, 32767, 0, 0, 32767, 0}, 5122, "VEC4", true);
  document["animations"] = {{{"name", "clip"},
                             {"samplers", {{{"input", times}, {"output", linear}},
                                           {{"input", times}, {"output", cubic}, {"interpolation", "CUBICSPLINE"}},
                                           {{"input", times}, {"output", rotation}, {"interpolation", "STEP"}}}},
                             {"channels", {{{"sampler", 0}, {"target", {{"node", 0}, {"path", "translation"}}}},
                                           {{"sampler", 1}, {"target", {{"node", 0}, {"path", "scale"}}}},
                                           {{"sampler", 2}, {"target", {{"node", 0}, {"path", "rotation"}}}}}}}};
  Warnings warnings;
  StatusOr<Scene> scene = Read(document, &warnings);
  ASSERT_TRUE(scene.ok()) << scene.status().message();
  const Animation& animation = scene->animations[0];
  ASSERT_EQ(animation.channels.size(), 3u);
  EXPECT_EQ(animation.channels[0].values, (std::vector<float>{0, 0, 0, 1, 2, 3}));
  EXPECT_EQ(animation.channels[1].interpolation, Interpolation::kCubicSpline);
  EXPECT_EQ(animation.channels[1].values.size(), 18u);
  EXPECT_EQ(animation.channels[2].interpolation, Interpolation::kStep);
  EXPECT_FLOAT_EQ(animation.channels[2].values[3], 1.0f);
  EXPECT_FLOAT_EQ(animation.duration_s(), 1.0f);

  // A cubic spline sampler without its tangents is an error naming the channel.
  document["animations"][0]["samplers"][1]["output"] = linear;
  StatusOr<Scene> broken = Read(document, &warnings);
  ASSERT_FALSE(broken.ok());
  EXPECT_NE(broken.status().message().find("channel 1"), std::string::npos) << broken.status().message();
}

TEST(ReadGltf, RefusesAChildWithTwoParents) {
  json document = testing::SingleTriangleGltf();
  document["nodes"] = {{{"children", {2}}}, {{"children", {2}}}, {{"mesh", 0}}};
  Warnings warnings;
  StatusOr<Scene> scene = Read(document, &warnings);
  ASSERT_FALSE(scene.ok());
  EXPECT_NE(scene.status().message().find("child of both"), std::string::npos);
}

// A number no double holds is refused like any other unreadable JSON (the
// fuzzer found it thrown out of the reader).
TEST(ReadGltf, RefusesANumberTooLargeForADouble) {
  std::string text = testing::SingleTriangleGltf().dump();
  text.insert(text.size() - 1, ",\"extras\":1e999");
  const std::string path = ScratchPath("too_large.gltf");
  WriteFileBytes(path, text);
  Warnings warnings;
  plugin::Host& host = warnings.host();
  StatusOr<Scene> scene = ReadGltf(path, {}, host);
  ASSERT_FALSE(scene.ok());
  EXPECT_NE(scene.status().message().find("JSON"), std::string::npos) << scene.status().message();
}

TEST(ReadGltf, ReadsItsOwnDracoOutput) {
  RIGCOOK_REQUIRE_SHARED_ASSET(input, "khronos/cesium_man.gltf");
  const std::string output = ScratchPath("cesium.glb");
  const testing::CommandResult result =
      testing::RunCli("-q convert " + testing::ShellQuote(input) + " " + testing::ShellQuote(output));
  ASSERT_EQ(result.exit_code, 0) << result.standard_error;
  Warnings warnings;
  plugin::Host& host = warnings.host();
  StatusOr<Scene> scene = ReadGltf(output, {}, host);
  ASSERT_TRUE(scene.ok()) << scene.status().message();
  EXPECT_TRUE(scene->source.draco_compressed);
  EXPECT_EQ(scene->source.format, "GLB");
  EXPECT_EQ(scene->meshes[0].primitives[0].triangle_count(), 4672u);
  EXPECT_EQ(warnings.warning_count(), 0u) << warnings.warnings().front();
}

TEST(UriPolicy, AllowsPlainRelativePathsOnly) {
  const std::string folder = ScratchPath("uri");
  std::filesystem::create_directories(folder);
  EXPECT_TRUE(ResolveExternalUri("a/b.bin", folder, "f", "buffer 0").ok());
  EXPECT_TRUE(ResolveExternalUri("a%20b.bin", folder, "f", "buffer 0").ok());
  for (const char* bad : {"../x.bin", "/etc/passwd", "a/../../x", "%2E%2E/x", "http://host/x.bin",
                          "C:\\x.bin", "a\\..\\x", "%zz", "x%00.bin", ""}) {
    EXPECT_FALSE(ResolveExternalUri(bad, folder, "f", "buffer 0").ok()) << bad;
  }
}

}  // namespace
}  // namespace rigcook::gltf
