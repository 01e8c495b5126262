// rigcook/scene.h: the engine-neutral scene model that readers fill, processors
// transform and writers serialize.
//
// The model mirrors what a skinned, animated character needs and nothing more:
// a node hierarchy (joints are nodes), meshes of triangle primitives with up to
// four skin influences per vertex, skins, animation channels, and materials,
// textures, samplers and images that are carried through untouched. It is plain
// data: every field may be edited, and Validate() says whether the result is
// consistent. Indices are 0-based into the owning Scene's arrays; -1 means none.
//
// Conventions (those of glTF 2.0): metres, right-handed, Y up after the node
// transforms; matrices are column-major; quaternions are x, y, z, w.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "rigcook/status.h"

namespace rigcook {

using Float2 = std::array<float, 2>;
using Float3 = std::array<float, 3>;
using Float4 = std::array<float, 4>;
using Matrix4 = std::array<float, 16>;  // column-major
using Joints4 = std::array<uint16_t, 4>;

inline constexpr Matrix4 kIdentityMatrix = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
inline constexpr int kMaxInfluences = 4;

// A triangle list. Per-vertex arrays are either empty or vertex_count() long.
struct Primitive {
  std::vector<Float3> positions;   // V; bind-pose positions for a skinned mesh
  std::vector<Float3> normals;     // V or empty; unit length
  std::vector<Float2> texcoords;   // V or empty; TEXCOORD_0
  std::vector<Joints4> joints;     // V or empty; indices into the skin's joint list
  std::vector<Float4> weights;     // V when joints is not empty; each row sums to 1
  std::vector<uint32_t> indices;   // 3T; counter-clockwise front faces
  int32_t material = -1;           // into Scene::materials

  size_t vertex_count() const { return positions.size(); }
  size_t triangle_count() const { return indices.size() / 3; }
  bool skinned() const { return !joints.empty(); }
};

struct Mesh {
  std::string name;
  std::vector<Primitive> primitives;
};

// A node's local transform is either TRS or, for nodes that came with one and are
// not animated, a matrix (kept as is so the world frame is reproduced exactly).
struct Node {
  std::string name;
  int32_t parent = -1;  // into Scene::nodes; the hierarchy is a forest
  Float3 translation = {0, 0, 0};
  Float4 rotation = {0, 0, 0, 1};  // unit quaternion x, y, z, w
  Float3 scale = {1, 1, 1};
  std::optional<Matrix4> matrix;   // when set, overrides translation/rotation/scale
  int32_t mesh = -1;               // into Scene::meshes
  int32_t skin = -1;               // into Scene::skins; requires mesh
};

// Joints are nodes. inverse_bind_matrices[i] takes the bind-pose mesh space to
// the space of joints[i].
struct Skin {
  std::string name;
  std::vector<int32_t> joints;                 // J node indices
  std::vector<Matrix4> inverse_bind_matrices;  // J
  int32_t skeleton = -1;                       // optional common root node
};

enum class AnimationPath : uint8_t { kTranslation, kRotation, kScale };
enum class Interpolation : uint8_t { kLinear, kStep, kCubicSpline };

int ComponentCount(AnimationPath path);  // 3, 4, 3
const char* AnimationPathName(AnimationPath path);
const char* InterpolationName(Interpolation interpolation);

// One animated property of one node. values holds key_count() * components
// floats; CUBICSPLINE stores (in-tangent, value, out-tangent) per key, i.e. three
// times as many.
struct Channel {
  int32_t node = -1;
  AnimationPath path = AnimationPath::kTranslation;
  Interpolation interpolation = Interpolation::kLinear;
  std::vector<float> times;   // seconds, strictly increasing
  std::vector<float> values;

  size_t key_count() const { return times.size(); }
  size_t values_per_key() const {
    return static_cast<size_t>(ComponentCount(path)) *
           (interpolation == Interpolation::kCubicSpline ? 3 : 1);
  }
};

struct Animation {
  std::string name;
  std::vector<Channel> channels;

  float duration_s() const;  // the largest key time, 0 for no keys
};

// Passed through untouched: the glTF JSON object text, whose texture indices refer
// to Scene::textures, and texture's "sampler"/"source" to samplers and images.
struct Material {
  std::string name;
  std::string json;
};
struct Texture {
  std::string json;
};
struct Sampler {
  std::string json;
};
struct Image {
  std::string name;
  std::string mime_type;       // image/png, image/jpeg, ...
  std::vector<uint8_t> bytes;  // encoded, as stored in the source
};

// Where a scene came from; filled by readers, informational only.
struct SourceInfo {
  std::string path;
  std::string format;           // "glTF", "GLB", "OBJ", ...
  uint64_t file_bytes = 0;
  bool draco_compressed = false;  // any primitive was Draco-compressed
};

struct Scene {
  std::vector<Node> nodes;
  std::vector<int32_t> roots;  // the scene's root nodes, in order; parent == -1
  std::vector<Mesh> meshes;
  std::vector<Skin> skins;
  std::vector<Animation> animations;
  std::vector<Material> materials;
  std::vector<Texture> textures;
  std::vector<Sampler> samplers;
  std::vector<Image> images;
  SourceInfo source;

  // Checks every index, size and value rule stated in this header (finite
  // numbers, weights normalized within 1e-3, at most 4 influences, acyclic
  // hierarchy, strictly increasing key times...). The message names the object.
  Status Validate() const;
};

// Local transform of a node as a column-major matrix.
Matrix4 LocalMatrix(const Node& node);
// World matrices of every node (N), parents before children in any order.
std::vector<Matrix4> ComputeWorldMatrices(const Scene& scene);
Matrix4 Multiply(const Matrix4& a, const Matrix4& b);
Float3 TransformPoint(const Matrix4& m, const Float3& p);

// Summary counts, as `rigcook inspect` prints them.
struct SceneStatistics {
  size_t meshes = 0, primitives = 0, vertices = 0, triangles = 0, joints = 0;
};
SceneStatistics ComputeStatistics(const Scene& scene);

}  // namespace rigcook
