// Builds a runtime Character from a cooked GLB: the GLB container, the JSON
// (nlohmann, header only, exceptions caught here and turned into statuses),
// accessors read with every offset checked, and the Draco-compressed
// primitives decoded with Draco's decoder (uncompressed ones, as
// `--compression none` writes them, read from their accessors).
#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <memory>

#include <draco/compression/decode.h>
#include <draco/mesh/mesh.h>
#include <nlohmann/json.hpp>

#include "rigcook/runtime/character.h"

namespace rigcook::runtime {

using Json = nlohmann::json;

int Skeleton::Find(const std::string& name) const {
  for (size_t j = 0; j < names_.size(); ++j) {
    if (names_[j] == name) return static_cast<int>(j);
  }
  return -1;
}

const char* ToString(LoadStatus status) {
  switch (status) {
    case LoadStatus::kOk: return "ok";
    case LoadStatus::kNotGlb: return "not a GLB file";
    case LoadStatus::kTruncated: return "truncated";
    case LoadStatus::kBadJson: return "bad JSON";
    case LoadStatus::kOutsideContract: return "outside rigcook's output contract";
    case LoadStatus::kBadData: return "inconsistent data";
    case LoadStatus::kTooLarge: return "too large";
  }
  return "unknown";
}

namespace {

constexpr uint32_t kGlbMagic = 0x46546C67;  // "glTF"
constexpr uint32_t kJsonChunk = 0x4E4F534A;  // "JSON"
constexpr uint32_t kBinChunk = 0x004E4942;   // "BIN\0"
constexpr int kFloat = 5126;
constexpr int kByte = 5120;
constexpr int kShort = 5122;
constexpr int kUnsignedByte = 5121;
constexpr int kUnsignedShort = 5123;
constexpr int kUnsignedInt = 5125;
constexpr size_t kMaxJoints = 256;           // joints are stored in 8 bits
constexpr size_t kMaxElements = size_t{1} << 26;
constexpr int kMaxNodeDepth = 1024;

LoadResult Fail(LoadStatus status, std::string message) { return {status, std::move(message)}; }

uint32_t ReadU32(const uint8_t* p) {
  uint32_t v;
  std::memcpy(&v, p, 4);
  return v;
}

struct Glb {
  const uint8_t* json = nullptr;
  size_t json_size = 0;
  const uint8_t* bin = nullptr;
  size_t bin_size = 0;
};

LoadResult ParseGlb(Span<const uint8_t> bytes, Glb* glb) {
  if (bytes.size() < 12 || ReadU32(bytes.data()) != kGlbMagic) return Fail(LoadStatus::kNotGlb, "GLB header: bad magic");
  if (ReadU32(bytes.data() + 4) != 2) return Fail(LoadStatus::kNotGlb, "GLB header: version is not 2");
  const size_t length = ReadU32(bytes.data() + 8);
  if (length > bytes.size()) {
    return Fail(LoadStatus::kTruncated, "GLB header: declares " + std::to_string(length) + " bytes, the file has " +
                                            std::to_string(bytes.size()));
  }
  if (length < 20) return Fail(LoadStatus::kTruncated, "GLB: no JSON chunk");
  const size_t json_size = ReadU32(bytes.data() + 12);
  if (ReadU32(bytes.data() + 16) != kJsonChunk) return Fail(LoadStatus::kNotGlb, "GLB: the first chunk is not JSON");
  if (json_size > length - 20) return Fail(LoadStatus::kTruncated, "GLB: the JSON chunk runs past the end");
  glb->json = bytes.data() + 20;
  glb->json_size = json_size;
  size_t offset = 20 + json_size;
  offset = (offset + 3) & ~size_t{3};
  if (offset + 8 <= length) {
    const size_t bin_size = ReadU32(bytes.data() + offset);
    if (ReadU32(bytes.data() + offset + 4) == kBinChunk) {
      if (bin_size > length - offset - 8) return Fail(LoadStatus::kTruncated, "GLB: the BIN chunk runs past the end");
      glb->bin = bytes.data() + offset + 8;
      glb->bin_size = bin_size;
    }
  }
  return {};
}

// Where an accessor's elements lie in the BIN chunk, all bounds checked.
struct AccessorView {
  const uint8_t* data = nullptr;
  size_t count = 0;
  size_t stride = 0;
  int component_type = 0;
  int components = 0;
};

int ComponentsOf(const std::string& type) {
  static const std::map<std::string, int> counts = {{"SCALAR", 1}, {"VEC2", 2}, {"VEC3", 3}, {"VEC4", 4},
                                                    {"MAT2", 4},   {"MAT3", 9}, {"MAT4", 16}};
  const auto found = counts.find(type);
  return found == counts.end() ? 0 : found->second;
}

size_t ComponentBytes(int component_type) {
  switch (component_type) {
    case 5120: case 5121: return 1;
    case 5122: case 5123: return 2;
    case 5125: case 5126: return 4;
    default: return 0;
  }
}

// Bytes of a buffer view, which must lie in the GLB's own BIN chunk.
LoadResult ViewBytes(const Json& gltf, const Glb& glb, size_t index, const std::string& object, const uint8_t** data,
                     size_t* size, size_t* stride) {
  const Json& views = gltf.at("bufferViews");
  if (index >= views.size()) return Fail(LoadStatus::kBadData, object + ": bufferView " + std::to_string(index) + " does not exist");
  const Json& view = views[index];
  const size_t buffer = view.at("buffer").get<size_t>();
  const Json& buffers = gltf.at("buffers");
  if (buffer >= buffers.size()) return Fail(LoadStatus::kBadData, object + ": buffer " + std::to_string(buffer) + " does not exist");
  if (buffer != 0 || buffers[buffer].contains("uri")) {
    return Fail(LoadStatus::kOutsideContract, object + ": data outside the GLB's BIN chunk (cooked files are self-contained)");
  }
  const size_t offset = view.value("byteOffset", size_t{0});
  const size_t length = view.at("byteLength").get<size_t>();
  if (offset > glb.bin_size || length > glb.bin_size - offset) {
    return Fail(LoadStatus::kTruncated, object + ": bufferView " + std::to_string(index) + " runs past the BIN chunk");
  }
  *data = glb.bin + offset;
  *size = length;
  if (stride) *stride = view.value("byteStride", size_t{0});
  return {};
}

LoadResult ViewAccessor(const Json& gltf, const Glb& glb, size_t index, const std::string& object, AccessorView* out) {
  const Json& accessors = gltf.at("accessors");
  if (index >= accessors.size()) return Fail(LoadStatus::kBadData, object + ": accessor " + std::to_string(index) + " does not exist");
  const Json& accessor = accessors[index];
  const std::string name = object + ": accessor " + std::to_string(index);
  if (accessor.contains("sparse")) return Fail(LoadStatus::kOutsideContract, name + " is sparse");
  if (!accessor.contains("bufferView")) return Fail(LoadStatus::kBadData, name + " has no bufferView");
  out->component_type = accessor.at("componentType").get<int>();
  out->components = ComponentsOf(accessor.at("type").get<std::string>());
  out->count = accessor.at("count").get<size_t>();
  const size_t element = ComponentBytes(out->component_type) * static_cast<size_t>(out->components);
  if (element == 0) return Fail(LoadStatus::kBadData, name + " has an unknown type or component type");
  if (out->count == 0 || out->count > kMaxElements) {
    return Fail(LoadStatus::kTooLarge, name + " has " + std::to_string(out->count) + " elements");
  }
  const uint8_t* data = nullptr;
  size_t size = 0, stride = 0;
  LoadResult viewed = ViewBytes(gltf, glb, accessor.at("bufferView").get<size_t>(), name, &data, &size, &stride);
  if (!viewed.ok()) return viewed;
  if (stride == 0) stride = element;
  if (stride < element) return Fail(LoadStatus::kBadData, name + ": byteStride is smaller than an element");
  const size_t offset = accessor.value("byteOffset", size_t{0});
  // offset + (count - 1) * stride + element <= size, without overflow.
  const size_t available = offset <= size ? size - offset : 0;
  if (offset > size || available < element || (out->count - 1) > (available - element) / stride) {
    return Fail(LoadStatus::kTruncated, name + " runs past its bufferView");
  }
  out->data = data + offset;
  out->stride = stride;
  return {};
}

// The viewed elements as floats, checked finite: floats as they are, integers
// as their values or, when normalized, scaled to 0..1 (unsigned) or -1..1
// (signed). name is the accessor's, for messages.
LoadResult ConvertElements(const AccessorView& view, bool normalized, const std::string& name,
                           std::vector<float>* values) {
  const size_t n = static_cast<size_t>(view.components);
  values->resize(view.count * n);
  if (view.component_type == kFloat) {  // the common case, an element at a time
    for (size_t i = 0; i < view.count; ++i) std::memcpy(values->data() + i * n, view.data + i * view.stride, 4 * n);
    for (float v : *values) {
      if (!std::isfinite(v)) return Fail(LoadStatus::kBadData, name + " holds a non-finite value");
    }
    return {};
  }
  for (size_t i = 0; i < view.count; ++i) {
    const uint8_t* element = view.data + i * view.stride;
    float* out = values->data() + i * n;
    for (size_t c = 0; c < n; ++c) {
      switch (view.component_type) {
        case kByte: {
          const float v = static_cast<int8_t>(element[c]);
          out[c] = normalized ? std::max(v / 127.0f, -1.0f) : v;
          break;
        }
        case kUnsignedByte: out[c] = normalized ? element[c] / 255.0f : element[c]; break;
        case kShort: {
          int16_t v;
          std::memcpy(&v, element + 2 * c, 2);
          out[c] = normalized ? std::max(static_cast<float>(v) / 32767.0f, -1.0f) : v;
          break;
        }
        case kUnsignedShort: {
          uint16_t v;
          std::memcpy(&v, element + 2 * c, 2);
          out[c] = normalized ? v / 65535.0f : v;
          break;
        }
        default: {
          uint32_t v;
          std::memcpy(&v, element + 4 * c, 4);
          out[c] = static_cast<float>(v);
          if (static_cast<uint32_t>(out[c]) != v) return Fail(LoadStatus::kTooLarge, name + " holds an index above 2^24");
        }
      }
      if (!std::isfinite(out[c])) return Fail(LoadStatus::kBadData, name + " holds a non-finite value");
    }
  }
  return {};
}

// The accessor's floats, `components` per element, checked finite; with
// allow_normalized also normalized signed bytes or shorts (as glTF allows for
// rotation outputs), as floats.
LoadResult ReadFloats(const Json& gltf, const Glb& glb, size_t index, int components, const std::string& object,
                      std::vector<float>* values, bool allow_normalized = false) {
  AccessorView view;
  LoadResult result = ViewAccessor(gltf, glb, index, object, &view);
  if (!result.ok()) return result;
  const bool normalized = allow_normalized && (view.component_type == kShort || view.component_type == kByte) &&
                          gltf.at("accessors")[index].value("normalized", false);
  if ((view.component_type != kFloat && !normalized) || view.components != components) {
    return Fail(LoadStatus::kOutsideContract, object + ": accessor " + std::to_string(index) + " is not " +
                                                  std::to_string(components) +
                                                  (allow_normalized ? " floats or normalized signed integers per element"
                                                                    : " floats per element"));
  }
  return ConvertElements(view, normalized, object + ": accessor " + std::to_string(index), values);
}

// A vertex attribute or index accessor's values as floats, `components` per
// element: floats, unsigned integers (as their values, or with `normalized`
// scaled to 0..1), exactly the types in `allowed`.
LoadResult ReadElements(const Json& gltf, const Glb& glb, size_t index, int components, std::initializer_list<int> allowed,
                        const std::string& object, std::vector<float>* values) {
  AccessorView view;
  LoadResult result = ViewAccessor(gltf, glb, index, object, &view);
  if (!result.ok()) return result;
  const std::string name = object + ": accessor " + std::to_string(index);
  if (view.components != components || std::find(allowed.begin(), allowed.end(), view.component_type) == allowed.end()) {
    return Fail(LoadStatus::kOutsideContract, name + " has a type or component type outside the contract");
  }
  return ConvertElements(view, gltf.at("accessors")[index].value("normalized", false), name, values);
}

// A node's local transform; a matrix is decomposed (no shear expected).
Transform LocalTransform(const Json& node) {
  Transform t;
  if (node.contains("matrix")) {
    const std::vector<float> m = node.at("matrix").get<std::vector<float>>();
    if (m.size() != 16) return t;
    t.translation = {m[12], m[13], m[14]};
    const float sx = std::sqrt(m[0] * m[0] + m[1] * m[1] + m[2] * m[2]);
    const float sy = std::sqrt(m[4] * m[4] + m[5] * m[5] + m[6] * m[6]);
    const float sz = std::sqrt(m[8] * m[8] + m[9] * m[9] + m[10] * m[10]);
    t.scale = {sx, sy, sz};
    if (sx > 0 && sy > 0 && sz > 0) {
      const float r[9] = {m[0] / sx, m[1] / sx, m[2] / sx, m[4] / sy, m[5] / sy, m[6] / sy, m[8] / sz, m[9] / sz, m[10] / sz};
      // Column-major rotation to quaternion (Shepperd).
      const float trace = r[0] + r[4] + r[8];
      Quaternion q;
      if (trace > 0) {
        const float s = std::sqrt(trace + 1.0f) * 2;
        q = {(r[5] - r[7]) / s, (r[6] - r[2]) / s, (r[1] - r[3]) / s, 0.25f * s};
      } else if (r[0] > r[4] && r[0] > r[8]) {
        const float s = std::sqrt(1.0f + r[0] - r[4] - r[8]) * 2;
        q = {0.25f * s, (r[3] + r[1]) / s, (r[6] + r[2]) / s, (r[5] - r[7]) / s};
      } else if (r[4] > r[8]) {
        const float s = std::sqrt(1.0f + r[4] - r[0] - r[8]) * 2;
        q = {(r[3] + r[1]) / s, 0.25f * s, (r[7] + r[5]) / s, (r[6] - r[2]) / s};
      } else {
        const float s = std::sqrt(1.0f + r[8] - r[0] - r[4]) * 2;
        q = {(r[6] + r[2]) / s, (r[7] + r[5]) / s, 0.25f * s, (r[1] - r[3]) / s};
      }
      t.rotation = Normalized(q);
    }
    return t;
  }
  if (node.contains("translation")) {
    const std::vector<float> v = node.at("translation").get<std::vector<float>>();
    if (v.size() == 3) t.translation = {v[0], v[1], v[2]};
  }
  if (node.contains("rotation")) {
    const std::vector<float> v = node.at("rotation").get<std::vector<float>>();
    if (v.size() == 4) t.rotation = Normalized({v[0], v[1], v[2], v[3]});
  }
  if (node.contains("scale")) {
    const std::vector<float> v = node.at("scale").get<std::vector<float>>();
    if (v.size() == 3) t.scale = {v[0], v[1], v[2]};
  }
  return t;
}

bool Finite(const Transform& t) {
  const float values[10] = {t.translation.x, t.translation.y, t.translation.z, t.rotation.x, t.rotation.y,
                            t.rotation.z,    t.rotation.w,    t.scale.x,       t.scale.y,    t.scale.z};
  return std::all_of(std::begin(values), std::end(values), [](float v) { return std::isfinite(v); });
}

// Weights as fractions of 65535 summing to exactly 65535 (largest remainders).
void QuantizeWeights(const float* weights, uint16_t* out) {
  double total = 0;
  for (int k = 0; k < 4; ++k) total += std::max(0.0f, weights[k]);
  uint32_t q[4];
  double remainder[4];
  uint32_t sum = 0;
  for (int k = 0; k < 4; ++k) {
    const double scaled = std::max(0.0f, weights[k]) / total * 65535.0;
    q[k] = static_cast<uint32_t>(std::floor(scaled));
    remainder[k] = scaled - q[k];
    sum += q[k];
  }
  while (sum < 65535) {
    int best = 0;
    for (int k = 1; k < 4; ++k) {
      if (remainder[k] > remainder[best]) best = k;
    }
    ++q[best];
    remainder[best] = -1;
    ++sum;
  }
  for (int k = 0; k < 4; ++k) out[k] = static_cast<uint16_t>(q[k]);
}

}  // namespace

class CharacterLoader {
 public:
  CharacterLoader(const Json& gltf, const Glb& glb) : gltf_(gltf), glb_(glb) {}

  LoadResult Run(Character* character) {
    LoadResult result = BuildSkeleton(&character->skeleton, &character->mesh);
    if (result.ok()) result = BuildMesh(&character->mesh);
    if (result.ok()) result = BuildAnimations(character->skeleton, &character->animations);
    return result;
  }

 private:
  LoadResult BuildSkeleton(Skeleton* skeleton, SkinnedMesh* mesh) {
    if (!gltf_.contains("skins") || gltf_.at("skins").size() != 1) {
      return Fail(LoadStatus::kOutsideContract, "skins: a cooked file has exactly one skin");
    }
    const Json& nodes = gltf_.at("nodes");
    const Json& skin = gltf_.at("skins")[0];
    const std::vector<size_t> joints = skin.at("joints").get<std::vector<size_t>>();
    if (joints.empty() || joints.size() > kMaxJoints) {
      return Fail(joints.empty() ? LoadStatus::kOutsideContract : LoadStatus::kTooLarge,
                  "skin 0: " + std::to_string(joints.size()) + " joints (the runtime plays 1 to 256)");
    }
    // Node parents, refusing a node with two parents.
    parent_node_.assign(nodes.size(), -1);
    for (size_t n = 0; n < nodes.size(); ++n) {
      if (!nodes[n].contains("children")) continue;
      for (size_t child : nodes[n].at("children").get<std::vector<size_t>>()) {
        if (child >= nodes.size() || parent_node_[child] >= 0 || child == n) {
          return Fail(LoadStatus::kBadData, "node " + std::to_string(n) + ": a child is missing or has two parents");
        }
        parent_node_[child] = static_cast<int>(n);
      }
    }
    skin_index_of_node_.assign(nodes.size(), -1);
    for (size_t j = 0; j < joints.size(); ++j) {
      if (joints[j] >= nodes.size() || skin_index_of_node_[joints[j]] >= 0) {
        return Fail(LoadStatus::kBadData, "skin 0: joint " + std::to_string(j) + " names a missing or repeated node");
      }
      skin_index_of_node_[joints[j]] = static_cast<int>(j);
    }
    // Each joint's parent joint: its node parent, which must be a joint or
    // have no joint above it.
    std::vector<int> parent_joint(joints.size(), -1);
    for (size_t j = 0; j < joints.size(); ++j) {
      const int parent = parent_node_[joints[j]];
      if (parent >= 0 && skin_index_of_node_[parent] >= 0) {
        parent_joint[j] = skin_index_of_node_[parent];
        continue;
      }
      int depth = 0;
      for (int above = parent; above >= 0; above = parent_node_[above]) {
        if (++depth > kMaxNodeDepth) return Fail(LoadStatus::kBadData, "nodes: the hierarchy has a cycle");
        if (skin_index_of_node_[above] >= 0) {
          return Fail(LoadStatus::kOutsideContract, "skin 0: joint " + std::to_string(j) +
                                                        " hangs from a joint through a node that is not a joint");
        }
      }
    }
    // Depth-first order, children in skin order.
    std::vector<std::vector<int>> children(joints.size());
    std::vector<int> roots;
    for (size_t j = 0; j < joints.size(); ++j) {
      (parent_joint[j] >= 0 ? children[static_cast<size_t>(parent_joint[j])] : roots).push_back(static_cast<int>(j));
    }
    std::vector<int> order;
    std::vector<int> stack(roots.rbegin(), roots.rend());
    while (!stack.empty()) {
      const int j = stack.back();
      stack.pop_back();
      order.push_back(j);
      for (auto it = children[static_cast<size_t>(j)].rbegin(); it != children[static_cast<size_t>(j)].rend(); ++it) stack.push_back(*it);
    }
    if (order.size() != joints.size()) return Fail(LoadStatus::kBadData, "skin 0: the joints form a cycle");
    skeleton_of_skin_.assign(joints.size(), 0);
    for (size_t s = 0; s < order.size(); ++s) skeleton_of_skin_[static_cast<size_t>(order[s])] = static_cast<int>(s);
    skeleton_of_node_.assign(nodes.size(), -1);

    std::vector<float> inverse_binds;
    if (skin.contains("inverseBindMatrices")) {
      LoadResult read = ReadFloats(gltf_, glb_, skin.at("inverseBindMatrices").get<size_t>(), 16, "skin 0", &inverse_binds);
      if (!read.ok()) return read;
      if (inverse_binds.size() != 16 * joints.size()) {
        return Fail(LoadStatus::kBadData, "skin 0: inverseBindMatrices has a count other than the joints'");
      }
    }
    const size_t count = joints.size();
    skeleton->parents_.resize(count);
    skeleton->names_.resize(count);
    skeleton->rest_pose_.resize(count);
    skeleton->root_parents_.assign(count, Float4x4{});
    mesh->inverse_bind_matrices_.assign(count, Float4x4{});
    for (size_t s = 0; s < count; ++s) {
      const size_t j = static_cast<size_t>(order[s]);
      const Json& node = nodes[joints[j]];
      skeleton_of_node_[joints[j]] = static_cast<int>(s);
      skeleton->parents_[s] = static_cast<int16_t>(parent_joint[j] >= 0 ? skeleton_of_skin_[static_cast<size_t>(parent_joint[j])] : -1);
      skeleton->names_[s] = node.value("name", std::string());
      skeleton->rest_pose_[s] = LocalTransform(node);
      if (!Finite(skeleton->rest_pose_[s])) return Fail(LoadStatus::kBadData, "node " + std::to_string(joints[j]) + ": a non-finite transform");
      if (parent_joint[j] < 0) {
        Float4x4 world;
        for (int above = parent_node_[joints[j]]; above >= 0; above = parent_node_[above]) {
          world = MultiplyAffine(ToMatrix(LocalTransform(nodes[static_cast<size_t>(above)])), world);
        }
        skeleton->root_parents_[s] = world;
      }
      if (!inverse_binds.empty()) std::memcpy(mesh->inverse_bind_matrices_[s].m, &inverse_binds[16 * j], 16 * sizeof(float));
    }
    return {};
  }

  LoadResult BuildMesh(SkinnedMesh* mesh) {
    const Json& nodes = gltf_.at("nodes");
    bool any = false;
    for (size_t n = 0; n < nodes.size(); ++n) {
      const Json& node = nodes[n];
      if (!node.contains("mesh") || node.value("skin", -1) != 0) continue;
      const size_t mesh_index = node.at("mesh").get<size_t>();
      if (mesh_index >= gltf_.at("meshes").size()) return Fail(LoadStatus::kBadData, "node " + std::to_string(n) + ": mesh does not exist");
      const Json& primitives = gltf_.at("meshes")[mesh_index].at("primitives");
      for (size_t p = 0; p < primitives.size(); ++p) {
        LoadResult result = AddPrimitive(primitives[p], "mesh " + std::to_string(mesh_index) + " primitive " + std::to_string(p),
                                         mesh);
        if (!result.ok()) return result;
        any = true;
      }
    }
    if (!any) return Fail(LoadStatus::kOutsideContract, "nodes: no node draws a mesh with skin 0");
    Float3 low = {std::numeric_limits<float>::max(), std::numeric_limits<float>::max(), std::numeric_limits<float>::max()};
    Float3 high = {-low.x, -low.y, -low.z};
    for (const SkinVertex& v : mesh->vertices_) {
      low = {std::min(low.x, v.position[0]), std::min(low.y, v.position[1]), std::min(low.z, v.position[2])};
      high = {std::max(high.x, v.position[0]), std::max(high.y, v.position[1]), std::max(high.z, v.position[2])};
    }
    mesh->bounds_min_ = low;
    mesh->bounds_max_ = high;
    return {};
  }

  LoadResult AddPrimitive(const Json& primitive, const std::string& object, SkinnedMesh* mesh) {
    if (primitive.value("mode", 4) != 4) return Fail(LoadStatus::kOutsideContract, object + ": not triangles");
    const struct {
      const char* semantic;
      int components;
    } wanted[] = {{"POSITION", 3}, {"NORMAL", 3}, {"JOINTS_0", 4}, {"WEIGHTS_0", 4}};
    std::vector<float> values[4];
    std::vector<uint32_t> corners;  // 3 per triangle, into this primitive's points
    size_t points = 0;
    const bool draco =
        primitive.contains("extensions") && primitive.at("extensions").contains("KHR_draco_mesh_compression");
    if (draco) {
      const Json& draco_extension = primitive.at("extensions").at("KHR_draco_mesh_compression");
      const uint8_t* bytes = nullptr;
      size_t size = 0;
      LoadResult viewed = ViewBytes(gltf_, glb_, draco_extension.at("bufferView").get<size_t>(), object, &bytes, &size, nullptr);
      if (!viewed.ok()) return viewed;
      draco::DecoderBuffer buffer;
      buffer.Init(reinterpret_cast<const char*>(bytes), size);
      draco::Decoder decoder;
      auto decoded = decoder.DecodeMeshFromBuffer(&buffer);
      if (!decoded.ok()) return Fail(LoadStatus::kBadData, object + ": Draco data does not decode: " + decoded.status().error_msg_string());
      const std::unique_ptr<draco::Mesh> draco_mesh = std::move(decoded).value();
      points = draco_mesh->num_points();
      if (points == 0 || draco_mesh->num_faces() == 0) return Fail(LoadStatus::kBadData, object + ": Draco mesh is empty");
      if (mesh->vertices_.size() + points > kMaxElements) return Fail(LoadStatus::kTooLarge, object + ": too many vertices");
      const Json& ids = draco_extension.at("attributes");
      for (int a = 0; a < 4; ++a) {
        if (!ids.contains(wanted[a].semantic)) {
          return Fail(LoadStatus::kOutsideContract, object + ": no Draco " + std::string(wanted[a].semantic));
        }
        const draco::PointAttribute* attribute = draco_mesh->GetAttributeByUniqueId(ids.at(wanted[a].semantic).get<uint32_t>());
        if (attribute == nullptr || attribute->num_components() != wanted[a].components) {
          return Fail(LoadStatus::kBadData, object + ": Draco " + std::string(wanted[a].semantic) + " is missing or has the wrong size");
        }
        values[a].resize(points * static_cast<size_t>(wanted[a].components));
        for (draco::PointIndex p(0); p < draco_mesh->num_points(); ++p) {
          const draco::AttributeValueIndex mapped = attribute->mapped_index(p);
          if (mapped.value() >= attribute->size() ||
              !attribute->ConvertValue<float>(mapped, static_cast<int8_t>(wanted[a].components),
                                              &values[a][static_cast<size_t>(p.value()) * static_cast<size_t>(wanted[a].components)])) {
            return Fail(LoadStatus::kBadData, object + ": Draco " + std::string(wanted[a].semantic) + " does not convert");
          }
        }
      }
      corners.reserve(static_cast<size_t>(draco_mesh->num_faces()) * 3);
      for (draco::FaceIndex f(0); f < draco_mesh->num_faces(); ++f) {
        const draco::Mesh::Face& face = draco_mesh->face(f);
        for (int k = 0; k < 3; ++k) corners.push_back(face[k].value());
      }
    } else {
      // Plain accessors (--compression none).
      const Json& attributes = primitive.at("attributes");
      static const std::initializer_list<int> kTypes[4] = {
          {kFloat}, {kFloat}, {kUnsignedByte, kUnsignedShort}, {kFloat, kUnsignedByte, kUnsignedShort}};
      for (int a = 0; a < 4; ++a) {
        if (!attributes.contains(wanted[a].semantic)) {
          return Fail(LoadStatus::kOutsideContract, object + ": no " + std::string(wanted[a].semantic));
        }
        LoadResult read = ReadElements(gltf_, glb_, attributes.at(wanted[a].semantic).get<size_t>(), wanted[a].components,
                                       kTypes[a], object + " " + wanted[a].semantic, &values[a]);
        if (!read.ok()) return read;
        const size_t count = values[a].size() / static_cast<size_t>(wanted[a].components);
        if (a > 0 && count != points) {
          return Fail(LoadStatus::kBadData, object + ": " + std::string(wanted[a].semantic) + " has a count other than POSITION's");
        }
        points = count;
      }
      if (mesh->vertices_.size() + points > kMaxElements) return Fail(LoadStatus::kTooLarge, object + ": too many vertices");
      if (!primitive.contains("indices")) return Fail(LoadStatus::kOutsideContract, object + ": no indices");
      std::vector<float> indices;
      LoadResult read = ReadElements(gltf_, glb_, primitive.at("indices").get<size_t>(), 1,
                                     {kUnsignedByte, kUnsignedShort, kUnsignedInt}, object + " indices", &indices);
      if (!read.ok()) return read;
      if (indices.size() % 3 != 0) return Fail(LoadStatus::kBadData, object + ": indices are not whole triangles");
      corners.assign(indices.begin(), indices.end());
    }
    const size_t base = mesh->vertices_.size();
    const size_t skin_joints = skeleton_of_skin_.size();
    mesh->vertices_.resize(base + points);
    for (size_t p = 0; p < points; ++p) {
      SkinVertex& v = mesh->vertices_[base + p];
      const float* position = &values[0][3 * p];
      const float* normal = &values[1][3 * p];
      const float* joints = &values[2][4 * p];
      const float* weights = &values[3][4 * p];
      float normal_length = 0;
      for (int k = 0; k < 3; ++k) {
        if (!std::isfinite(position[k]) || !std::isfinite(normal[k])) {
          return Fail(LoadStatus::kBadData, object + ": vertex " + std::to_string(p) + " is not finite");
        }
        v.position[k] = position[k];
        normal_length += normal[k] * normal[k];
      }
      normal_length = std::sqrt(normal_length);
      v.normal = normal_length > 0 ? PackNormal(normal[0] / normal_length, normal[1] / normal_length, normal[2] / normal_length)
                                   : PackNormal(0, 0, 1);
      float weight_sum = 0;
      for (int k = 0; k < 4; ++k) {
        const float joint = joints[k];
        if (!(joint >= 0) || joint != std::floor(joint) || joint >= static_cast<float>(skin_joints)) {
          return Fail(LoadStatus::kBadData, object + ": vertex " + std::to_string(p) + " names joint " +
                                                std::to_string(joint) + " of a " + std::to_string(skin_joints) + "-joint skin");
        }
        if (!std::isfinite(weights[k]) || weights[k] < -1e-6f) {
          return Fail(LoadStatus::kBadData, object + ": vertex " + std::to_string(p) + " has a negative or non-finite weight");
        }
        v.joints[k] = static_cast<uint8_t>(skeleton_of_skin_[static_cast<size_t>(joint)]);
        weight_sum += std::max(0.0f, weights[k]);
      }
      if (!(weight_sum > 0)) return Fail(LoadStatus::kBadData, object + ": vertex " + std::to_string(p) + " has no weight");
      QuantizeWeights(weights, v.weights);
      v.reserved = 0;
    }
    MeshPart part;
    part.first_index = static_cast<uint32_t>(mesh->indices_.size());
    for (const uint32_t corner : corners) {
      if (corner >= points) return Fail(LoadStatus::kBadData, object + ": a face names a point out of range");
      mesh->indices_.push_back(static_cast<uint32_t>(base + corner));
    }
    part.index_count = static_cast<uint32_t>(mesh->indices_.size() - part.first_index);
    if (primitive.contains("material")) {
      const size_t material = primitive.at("material").get<size_t>();
      if (!gltf_.contains("materials") || material >= gltf_.at("materials").size()) {
        return Fail(LoadStatus::kBadData, object + ": material does not exist");
      }
      const Json& pbr = gltf_.at("materials")[material].value("pbrMetallicRoughness", Json::object());
      if (pbr.contains("baseColorFactor")) {
        const std::vector<float> color = pbr.at("baseColorFactor").get<std::vector<float>>();
        if (color.size() == 4) std::copy(color.begin(), color.end(), part.base_color);
      }
    }
    mesh->parts_.push_back(part);
    return {};
  }

  LoadResult BuildAnimations(const Skeleton& skeleton, std::vector<Animation>* animations) const {
    if (!gltf_.contains("animations") || gltf_.at("animations").empty()) {
      return Fail(LoadStatus::kOutsideContract, "animations: a cooked file has at least one clip");
    }
    const Json& list = gltf_.at("animations");
    for (size_t a = 0; a < list.size(); ++a) {
      const std::string object = "animation " + std::to_string(a);
      Animation animation;
      animation.name_ = list[a].value("name", std::string());
      animation.joint_count_ = skeleton.joint_count();
      const Json& samplers = list[a].at("samplers");
      const Json& channels = list[a].at("channels");
      std::vector<char> seen(static_cast<size_t>(skeleton.joint_count()) * 3, 0);
      for (size_t c = 0; c < channels.size(); ++c) {
        const Json& target = channels[c].at("target");
        if (!target.contains("node")) continue;
        const size_t node = target.at("node").get<size_t>();
        if (node >= skeleton_of_node_.size()) return Fail(LoadStatus::kBadData, object + ": channel " + std::to_string(c) + " targets a missing node");
        const int joint = skeleton_of_node_[node];
        const std::string path = target.at("path").get<std::string>();
        TrackPath track_path;
        int components = 3;
        if (path == "translation") {
          track_path = TrackPath::kTranslation;
        } else if (path == "rotation") {
          track_path = TrackPath::kRotation;
          components = 4;
        } else if (path == "scale") {
          track_path = TrackPath::kScale;
        } else {
          continue;  // morph weights: not played
        }
        if (joint < 0) continue;  // a node outside the skeleton: not played
        char& duplicate = seen[static_cast<size_t>(joint) * 3 + static_cast<size_t>(track_path)];
        if (duplicate) continue;
        duplicate = 1;
        const size_t sampler_index = channels[c].at("sampler").get<size_t>();
        if (sampler_index >= samplers.size()) return Fail(LoadStatus::kBadData, object + ": channel " + std::to_string(c) + " names a missing sampler");
        const Json& sampler = samplers[sampler_index];
        const std::string interpolation = sampler.value("interpolation", std::string("LINEAR"));
        Track track;
        track.joint = static_cast<int16_t>(joint);
        track.path = track_path;
        if (interpolation == "LINEAR") {
          track.interpolation = Interpolation::kLinear;
        } else if (interpolation == "STEP") {
          track.interpolation = Interpolation::kStep;
        } else if (interpolation == "CUBICSPLINE") {
          track.interpolation = Interpolation::kCubicSpline;
        } else {
          return Fail(LoadStatus::kBadData, object + ": sampler " + std::to_string(sampler_index) + " has interpolation " + interpolation);
        }
        std::vector<float> times, values;
        LoadResult read = ReadFloats(gltf_, glb_, sampler.at("input").get<size_t>(), 1, object, &times);
        if (read.ok()) {
          const size_t output = sampler.at("output").get<size_t>();
          const bool rotation_keys = track_path == TrackPath::kRotation && track.interpolation != Interpolation::kCubicSpline;
          read = ReadFloats(gltf_, glb_, output, components, object, &values, rotation_keys);
        }
        if (!read.ok()) return read;
        const size_t per_key = static_cast<size_t>(components) * (track.interpolation == Interpolation::kCubicSpline ? 3 : 1);
        if (values.size() != times.size() * per_key) {
          return Fail(LoadStatus::kBadData, object + ": sampler " + std::to_string(sampler_index) + " has " +
                                                std::to_string(times.size()) + " times but " +
                                                std::to_string(values.size() / static_cast<size_t>(components)) + " values");
        }
        for (size_t k = 1; k < times.size(); ++k) {
          if (times[k] < times[k - 1]) return Fail(LoadStatus::kBadData, object + ": sampler " + std::to_string(sampler_index) + " times decrease");
        }
        if (track_path == TrackPath::kRotation && track.interpolation != Interpolation::kCubicSpline) {
          for (size_t k = 0; k < times.size(); ++k) {
            const Quaternion q = Normalized({values[4 * k], values[4 * k + 1], values[4 * k + 2], values[4 * k + 3]});
            values[4 * k] = q.x, values[4 * k + 1] = q.y, values[4 * k + 2] = q.z, values[4 * k + 3] = q.w;
          }
        }
        track.key_count = static_cast<uint32_t>(times.size());
        track.time_offset = static_cast<uint32_t>(animation.times_.size());
        track.value_offset = static_cast<uint32_t>(animation.values_.size());
        animation.times_.insert(animation.times_.end(), times.begin(), times.end());
        animation.values_.insert(animation.values_.end(), values.begin(), values.end());
        animation.duration_s_ = std::max(animation.duration_s_, times.back());
        animation.tracks_.push_back(track);
        if (animation.times_.size() > kMaxElements || animation.values_.size() > kMaxElements) {
          return Fail(LoadStatus::kTooLarge, object + ": too many keys");
        }
      }
      // Tracks in skeleton order, so sampling walks the output forward.
      std::stable_sort(animation.tracks_.begin(), animation.tracks_.end(), [](const Track& x, const Track& y) {
        return x.joint != y.joint ? x.joint < y.joint : x.path < y.path;
      });
      animations->push_back(std::move(animation));
    }
    return {};
  }

  const Json& gltf_;
  const Glb& glb_;
  std::vector<int> parent_node_;
  std::vector<int> skin_index_of_node_;
  std::vector<int> skeleton_of_skin_;
  std::vector<int> skeleton_of_node_;
};

LoadResult LoadCharacter(Span<const uint8_t> bytes, Character* character) {
  *character = Character();
  Glb glb;
  LoadResult result = ParseGlb(bytes, &glb);
  if (!result.ok()) return result;
  const Json gltf = Json::parse(glb.json, glb.json + glb.json_size, nullptr, false);
  if (gltf.is_discarded() || !gltf.is_object()) return Fail(LoadStatus::kBadJson, "GLB: the JSON chunk does not parse");
  try {
    if (!gltf.contains("nodes") || !gltf.contains("meshes") || !gltf.contains("accessors") || !gltf.contains("bufferViews") ||
        !gltf.contains("buffers")) {
      return Fail(LoadStatus::kOutsideContract, "glTF: nodes, meshes, accessors, bufferViews or buffers missing");
    }
    if (gltf.at("nodes").size() > kMaxElements) return Fail(LoadStatus::kTooLarge, "nodes: too many");
    CharacterLoader loader(gltf, glb);
    result = loader.Run(character);
  } catch (const std::exception& error) {
    result = Fail(LoadStatus::kBadJson, std::string("glTF JSON: a member has the wrong type (") + error.what() + ")");
  }
  if (!result.ok()) *character = Character();
  return result;
}

LoadResult LoadCharacterFile(const std::string& path, Character* character) {
  std::ifstream file(path, std::ios::binary);
  if (!file) {
    *character = Character();
    return Fail(LoadStatus::kNotGlb, path + ": cannot be opened");
  }
  const std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  LoadResult result = LoadCharacter(Span<const uint8_t>(bytes.data(), bytes.size()), character);
  if (!result.ok()) result.message = path + ": " + result.message;
  return result;
}

}  // namespace rigcook::runtime
