#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "rigcook/scene.h"
#include "rigcook/scene_abi.h"

namespace rigcook {
namespace {

// Two joints, one skinned triangle, one clip: small but complete.
Scene MakeScene() {
  Scene scene;
  scene.source.path = "test.gltf";
  Node root;
  root.name = "root";
  Node joint;
  joint.name = "bone";
  joint.parent = 0;
  joint.translation = {0, 1, 0};
  Node body;
  body.name = "body";
  body.mesh = 0;
  body.skin = 0;
  scene.nodes = {root, joint, body};
  scene.roots = {0, 2};
  Primitive primitive;
  primitive.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  primitive.normals = {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
  primitive.joints = {{0, 1, 0, 0}, {0, 0, 0, 0}, {1, 0, 0, 0}};
  primitive.weights = {{0.5f, 0.5f, 0, 0}, {1, 0, 0, 0}, {1, 0, 0, 0}};
  primitive.indices = {0, 1, 2};
  scene.meshes = {Mesh{"body", {primitive}}};
  Skin skin;
  skin.joints = {0, 1};
  skin.inverse_bind_matrices = {kIdentityMatrix, kIdentityMatrix};
  scene.skins = {skin};
  Channel channel;
  channel.node = 1;
  channel.path = AnimationPath::kRotation;
  channel.times = {0.0f, 1.0f};
  channel.values = {0, 0, 0, 1, 0, 0, 0.7071068f, 0.7071068f};
  scene.animations = {Animation{"turn", {channel}}};
  return scene;
}

TEST(SceneValidate, AcceptsAConsistentScene) { EXPECT_TRUE(MakeScene().Validate().ok()); }

// Each mutation breaks one rule; the message must name the object.
struct Breakage {
  const char* name;
  void (*apply)(Scene*);
  const char* expected_in_message;
};

const Breakage kBreakages[] = {
    {"parent out of range", [](Scene* s) { s->nodes[1].parent = 7; }, "node 1 'bone'"},
    {"parent cycle", [](Scene* s) { s->nodes[0].parent = 1; }, "cycle"},
    {"index out of range", [](Scene* s) { s->meshes[0].primitives[0].indices[2] = 3; }, "index 2"},
    {"index count", [](Scene* s) { s->meshes[0].primitives[0].indices.pop_back(); }, "multiple of 3"},
    {"NaN position",
     [](Scene* s) { s->meshes[0].primitives[0].positions[1][0] = std::numeric_limits<float>::quiet_NaN(); },
     "vertex 1 position"},
    {"normal count", [](Scene* s) { s->meshes[0].primitives[0].normals.pop_back(); }, "NORMAL"},
    {"weights not normalized", [](Scene* s) { s->meshes[0].primitives[0].weights[0][0] = 0.9f; },
     "weights sum"},
    {"joint out of skin", [](Scene* s) { s->meshes[0].primitives[0].joints[1][0] = 5; }, "names joint 5"},
    {"skin without matrices", [](Scene* s) { s->skins[0].inverse_bind_matrices.pop_back(); },
     "inverse bind"},
    {"duplicate joint", [](Scene* s) { s->skins[0].joints[1] = 0; }, "listed twice"},
    {"times not increasing", [](Scene* s) { s->animations[0].channels[0].times[1] = 0.0f; },
     "strictly increasing"},
    {"value count", [](Scene* s) { s->animations[0].channels[0].values.pop_back(); }, "values for 2"},
    {"animated matrix node", [](Scene* s) { s->nodes[1].matrix = kIdentityMatrix; }, "matrix"},
    {"non-unit rotation", [](Scene* s) { s->nodes[1].rotation = {0, 0, 0, 2}; }, "unit quaternion"},
    {"root with parent", [](Scene* s) { s->roots.push_back(1); }, "has a parent"},
    {"skin without mesh", [](Scene* s) { s->nodes[0].skin = 0; }, "no mesh"},
    {"material out of range", [](Scene* s) { s->meshes[0].primitives[0].material = 3; }, "material 3"},
};

class SceneValidateBreakage : public ::testing::TestWithParam<Breakage> {};

TEST_P(SceneValidateBreakage, IsRefusedWithAMessageNamingTheObject) {
  Scene scene = MakeScene();
  GetParam().apply(&scene);
  const Status status = scene.Validate();
  ASSERT_FALSE(status.ok()) << GetParam().name;
  EXPECT_EQ(status.code(), StatusCode::kInvalidInput);
  EXPECT_NE(status.message().find("test.gltf"), std::string::npos) << status.message();
  EXPECT_NE(status.message().find(GetParam().expected_in_message), std::string::npos)
      << status.message();
}

INSTANTIATE_TEST_SUITE_P(EveryRule, SceneValidateBreakage, ::testing::ValuesIn(kBreakages),
                         [](const ::testing::TestParamInfo<Breakage>& param) {
                           std::string name = param.param.name;
                           for (char& c : name) {
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           }
                           return name;
                         });

TEST(SceneMath, WorldMatricesComposeParentsFirst) {
  Scene scene = MakeScene();
  scene.nodes[0].translation = {1, 0, 0};
  scene.nodes[0].rotation = {0, 0, 0.7071068f, 0.7071068f};  // 90 degrees about Z
  const std::vector<Matrix4> world = ComputeWorldMatrices(scene);
  const Float3 origin = TransformPoint(world[1], {0, 0, 0});
  // The child's (0, 1, 0) offset turns to (-1, 0, 0) and moves by (1, 0, 0).
  EXPECT_NEAR(origin[0], 0.0f, 1e-6f);
  EXPECT_NEAR(origin[1], 0.0f, 1e-6f);
  EXPECT_NEAR(origin[2], 0.0f, 1e-6f);
}

TEST(SceneAbi, RoundTripsThroughTheCView) {
  Scene scene = MakeScene();
  scene.nodes[2].matrix = Matrix4{2, 0, 0, 0, 0, 2, 0, 0, 0, 0, 2, 0, 0, 0, 0, 1};
  scene.materials = {Material{"skin", "{\"name\":\"skin\"}"}};
  scene.images = {Image{"albedo", "image/png", {1, 2, 3}}};
  scene.source.draco_compressed = true;
  const SceneView view(scene);
  StatusOr<Scene> copy = SceneFromView(*view.get());
  ASSERT_TRUE(copy.ok()) << copy.status().message();
  EXPECT_TRUE(copy->Validate().ok());
  EXPECT_EQ(copy->nodes.size(), 3u);
  EXPECT_EQ(copy->nodes[1].name, "bone");
  ASSERT_TRUE(copy->nodes[2].matrix.has_value());
  EXPECT_EQ(*copy->nodes[2].matrix, *scene.nodes[2].matrix);
  EXPECT_FALSE(copy->nodes[1].matrix.has_value());
  EXPECT_EQ(copy->roots, scene.roots);
  EXPECT_EQ(copy->meshes[0].primitives[0].weights, scene.meshes[0].primitives[0].weights);
  EXPECT_EQ(copy->meshes[0].primitives[0].joints, scene.meshes[0].primitives[0].joints);
  EXPECT_TRUE(copy->meshes[0].primitives[0].texcoords.empty());
  EXPECT_EQ(copy->animations[0].channels[0].values, scene.animations[0].channels[0].values);
  EXPECT_EQ(copy->materials[0].json, scene.materials[0].json);
  EXPECT_EQ(copy->images[0].bytes, scene.images[0].bytes);
  EXPECT_TRUE(copy->source.draco_compressed);
}

TEST(SceneAbi, RefusesNullArraysWithCounts) {
  rc_scene view = {};
  view.node_count = 3;
  EXPECT_FALSE(SceneFromView(view).ok());
}

}  // namespace
}  // namespace rigcook
