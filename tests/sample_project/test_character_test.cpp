// Tests of the procedural test character: skeleton and skin, topology and winding
// of every part, weights, animations, determinism, and the written file.
#include "rigcook/procedural/test_character.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <map>
#include <numeric>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "support/test_support.h"

namespace {

using rigcook::procedural::MakeStaticBodyObj;
using rigcook::procedural::MakeTestCharacter;
using rigcook::procedural::TestCharacterOptions;
using rigcook::procedural::WriteTestCharacter;

const std::vector<std::string> kJointNames = {
    "hips",    "spine",   "chest",      "neck",    "head",    "l_shoulder",
    "l_elbow", "l_wrist", "r_shoulder", "r_elbow", "r_wrist", "l_hip",
    "l_knee",  "l_ankle", "r_hip",      "r_knee",  "r_ankle"};
constexpr size_t kJointCount = 17;
// Parts per primitive: body (torso, 2 arms, 2 legs) and head.
constexpr std::array<int, 2> kPartsPerPrimitive = {5, 1};

using Vec3 = std::array<double, 3>;
using Mat4 = std::array<double, 16>;  // column-major

Vec3 Sub(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Vec3 Cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double Dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
double Length(const Vec3& a) { return std::sqrt(Dot(a, a)); }

Mat4 MatMul(const Mat4& a, const Mat4& b) {
  Mat4 r{};
  for (int c = 0; c < 4; ++c)
    for (int row = 0; row < 4; ++row)
      for (int k = 0; k < 4; ++k) r[c * 4 + row] += a[k * 4 + row] * b[c * 4 + k];
  return r;
}

// Local matrix of a TRS node, written independently of the generator's math.
Mat4 NodeMatrix(const tinygltf::Node& node) {
  const std::vector<double> t =
      node.translation.empty() ? std::vector<double>{0, 0, 0} : node.translation;
  const std::vector<double> q =
      node.rotation.empty() ? std::vector<double>{0, 0, 0, 1} : node.rotation;
  const std::vector<double> s = node.scale.empty() ? std::vector<double>{1, 1, 1} : node.scale;
  const double x = q[0], y = q[1], z = q[2], w = q[3];
  const std::array<double, 9> rotation = {
      // column-major 3 by 3
      1 - 2 * (y * y + z * z), 2 * (x * y + z * w),     2 * (x * z - y * w),
      2 * (x * y - z * w),     1 - 2 * (x * x + z * z), 2 * (y * z + x * w),
      2 * (x * z + y * w),     2 * (y * z - x * w),     1 - 2 * (x * x + y * y)};
  Mat4 m{};
  for (int c = 0; c < 3; ++c)
    for (int row = 0; row < 3; ++row) m[c * 4 + row] = rotation[c * 3 + row] * s[c];
  m[12] = t[0];
  m[13] = t[1];
  m[14] = t[2];
  m[15] = 1;
  return m;
}

std::vector<int> Parents(const tinygltf::Model& model) {
  std::vector<int> parents(model.nodes.size(), -1);
  for (size_t node = 0; node < model.nodes.size(); ++node)
    for (int child : model.nodes[node].children) parents[child] = static_cast<int>(node);
  return parents;
}

Mat4 WorldMatrix(const tinygltf::Model& model, const std::vector<int>& parents, int node) {
  const Mat4 local = NodeMatrix(model.nodes[node]);
  return parents[node] < 0 ? local : MatMul(WorldMatrix(model, parents, parents[node]), local);
}

// Every element of an accessor as doubles (count * components values).
std::vector<double> ReadAccessor(const tinygltf::Model& model, int accessor_index) {
  const tinygltf::Accessor& accessor = model.accessors.at(accessor_index);
  const tinygltf::BufferView& view = model.bufferViews.at(accessor.bufferView);
  const std::vector<unsigned char>& bytes = model.buffers.at(view.buffer).data;
  const int components = tinygltf::GetNumComponentsInType(static_cast<uint32_t>(accessor.type));
  const int component_size =
      tinygltf::GetComponentSizeInBytes(static_cast<uint32_t>(accessor.componentType));
  const size_t stride =
      view.byteStride != 0 ? view.byteStride : static_cast<size_t>(components * component_size);
  std::vector<double> values;
  for (size_t element = 0; element < accessor.count; ++element) {
    for (int component = 0; component < components; ++component) {
      const size_t offset = view.byteOffset + accessor.byteOffset + element * stride +
                            static_cast<size_t>(component * component_size);
      EXPECT_LE(offset + static_cast<size_t>(component_size), view.byteOffset + view.byteLength);
      const unsigned char* p = bytes.data() + offset;
      switch (accessor.componentType) {
        case TINYGLTF_COMPONENT_TYPE_FLOAT: {
          float f;
          std::memcpy(&f, p, sizeof(f));
          values.push_back(f);
          break;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
          values.push_back(*p);
          break;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
          uint16_t u;
          std::memcpy(&u, p, sizeof(u));
          values.push_back(u);
          break;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
          uint32_t u;
          std::memcpy(&u, p, sizeof(u));
          values.push_back(u);
          break;
        }
        default:
          ADD_FAILURE() << "unexpected component type " << accessor.componentType;
      }
    }
  }
  return values;
}

int Attribute(const tinygltf::Primitive& primitive, const std::string& name) {
  const auto found = primitive.attributes.find(name);
  return found == primitive.attributes.end() ? -1 : found->second;
}

std::vector<Vec3> Positions(const tinygltf::Model& model, const tinygltf::Primitive& primitive) {
  const std::vector<double> flat = ReadAccessor(model, Attribute(primitive, "POSITION"));
  std::vector<Vec3> positions;
  for (size_t i = 0; i + 2 < flat.size(); i += 3)
    positions.push_back({flat[i], flat[i + 1], flat[i + 2]});
  return positions;
}

std::vector<uint32_t> Indices(const tinygltf::Model& model, const tinygltf::Primitive& primitive) {
  std::vector<uint32_t> indices;
  for (double index : ReadAccessor(model, primitive.indices))
    indices.push_back(static_cast<uint32_t>(index));
  return indices;
}

// Per vertex, the (joint, weight) pairs of every JOINTS_n/WEIGHTS_n set.
std::vector<std::vector<std::pair<int, double>>> Influences(const tinygltf::Model& model,
                                                            const tinygltf::Primitive& primitive) {
  std::vector<std::vector<std::pair<int, double>>> influences;
  for (int set = 0; set < 2; ++set) {
    const int joints_accessor = Attribute(primitive, "JOINTS_" + std::to_string(set));
    const int weights_accessor = Attribute(primitive, "WEIGHTS_" + std::to_string(set));
    EXPECT_EQ(joints_accessor < 0, weights_accessor < 0);
    if (joints_accessor < 0) continue;
    const std::vector<double> joints = ReadAccessor(model, joints_accessor);
    const std::vector<double> weights = ReadAccessor(model, weights_accessor);
    influences.resize(joints.size() / 4);
    for (size_t i = 0; i < joints.size(); ++i) {
      influences[i / 4].push_back({static_cast<int>(joints[i]), weights[i]});
    }
  }
  return influences;
}

size_t CountNonZero(const std::vector<std::pair<int, double>>& influences) {
  return static_cast<size_t>(
      std::count_if(influences.begin(), influences.end(),
                    [](const std::pair<int, double>& i) { return i.second > 0; }));
}

double WeightSum(const std::vector<std::pair<int, double>>& influences) {
  double sum = 0;
  for (const auto& influence : influences) sum += influence.second;
  return sum;
}

int FindNode(const tinygltf::Model& model, const std::string& name) {
  for (size_t i = 0; i < model.nodes.size(); ++i)
    if (model.nodes[i].name == name) return static_cast<int>(i);
  return -1;
}

// Connected components of a triangle list, as a component id per vertex.
std::vector<int> VertexComponents(size_t vertex_count, const std::vector<uint32_t>& indices) {
  std::vector<int> parent(vertex_count);
  std::iota(parent.begin(), parent.end(), 0);
  const auto find = [&parent](int v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  };
  for (size_t i = 0; i < indices.size(); i += 3) {
    parent[find(static_cast<int>(indices[i + 1]))] = find(static_cast<int>(indices[i]));
    parent[find(static_cast<int>(indices[i + 2]))] = find(static_cast<int>(indices[i]));
  }
  std::vector<int> component(vertex_count);
  for (size_t v = 0; v < vertex_count; ++v) component[v] = find(static_cast<int>(v));
  return component;
}

TEST(TestCharacter, HasNamedSkeletonUnderCharacterRoot) {
  const tinygltf::Model model = MakeTestCharacter({});
  ASSERT_EQ(model.skins.size(), 1u);
  const tinygltf::Skin& skin = model.skins[0];
  ASSERT_EQ(skin.joints.size(), kJointCount);
  for (size_t i = 0; i < kJointCount; ++i)
    EXPECT_EQ(model.nodes.at(skin.joints[i]).name, kJointNames[i]);

  const std::vector<int> parents = Parents(model);
  const int root = FindNode(model, "character_root");
  const int hips = FindNode(model, "hips");
  ASSERT_GE(root, 0);
  EXPECT_EQ(skin.skeleton, hips);
  EXPECT_EQ(parents[hips], root);
  EXPECT_EQ(parents[root], -1);
  ASSERT_EQ(model.scenes.size(), 1u);
  EXPECT_EQ(model.defaultScene, 0);
  EXPECT_EQ(model.scenes[0].nodes.front(), root);
  EXPECT_EQ(model.nodes[root].translation, (std::vector<double>{0, 0, 0}));
  EXPECT_EQ(model.nodes[root].rotation, (std::vector<double>{0, 0, 0, 1}));
  for (int joint : skin.joints) {
    int ancestor = joint;
    while (ancestor != hips && ancestor >= 0) ancestor = parents[ancestor];
    EXPECT_EQ(ancestor, hips) << model.nodes[joint].name << " is not under hips";
    const std::vector<double>& scale = model.nodes[joint].scale;
    EXPECT_TRUE(scale.empty() || scale == (std::vector<double>{1, 1, 1}))
        << model.nodes[joint].name;
  }
}

TEST(TestCharacter, SomeRestRotationsAreNotIdentity) {
  const tinygltf::Model model = MakeTestCharacter({});
  int rotated = 0;
  for (int joint : model.skins[0].joints) {
    const std::vector<double>& q = model.nodes[joint].rotation;
    ASSERT_EQ(q.size(), 4u);
    EXPECT_NEAR(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3], 1.0, 1e-12);
    if (std::abs(q[3]) < 1 - 1e-9) ++rotated;
  }
  EXPECT_GE(rotated, 1);
}

TEST(TestCharacter, SkinnedMeshNodeIsUnderTheRootTransformByDefault) {
  for (bool non_root : {true, false}) {
    TestCharacterOptions options;
    options.non_root_skinned_node = non_root;
    const tinygltf::Model model = MakeTestCharacter(options);
    const std::vector<int> parents = Parents(model);
    std::vector<int> skinned;
    for (size_t i = 0; i < model.nodes.size(); ++i)
      if (model.nodes[i].skin >= 0) skinned.push_back(static_cast<int>(i));
    ASSERT_EQ(skinned.size(), 1u);
    EXPECT_EQ(model.nodes[skinned[0]].mesh, 0);
    const std::vector<int>& roots = model.scenes[0].nodes;
    if (non_root) {
      EXPECT_EQ(parents[skinned[0]], FindNode(model, "character_root"));
      EXPECT_EQ(roots.size(), 1u);
    } else {
      EXPECT_EQ(parents[skinned[0]], -1);
      EXPECT_NE(std::find(roots.begin(), roots.end(), skinned[0]), roots.end());
    }
  }
}

TEST(TestCharacter, HasTwoPrimitivesWithMaterialsAndAttributes) {
  const tinygltf::Model model = MakeTestCharacter({});
  ASSERT_EQ(model.meshes.size(), 1u);
  ASSERT_EQ(model.meshes[0].primitives.size(), 2u);
  std::set<int> materials;
  for (const tinygltf::Primitive& primitive : model.meshes[0].primitives) {
    EXPECT_EQ(primitive.mode, TINYGLTF_MODE_TRIANGLES);
    for (const char* name : {"POSITION", "NORMAL", "TEXCOORD_0", "JOINTS_0", "WEIGHTS_0"}) {
      EXPECT_GE(Attribute(primitive, name), 0) << name;
    }
    EXPECT_LT(Attribute(primitive, "JOINTS_1"), 0);
    const int joints_type = model.accessors[Attribute(primitive, "JOINTS_0")].componentType;
    EXPECT_TRUE(joints_type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE ||
                joints_type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT);
    EXPECT_EQ(model.accessors[Attribute(primitive, "WEIGHTS_0")].componentType,
              TINYGLTF_COMPONENT_TYPE_FLOAT);
    ASSERT_GE(primitive.material, 0);
    ASSERT_LT(primitive.material, static_cast<int>(model.materials.size()));
    EXPECT_EQ(model.materials[primitive.material].pbrMetallicRoughness.baseColorFactor.size(), 4u);
    materials.insert(primitive.material);
  }
  EXPECT_EQ(materials.size(), 2u);
}

TEST(TestCharacter, CountsFollowRingSegments) {
  // V = R n + 2P and T = 2 R n for R rings and P parts, so V is affine in n.
  std::vector<size_t> vertices, triangles;
  for (int segments : {12, 24, 36}) {
    TestCharacterOptions options;
    options.ring_segments = segments;
    const tinygltf::Model model = MakeTestCharacter(options);
    size_t v = 0, t = 0;
    for (const tinygltf::Primitive& primitive : model.meshes[0].primitives) {
      v += model.accessors[Attribute(primitive, "POSITION")].count;
      t += model.accessors[primitive.indices].count / 3;
    }
    vertices.push_back(v);
    triangles.push_back(t);
  }
  EXPECT_EQ(vertices[0], 1356u);
  EXPECT_EQ(triangles[0], 2688u);
  EXPECT_EQ(vertices[1] - vertices[0], vertices[2] - vertices[1]);
  EXPECT_EQ(triangles[1], 2 * triangles[0]);
}

TEST(TestCharacter, EveryPartIsAClosedConsistentlyOrientedSurface) {
  for (int segments : {3, 12, 40}) {
    TestCharacterOptions options;
    options.ring_segments = segments;
    const tinygltf::Model model = MakeTestCharacter(options);
    for (size_t p = 0; p < 2; ++p) {
      const tinygltf::Primitive& primitive = model.meshes[0].primitives[p];
      const std::vector<Vec3> positions = Positions(model, primitive);
      const std::vector<uint32_t> indices = Indices(model, primitive);
      ASSERT_EQ(indices.size() % 3, 0u);
      for (uint32_t index : indices) ASSERT_LT(index, positions.size());
      // Euler: a topological sphere has T = 2V - 4.
      EXPECT_EQ(indices.size() / 3, 2 * positions.size() - 4 * kPartsPerPrimitive[p]);
      // Each directed edge once, and its reverse present: closed and consistently wound.
      std::set<std::pair<uint32_t, uint32_t>> edges;
      for (size_t i = 0; i < indices.size(); i += 3) {
        for (int corner = 0; corner < 3; ++corner) {
          const std::pair<uint32_t, uint32_t> edge = {indices[i + corner],
                                                      indices[i + (corner + 1) % 3]};
          EXPECT_TRUE(edges.insert(edge).second) << "edge used twice in primitive " << p;
        }
      }
      for (const auto& edge : edges) {
        EXPECT_TRUE(edges.count({edge.second, edge.first})) << "open edge in primitive " << p;
      }
      // Outward winding: every part encloses a positive signed volume.
      const std::vector<int> component = VertexComponents(positions.size(), indices);
      std::map<int, double> volumes;
      for (size_t i = 0; i < indices.size(); i += 3) {
        const Vec3& a = positions[indices[i]];
        volumes[component[indices[i]]] +=
            Dot(a, Cross(positions[indices[i + 1]], positions[indices[i + 2]])) / 6;
      }
      EXPECT_EQ(volumes.size(), static_cast<size_t>(kPartsPerPrimitive[p]));
      for (const auto& [part, volume_m3] : volumes) EXPECT_GT(volume_m3, 1e-5) << "part " << part;
    }
  }
}

TEST(TestCharacter, TrianglesHavePositiveAreaAndTheTorsoFacesOutward) {
  const tinygltf::Model model = MakeTestCharacter({});
  size_t torso_triangles = 0, torso_outward = 0;
  for (const tinygltf::Primitive& primitive : model.meshes[0].primitives) {
    const std::vector<Vec3> positions = Positions(model, primitive);
    const std::vector<uint32_t> indices = Indices(model, primitive);
    for (size_t i = 0; i < indices.size(); i += 3) {
      const Vec3& a = positions[indices[i]];
      const Vec3& b = positions[indices[i + 1]];
      const Vec3& c = positions[indices[i + 2]];
      const Vec3 normal = Cross(Sub(b, a), Sub(c, a));
      EXPECT_GT(0.5 * Length(normal), 1e-8) << "triangle " << i / 3;
      const Vec3 centroid = {(a[0] + b[0] + c[0]) / 3, (a[1] + b[1] + c[1]) / 3,
                             (a[2] + b[2] + c[2]) / 3};
      // Between 1.0 m and 1.3 m only the torso exists (legs end below, arms start above).
      if (centroid[1] > 1.0 && centroid[1] < 1.3) {
        ++torso_triangles;
        const Vec3 from_axis = {centroid[0], 0, centroid[2]};
        if (Dot(normal, from_axis) > 0) ++torso_outward;
      }
    }
  }
  ASSERT_GT(torso_triangles, 100u);
  EXPECT_GE(torso_outward, torso_triangles * 95 / 100);
}

TEST(TestCharacter, IsAboutOnePointSevenMetresTallFacingZ) {
  const tinygltf::Model model = MakeTestCharacter({});
  double min_y = 1e9, max_y = -1e9, max_x = -1e9, min_x = 1e9;
  for (const tinygltf::Primitive& primitive : model.meshes[0].primitives) {
    const tinygltf::Accessor& position = model.accessors[Attribute(primitive, "POSITION")];
    ASSERT_EQ(position.minValues.size(), 3u);
    ASSERT_EQ(position.maxValues.size(), 3u);
    std::array<double, 3> low = {1e9, 1e9, 1e9}, high = {-1e9, -1e9, -1e9};
    for (const Vec3& p : Positions(model, primitive)) {
      for (int k = 0; k < 3; ++k) {
        low[k] = std::min(low[k], p[k]);
        high[k] = std::max(high[k], p[k]);
      }
    }
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(position.minValues[k], low[k]);
      EXPECT_EQ(position.maxValues[k], high[k]);
    }
    min_y = std::min(min_y, low[1]);
    max_y = std::max(max_y, high[1]);
    min_x = std::min(min_x, low[0]);
    max_x = std::max(max_x, high[0]);
  }
  EXPECT_NEAR(min_y, 0.0, 0.01);
  EXPECT_NEAR(max_y, 1.7, 0.05);
  EXPECT_NEAR(max_x, -min_x, 1e-6);  // symmetric T-pose
}

TEST(TestCharacter, NormalsAreUnitAndCanBeOmitted) {
  const tinygltf::Model model = MakeTestCharacter({});
  for (const tinygltf::Primitive& primitive : model.meshes[0].primitives) {
    const std::vector<double> normals = ReadAccessor(model, Attribute(primitive, "NORMAL"));
    for (size_t i = 0; i < normals.size(); i += 3) {
      EXPECT_NEAR(Length({normals[i], normals[i + 1], normals[i + 2]}), 1.0, 1e-5);
    }
  }
  TestCharacterOptions options;
  options.with_normals = false;
  const tinygltf::Model without_normals = MakeTestCharacter(options);
  for (const tinygltf::Primitive& primitive : without_normals.meshes[0].primitives) {
    EXPECT_LT(Attribute(primitive, "NORMAL"), 0);
    EXPECT_GE(Attribute(primitive, "POSITION"), 0);
  }
}

TEST(TestCharacter, WeightsAreNormalizedOverAtMostThreeChainJoints) {
  const tinygltf::Model model = MakeTestCharacter({});
  size_t max_influences = 0;
  for (const tinygltf::Primitive& primitive : model.meshes[0].primitives) {
    const auto influences = Influences(model, primitive);
    ASSERT_EQ(influences.size(), model.accessors[Attribute(primitive, "POSITION")].count);
    for (const auto& vertex : influences) {
      ASSERT_EQ(vertex.size(), 4u);
      EXPECT_NEAR(WeightSum(vertex), 1.0, 1e-6);
      std::set<int> used;
      for (const auto& [joint, weight] : vertex) {
        EXPECT_GE(weight, 0.0);
        EXPECT_LT(joint, static_cast<int>(kJointCount));
        if (weight > 0) {
          EXPECT_TRUE(used.insert(joint).second) << "joint " << joint << " twice";
        } else {
          EXPECT_EQ(joint, 0) << "an unused slot names a joint";
        }
      }
      max_influences = std::max(max_influences, CountNonZero(vertex));
    }
  }
  EXPECT_EQ(max_influences, 3u);  // the neck's overlapping blend zones
}

TEST(TestCharacter, UnnormalizedWeightsSumToZeroPointEightOnSomeVertices) {
  TestCharacterOptions options;
  options.unnormalized_weights = true;
  const tinygltf::Model model = MakeTestCharacter(options);
  size_t scaled = 0, unit = 0;
  for (const tinygltf::Primitive& primitive : model.meshes[0].primitives) {
    for (const auto& vertex : Influences(model, primitive)) {
      const double sum = WeightSum(vertex);
      if (std::abs(sum - 0.8) < 1e-6)
        ++scaled;
      else if (std::abs(sum - 1.0) < 1e-6)
        ++unit;
      else
        ADD_FAILURE() << "weights sum to " << sum;
    }
  }
  EXPECT_GT(scaled, 100u);
  EXPECT_GT(unit, 100u);
}

TEST(TestCharacter, EightInfluencesSpreadOverTwoSets) {
  TestCharacterOptions options;
  options.eight_influences = true;
  const tinygltf::Model model = MakeTestCharacter(options);
  size_t largest_in_second_set = 0;
  for (const tinygltf::Primitive& primitive : model.meshes[0].primitives) {
    EXPECT_GE(Attribute(primitive, "JOINTS_1"), 0);
    for (const auto& vertex : Influences(model, primitive)) {
      ASSERT_EQ(vertex.size(), 8u);
      EXPECT_NEAR(WeightSum(vertex), 1.0, 1e-6);
      EXPECT_GT(CountNonZero(vertex), 4u);
      std::set<int> joints;
      for (const auto& influence : vertex) joints.insert(influence.first);
      EXPECT_EQ(joints.size(), 8u);
      const auto heaviest =
          std::max_element(vertex.begin(), vertex.end(),
                           [](const auto& a, const auto& b) { return a.second < b.second; });
      if (heaviest - vertex.begin() >= 4) ++largest_in_second_set;
    }
  }
  EXPECT_GT(largest_in_second_set, 100u);
}

TEST(TestCharacter, InverseBindMatricesInvertJointWorldMatrices) {
  for (bool non_root : {true, false}) {
    TestCharacterOptions options;
    options.non_root_skinned_node = non_root;
    const tinygltf::Model model = MakeTestCharacter(options);
    const tinygltf::Skin& skin = model.skins[0];
    const tinygltf::Accessor& accessor = model.accessors.at(skin.inverseBindMatrices);
    EXPECT_EQ(accessor.type, TINYGLTF_TYPE_MAT4);
    ASSERT_EQ(accessor.count, skin.joints.size());
    const std::vector<double> ibm = ReadAccessor(model, skin.inverseBindMatrices);
    const std::vector<int> parents = Parents(model);
    for (size_t j = 0; j < skin.joints.size(); ++j) {
      Mat4 inverse_bind{};
      std::copy(ibm.begin() + 16 * j, ibm.begin() + 16 * (j + 1), inverse_bind.begin());
      const Mat4 product = MatMul(WorldMatrix(model, parents, skin.joints[j]), inverse_bind);
      for (int k = 0; k < 16; ++k) {
        EXPECT_NEAR(product[k], (k % 5 == 0) ? 1.0 : 0.0, 1e-5)
            << kJointNames[j] << " element " << k;
      }
    }
  }
}

TEST(TestCharacter, AnimationsUseEveryInterpolation) {
  const tinygltf::Model model = MakeTestCharacter({});
  ASSERT_EQ(model.animations.size(), 2u);
  std::map<std::string, double> durations_s;
  std::set<std::string> interpolations, walk_targets;
  for (const tinygltf::Animation& animation : model.animations) {
    for (const tinygltf::AnimationChannel& channel : animation.channels) {
      const tinygltf::AnimationSampler& sampler = animation.samplers.at(channel.sampler);
      ASSERT_GE(channel.target_node, 0);
      interpolations.insert(animation.name + ":" + sampler.interpolation + ":" +
                            channel.target_path);
      if (animation.name == "walk") walk_targets.insert(model.nodes[channel.target_node].name);
      const std::vector<double> times = ReadAccessor(model, sampler.input);
      const tinygltf::Accessor& input = model.accessors[sampler.input];
      ASSERT_EQ(input.minValues.size(), 1u);
      EXPECT_EQ(input.minValues[0], times.front());
      EXPECT_EQ(input.maxValues[0], times.back());
      for (size_t i = 1; i < times.size(); ++i) EXPECT_LT(times[i - 1], times[i]);
      durations_s[animation.name] = std::max(durations_s[animation.name], times.back());
      const std::vector<double> values = ReadAccessor(model, sampler.output);
      const size_t width = channel.target_path == "rotation" ? 4 : 3;
      const size_t per_key = sampler.interpolation == "CUBICSPLINE" ? 3 : 1;
      ASSERT_EQ(values.size(), times.size() * width * per_key);
      if (width == 4) {
        for (size_t key = 0; key < times.size(); ++key) {
          const size_t at =
              (key * per_key + (per_key == 3 ? 1 : 0)) * 4;  // the value, not tangents
          const double norm =
              std::sqrt(values[at] * values[at] + values[at + 1] * values[at + 1] +
                        values[at + 2] * values[at + 2] + values[at + 3] * values[at + 3]);
          EXPECT_NEAR(norm, 1.0, 1e-6);
        }
      }
    }
  }
  EXPECT_NEAR(durations_s["walk"], 1.0, 1e-6);
  EXPECT_NEAR(durations_s["wave"], 2.0, 1e-6);
  for (const char* expected :
       {"walk:LINEAR:rotation", "walk:LINEAR:translation", "wave:STEP:rotation",
        "wave:CUBICSPLINE:rotation", "wave:LINEAR:scale"}) {
    EXPECT_TRUE(interpolations.count(expected)) << expected;
  }
  for (const char* joint :
       {"hips", "l_hip", "r_hip", "l_knee", "r_knee", "l_shoulder", "r_shoulder"}) {
    EXPECT_TRUE(walk_targets.count(joint)) << joint;
  }
}

TEST(TestCharacter, IsDeterministic) {
  TestCharacterOptions options;
  options.eight_influences = true;
  EXPECT_TRUE(MakeTestCharacter(options) == MakeTestCharacter(options));
  const std::string first = rigcook::testing::ScratchPath("first.gltf");
  const std::string second = rigcook::testing::ScratchPath("second.gltf");
  std::string error;
  ASSERT_TRUE(WriteTestCharacter({}, first, &error)) << error;
  ASSERT_TRUE(WriteTestCharacter({}, second, &error)) << error;
  EXPECT_EQ(rigcook::testing::ReadFileBytes(first), rigcook::testing::ReadFileBytes(second));
}

TEST(TestCharacter, WrittenFileIsOneGltfThatLoadsBack) {
  const std::string path = rigcook::testing::OutputPath("test_character.gltf");
  std::string error;
  ASSERT_TRUE(WriteTestCharacter({}, path, &error)) << error;
  EXPECT_EQ(rigcook::testing::ReadFileBytes(path).find(".bin\""), std::string::npos);

  tinygltf::TinyGLTF loader;
  tinygltf::Model loaded;
  std::string warning;
  ASSERT_TRUE(loader.LoadASCIIFromFile(&loaded, &error, &warning, path)) << error;
  EXPECT_TRUE(error.empty()) << error;
  EXPECT_TRUE(warning.empty()) << warning;
  const tinygltf::Model expected = MakeTestCharacter({});
  ASSERT_EQ(loaded.buffers.size(), 1u);
  EXPECT_EQ(loaded.buffers[0].data, expected.buffers[0].data);
  EXPECT_EQ(loaded.nodes.size(), expected.nodes.size());
  EXPECT_EQ(loaded.accessors.size(), expected.accessors.size());
  EXPECT_EQ(loaded.animations.size(), 2u);
  EXPECT_EQ(loaded.skins.at(0).joints, expected.skins[0].joints);
  EXPECT_EQ(loaded.meshes.at(0).primitives.size(), 2u);
}

TEST(TestCharacter, WriteReportsBadArguments) {
  std::string error;
  TestCharacterOptions options;
  options.ring_segments = 2;
  EXPECT_FALSE(WriteTestCharacter(options, rigcook::testing::ScratchPath("bad.gltf"), &error));
  EXPECT_NE(error.find("ring_segments"), std::string::npos) << error;
  error.clear();
  EXPECT_FALSE(WriteTestCharacter({}, rigcook::testing::ScratchPath("character.glb"), &error));
  EXPECT_NE(error.find(".gltf"), std::string::npos) << error;
  error.clear();
  const std::string unwritable =
      rigcook::testing::ScratchPath("x") + "/no/such/folder/character.gltf";
  EXPECT_FALSE(WriteTestCharacter({}, unwritable, &error));
  EXPECT_NE(error.find(unwritable), std::string::npos) << error;
}

TEST(StaticBodyObj, IsAClosedMeshWithValidFaces) {
  std::istringstream lines(MakeStaticBodyObj(12));
  size_t positions = 0, texcoords = 0, normals = 0, faces = 0, objects = 0;
  std::vector<std::array<size_t, 3>> triangles;
  std::string line;
  while (std::getline(lines, line)) {
    std::istringstream fields(line);
    std::string keyword;
    fields >> keyword;
    if (keyword == "v")
      ++positions;
    else if (keyword == "vt")
      ++texcoords;
    else if (keyword == "vn")
      ++normals;
    else if (keyword == "o")
      ++objects;
    else if (keyword == "f") {
      ++faces;
      std::array<size_t, 3> triangle{};
      for (size_t& corner : triangle) {
        std::string reference;
        fields >> reference;
        corner = std::stoul(reference.substr(0, reference.find('/')));
      }
      triangles.push_back(triangle);
    }
  }
  EXPECT_EQ(objects, 2u);
  EXPECT_EQ(positions, 1356u);
  EXPECT_EQ(texcoords, positions);
  EXPECT_EQ(normals, positions);
  EXPECT_EQ(faces, 2688u);
  for (const auto& triangle : triangles) {
    for (size_t corner : triangle) {
      EXPECT_GE(corner, 1u);
      EXPECT_LE(corner, positions);
    }
    EXPECT_NE(triangle[0], triangle[1]);
    EXPECT_NE(triangle[1], triangle[2]);
    EXPECT_NE(triangle[0], triangle[2]);
  }
  EXPECT_EQ(MakeStaticBodyObj(12), MakeStaticBodyObj(12));
}

}  // namespace
