#include "synthetic_character.h"

#include <cmath>
#include <cstdio>

#include "bench_support.h"
#include "rigcook/pipeline.h"

namespace rigcook::bench {
namespace {

struct Random {
  uint32_t state;
  float Next() {  // [0, 1)
    state = state * 1664525u + 1013904223u;
    return static_cast<float>(state >> 8) / 16777216.0f;
  }
};

}  // namespace

Scene SyntheticCharacter(int joint_count, int vertex_count, uint32_t seed) {
  Random random{seed * 2654435761u + 1u};
  Scene scene;
  Skin skin;
  skin.name = "skin";
  std::vector<Float3> joint_world(static_cast<size_t>(joint_count));
  for (int j = 0; j < joint_count; ++j) {
    Node node;
    node.name = "joint" + std::to_string(j);
    node.parent = j == 0 ? -1 : (j - 1) / 2;
    node.translation = j == 0 ? Float3{0, 1, 0} : Float3{0.1f * (random.Next() - 0.5f), 0.15f, 0.1f * (random.Next() - 0.5f)};
    const Float3 parent = j == 0 ? Float3{0, 0, 0} : joint_world[static_cast<size_t>(node.parent)];
    joint_world[static_cast<size_t>(j)] = {parent[0] + node.translation[0], parent[1] + node.translation[1],
                                           parent[2] + node.translation[2]};
    scene.nodes.push_back(node);
    skin.joints.push_back(j);
    const Float3& w = joint_world[static_cast<size_t>(j)];
    skin.inverse_bind_matrices.push_back({1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, -w[0], -w[1], -w[2], 1});
  }
  scene.roots.push_back(0);
  // A tube of rings x segments vertices, 1.8 m tall.
  const int segments = 32;
  const int rings = std::max(2, vertex_count / segments);
  Primitive primitive;
  for (int r = 0; r < rings; ++r) {
    for (int s = 0; s < segments; ++s) {
      const float angle = 6.2831853f * static_cast<float>(s) / segments;
      primitive.positions.push_back({0.2f * std::cos(angle), 1.8f * static_cast<float>(r) / (rings - 1), 0.2f * std::sin(angle)});
      primitive.normals.push_back({std::cos(angle), 0, std::sin(angle)});
      Joints4 joints;
      Float4 weights;
      float total = 0;
      for (int k = 0; k < 4; ++k) {
        uint16_t joint;
        bool repeated;
        do {
          joint = static_cast<uint16_t>(random.Next() * static_cast<float>(joint_count));
          repeated = false;
          for (int q = 0; q < k; ++q) repeated |= joints[static_cast<size_t>(q)] == joint;
        } while (repeated && joint_count >= 4);
        joints[static_cast<size_t>(k)] = joint;
        weights[static_cast<size_t>(k)] = 0.1f + random.Next();
        total += weights[static_cast<size_t>(k)];
      }
      for (float& w : weights) w /= total;
      primitive.joints.push_back(joints);
      primitive.weights.push_back(weights);
    }
  }
  for (int r = 0; r + 1 < rings; ++r) {
    for (int s = 0; s < segments; ++s) {
      const uint32_t a = static_cast<uint32_t>(r * segments + s), b = static_cast<uint32_t>(r * segments + (s + 1) % segments);
      const uint32_t c = a + segments, d = b + segments;
      primitive.indices.insert(primitive.indices.end(), {a, c, b, b, c, d});
    }
  }
  Mesh mesh;
  mesh.name = "body";
  mesh.primitives.push_back(std::move(primitive));
  scene.meshes.push_back(std::move(mesh));
  Node mesh_node;
  mesh_node.name = "body";
  mesh_node.mesh = 0;
  mesh_node.skin = 0;
  scene.nodes.push_back(mesh_node);
  scene.roots.push_back(joint_count);
  scene.skins.push_back(skin);
  Animation clip;
  clip.name = "wave";
  const int keys = 31;
  for (int j = 0; j < joint_count; ++j) {
    Channel rotation;
    rotation.node = j;
    rotation.path = AnimationPath::kRotation;
    const float phase = 6.2831853f * random.Next();
    for (int k = 0; k < keys; ++k) {
      const float t = static_cast<float>(k) / (keys - 1);
      const float half = 0.25f * std::sin(6.2831853f * t + phase);
      rotation.times.push_back(t);
      rotation.values.insert(rotation.values.end(), {0, 0, std::sin(half), std::cos(half)});
    }
    clip.channels.push_back(std::move(rotation));
  }
  Channel translation;
  translation.node = 0;
  translation.path = AnimationPath::kTranslation;
  for (int k = 0; k < keys; ++k) {
    const float t = static_cast<float>(k) / (keys - 1);
    translation.times.push_back(t);
    translation.values.insert(translation.values.end(), {0, 1 + 0.05f * std::sin(6.2831853f * t), t});
  }
  clip.channels.push_back(std::move(translation));
  scene.animations.push_back(std::move(clip));
  return scene;
}

std::string CookSyntheticCharacter(int joint_count, int vertex_count, uint32_t seed) {
  const Scene scene = SyntheticCharacter(joint_count, vertex_count, seed);
  const Status valid = scene.Validate();
  if (!valid.ok()) {
    std::fprintf(stderr, "synthetic character: %s\n", valid.message().c_str());
    return {};
  }
  const std::string path =
      Scratch("synthetic_" + std::to_string(joint_count) + "_" + std::to_string(vertex_count) + "_" + std::to_string(seed) + ".glb");
  Reporter reporter;
  const Status written = WriteSceneAtomically(Registry(), scene, path, {}, reporter);
  if (!written.ok()) {
    std::fprintf(stderr, "synthetic character: %s\n", written.message().c_str());
    return {};
  }
  return path;
}

}  // namespace rigcook::bench
