#include "read_gltf.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <map>
#include <set>

#include <nlohmann/json.hpp>
#include <tiny_gltf.h>

#include "accessor_reader.h"
#include "bundle_resources.h"
#include "draco_primitive.h"
#include "rigcook/file_io.h"
#include "rigcook/glb_container.h"
#include "rigcook/mesh_repair.h"
#include "uri_policy.h"

namespace rigcook::gltf {
namespace {

using Json = nlohmann::json;

constexpr const char* kDracoExtension = "KHR_draco_mesh_compression";

// Required extensions the reader honours: Draco by decoding, the rest because
// they only concern accessor types the reader handles generally or materials
// and textures, which it carries through untouched.
bool IsSupportedRequiredExtension(const std::string& name) {
  static const std::set<std::string> supported = {
      kDracoExtension,           "KHR_mesh_quantization",  "KHR_texture_transform",
      "KHR_materials_unlit",     "KHR_texture_basisu",     "EXT_texture_webp",
      "KHR_materials_emissive_strength"};
  return supported.count(name) != 0;
}

// ---- tinygltf callbacks: no file access at all (BundleResources has already
// gathered every byte), images kept as bytes.

bool NoFile(const std::string&, void*) { return false; }
std::string ExpandNothing(const std::string& path, void*) { return path; }
bool RefuseRead(std::vector<unsigned char>*, std::string* error, const std::string& path, void*) {
  *error = path + ": the reader opens no files through tinygltf";
  return false;
}
bool RefuseWrite(std::string* error, const std::string&, const std::vector<unsigned char>&, void*) {
  *error = "the reader never writes files";
  return false;
}

bool KeepImageBytes(tinygltf::Image* image, const int, std::string*, std::string*, int, int,
                    const unsigned char* bytes, int size, void*) {
  if (size < 0) return false;
  image->image.assign(bytes, bytes + size);
  image->as_is = true;
  return true;
}

std::string SniffMimeType(const std::vector<unsigned char>& bytes, const std::string& declared) {
  auto starts = [&](const char* magic, size_t length, size_t offset = 0) {
    return bytes.size() >= offset + length && std::memcmp(bytes.data() + offset, magic, length) == 0;
  };
  if (starts("\x89PNG", 4)) return "image/png";
  if (starts("\xFF\xD8\xFF", 3)) return "image/jpeg";
  if (starts("RIFF", 4) && starts("WEBP", 4, 8)) return "image/webp";
  if (starts("\xABKTX 20", 7)) return "image/ktx2";
  return declared;
}

// ---- The JSON pass before tinygltf: syntax, version, extensions, URIs.

StatusOr<Json> ParseJson(const uint8_t* data, size_t size, const std::string& file) {
  if (size >= 3 && data[0] == 0xEF && data[1] == 0xBB && data[2] == 0xBF) {
    data += 3;
    size -= 3;
  }
  try {
    Json json = Json::parse(data, data + size);
    if (!json.is_object()) return InvalidInput(file, "JSON", "top level is not an object");
    return json;
  } catch (const Json::parse_error& error) {
    return InvalidInput(file, "JSON", "syntax error at byte " + std::to_string(error.byte) + ": " +
                                          error.what());
  } catch (const Json::exception& error) {
    // A number too large for a double (1e999) is an out_of_range, not a parse_error.
    return InvalidInput(file, "JSON", std::string("unreadable: ") + error.what());
  }
}

Status Preflight(const Json& json, const std::string& file) {
  const auto asset = json.find("asset");
  if (asset == json.end() || !asset->is_object() || !asset->contains("version") ||
      !(*asset)["version"].is_string()) {
    return InvalidInput(file, "asset", "missing asset.version (not a glTF 2.0 file?)");
  }
  const std::string version = (*asset)["version"].get<std::string>();
  if (version.rfind("2.", 0) != 0) {
    return Unsupported(file, "asset", "glTF version " + version + " (only 2.x is supported)");
  }
  if (const auto required = json.find("extensionsRequired"); required != json.end()) {
    if (!required->is_array()) return InvalidInput(file, "extensionsRequired", "is not an array");
    for (const Json& name : *required) {
      if (!name.is_string()) return InvalidInput(file, "extensionsRequired", "has a non-string entry");
      if (!IsSupportedRequiredExtension(name.get<std::string>())) {
        return Unsupported(file, "extensionsRequired",
                           "extension " + name.get<std::string>() + " is required but not supported");
      }
    }
  }
  return Status::Ok();
}

// tinygltf, built without Draco, insists that an indices accessor has a
// bufferView, which a Draco primitive's does not. The reader takes those
// primitives' indices from the Draco data, so it removes the "indices" member
// from the copy of the JSON that tinygltf sees. Returns false when nothing
// needed removing.
bool StripDracoIndices(Json* json) {
  bool stripped = false;
  const auto meshes = json->find("meshes");
  if (meshes == json->end() || !meshes->is_array()) return false;
  for (Json& mesh : *meshes) {
    if (!mesh.is_object() || !mesh.contains("primitives") || !mesh["primitives"].is_array()) continue;
    for (Json& primitive : mesh["primitives"]) {
      if (!primitive.is_object() || !primitive.contains("extensions")) continue;
      const Json& extensions = primitive["extensions"];
      if (extensions.is_object() && extensions.contains(kDracoExtension) && primitive.contains("indices")) {
        primitive.erase("indices");
        stripped = true;
      }
    }
  }
  return stripped;
}

// ---- Conversion from tinygltf::Model to the scene model.

class Converter {
 public:
  Converter(const tinygltf::Model& model, const Json& json, const std::string& file,
            uint64_t file_bytes, plugin::Host& host)
      : model_(model), json_(json), file_(file), host_(host) {
    accessors_.model = &model;
    accessors_.file = file;
    // An accessor with no bufferView is all zeros; it may be large, but not
    // unboundedly larger than the input.
    accessors_.max_virtual_elements = std::max<uint64_t>(uint64_t{1} << 20, file_bytes * 16);
  }

  StatusOr<Scene> Run() {
    RIGCOOK_RETURN_IF_ERROR(ConvertNodes());
    RIGCOOK_RETURN_IF_ERROR(ConvertSkins());
    RIGCOOK_RETURN_IF_ERROR(ConvertMeshes());
    RIGCOOK_RETURN_IF_ERROR(ConvertAnimations());
    ConvertMaterials();
    return std::move(scene_);
  }

 private:
  Status Error(const std::string& object, const std::string& what) const {
    return InvalidInput(file_, object, what);
  }

  static std::string Named(const char* kind, size_t index, const std::string& name) {
    std::string text = std::string(kind) + " " + std::to_string(index);
    if (!name.empty()) text += " '" + name + "'";
    return text;
  }

  Status ConvertNodes() {
    const size_t count = model_.nodes.size();
    scene_.nodes.resize(count);
    for (size_t i = 0; i < count; ++i) {
      const tinygltf::Node& in = model_.nodes[i];
      Node& node = scene_.nodes[i];
      const std::string object = Named("node", i, in.name);
      node.name = in.name;
      node.mesh = in.mesh;
      node.skin = in.skin;
      if (in.mesh < -1 || in.mesh >= static_cast<int>(model_.meshes.size())) {
        return Error(object, "mesh " + std::to_string(in.mesh) + " is out of range");
      }
      if (in.skin < -1 || in.skin >= static_cast<int>(model_.skins.size())) {
        return Error(object, "skin " + std::to_string(in.skin) + " is out of range");
      }
      if (!in.matrix.empty()) {
        if (in.matrix.size() != 16) return Error(object, "matrix does not have 16 numbers");
        Matrix4 matrix;
        for (int k = 0; k < 16; ++k) matrix[k] = static_cast<float>(in.matrix[k]);
        node.matrix = matrix;
      }
      if (!in.translation.empty()) {
        if (in.translation.size() != 3) return Error(object, "translation does not have 3 numbers");
        for (int k = 0; k < 3; ++k) node.translation[k] = static_cast<float>(in.translation[k]);
      }
      if (!in.rotation.empty()) {
        if (in.rotation.size() != 4) return Error(object, "rotation does not have 4 numbers");
        double length = 0.0;
        for (double r : in.rotation) length += r * r;
        length = std::sqrt(length);
        if (!(length > 0.0) || !std::isfinite(length)) return Error(object, "rotation is not a valid quaternion");
        // Values are kept exactly unless they are visibly off unit length.
        const bool renormalize = std::fabs(length - 1.0) > 1e-3;
        if (renormalize) host_.Warn(file_, object, "rotation quaternion is not unit length; normalized");
        for (int k = 0; k < 4; ++k) {
          node.rotation[k] = static_cast<float>(renormalize ? in.rotation[k] / length : in.rotation[k]);
        }
      }
      if (!in.scale.empty()) {
        if (in.scale.size() != 3) return Error(object, "scale does not have 3 numbers");
        for (int k = 0; k < 3; ++k) node.scale[k] = static_cast<float>(in.scale[k]);
      }
      for (int child : in.children) {
        if (child < 0 || static_cast<size_t>(child) >= count) {
          return Error(object, "child " + std::to_string(child) + " is out of range");
        }
        if (child == static_cast<int>(i)) return Error(object, "lists itself as a child");
        if (scene_.nodes[child].parent != -1) {
          return Error(Named("node", child, model_.nodes[child].name),
                       "is a child of both node " + std::to_string(scene_.nodes[child].parent) +
                           " and node " + std::to_string(i));
        }
        scene_.nodes[child].parent = static_cast<int32_t>(i);
      }
    }
    // Roots: the default scene's nodes (or scene 0), else every parentless node.
    if (!model_.scenes.empty()) {
      int chosen = model_.defaultScene;
      if (chosen < 0 || chosen >= static_cast<int>(model_.scenes.size())) chosen = 0;
      if (model_.scenes.size() > 1) {
        host_.Warn(file_, "scenes", std::to_string(model_.scenes.size()) +
                                        " scenes; only scene " + std::to_string(chosen) +
                                        " is kept as the scene's roots");
      }
      for (int root : model_.scenes[chosen].nodes) {
        if (root < 0 || static_cast<size_t>(root) >= count) {
          return Error("scene " + std::to_string(chosen),
                       "root node " + std::to_string(root) + " is out of range");
        }
        if (std::find(scene_.roots.begin(), scene_.roots.end(), root) == scene_.roots.end()) {
          scene_.roots.push_back(root);
        }
      }
    } else {
      for (size_t i = 0; i < count; ++i) {
        if (scene_.nodes[i].parent == -1) scene_.roots.push_back(static_cast<int32_t>(i));
      }
    }
    return Status::Ok();
  }

  Status ConvertSkins() {
    for (size_t s = 0; s < model_.skins.size(); ++s) {
      const tinygltf::Skin& in = model_.skins[s];
      const std::string object = Named("skin", s, in.name);
      Skin skin;
      skin.name = in.name;
      skin.skeleton = in.skeleton;
      for (int joint : in.joints) {
        if (joint < 0 || static_cast<size_t>(joint) >= model_.nodes.size()) {
          return Error(object, "joint node " + std::to_string(joint) + " is out of range");
        }
        skin.joints.push_back(joint);
      }
      if (in.inverseBindMatrices >= 0) {
        std::vector<float> matrices;
        RIGCOOK_RETURN_IF_ERROR(ReadFloats(accessors_, in.inverseBindMatrices, 16,
                                           object + " inverseBindMatrices", &matrices));
        if (matrices.size() != skin.joints.size() * 16) {
          return Error(object, std::to_string(matrices.size() / 16) +
                                   " inverse bind matrices for " +
                                   std::to_string(skin.joints.size()) + " joints");
        }
        skin.inverse_bind_matrices.resize(skin.joints.size());
        for (size_t j = 0; j < skin.joints.size(); ++j) {
          std::copy_n(matrices.begin() + j * 16, 16, skin.inverse_bind_matrices[j].begin());
        }
      } else {
        skin.inverse_bind_matrices.assign(skin.joints.size(), kIdentityMatrix);
      }
      scene_.skins.push_back(std::move(skin));
    }
    return Status::Ok();
  }

  // The skin a mesh is drawn with, for checking and repairing joint indices;
  // -1 when no node binds the mesh to a skin.
  int SkinOfMesh(size_t mesh_index) const {
    for (const Node& node : scene_.nodes) {
      if (node.mesh == static_cast<int32_t>(mesh_index) && node.skin >= 0) return node.skin;
    }
    return -1;
  }

  // The primitive's attribute arrays as floats, from accessors or Draco.
  struct AttributeData {
    size_t vertex_count = 0;
    std::map<std::string, std::vector<float>> values;  // by semantic
    std::vector<uint32_t> indices;
    bool has_indices = false;
  };

  Status LoadDracoAttributes(const tinygltf::Primitive& primitive, const Json& extension,
                             const std::string& object, AttributeData* data) {
    if (!extension.is_object() || !extension.contains("bufferView") ||
        !extension["bufferView"].is_number_integer() || !extension.contains("attributes") ||
        !extension["attributes"].is_object()) {
      return Error(object, std::string(kDracoExtension) + " needs bufferView and attributes");
    }
    const int64_t view_index = extension["bufferView"].get<int64_t>();
    if (view_index < 0 || static_cast<size_t>(view_index) >= model_.bufferViews.size()) {
      return Error(object, "Draco bufferView " + std::to_string(view_index) + " is out of range");
    }
    const tinygltf::BufferView& view = model_.bufferViews[view_index];
    if (view.buffer < 0 || static_cast<size_t>(view.buffer) >= model_.buffers.size()) {
      return Error(object, "Draco bufferView names a buffer out of range");
    }
    const std::vector<unsigned char>& buffer = model_.buffers[view.buffer].data;
    if (view.byteOffset > buffer.size() || view.byteLength > buffer.size() - view.byteOffset) {
      return Error(object, "Draco bufferView exceeds its buffer");
    }
    std::map<std::string, int> ids;
    std::map<std::string, int> components;
    for (const auto& [semantic, id] : extension["attributes"].items()) {
      if (!id.is_number_integer()) return Error(object, "Draco attribute " + semantic + " id is not an integer");
      ids[semantic] = id.get<int>();
      auto accessor = primitive.attributes.find(semantic);
      if (accessor != primitive.attributes.end() && accessor->second >= 0 &&
          static_cast<size_t>(accessor->second) < model_.accessors.size()) {
        components[semantic] = ComponentsOf(model_.accessors[accessor->second].type);
      }
    }
    RIGCOOK_ASSIGN_OR_RETURN(
        DecodedPrimitive decoded,
        DecodeDracoPrimitive(buffer.data() + view.byteOffset, view.byteLength, ids, components,
                             file_, object));
    data->vertex_count = decoded.point_count;
    data->indices = std::move(decoded.indices);
    data->has_indices = true;
    for (auto& [semantic, attribute] : decoded.attributes) {
      data->values[semantic] = std::move(attribute.values);
    }
    scene_.source.draco_compressed = true;
    return Status::Ok();
  }

  Status LoadAccessorAttributes(const tinygltf::Primitive& primitive, const std::string& object,
                                AttributeData* data) {
    for (const auto& [semantic, accessor] : primitive.attributes) {
      if (accessor < 0 || static_cast<size_t>(accessor) >= model_.accessors.size()) {
        return Error(object, semantic + " accessor " + std::to_string(accessor) + " is out of range");
      }
      const int components = ComponentsOf(model_.accessors[accessor].type);
      std::vector<float> values;
      RIGCOOK_RETURN_IF_ERROR(ReadFloats(accessors_, accessor, components, object + " " + semantic, &values));
      data->values[semantic] = std::move(values);
    }
    const auto position = data->values.find("POSITION");
    data->vertex_count = position == data->values.end() ? 0 : position->second.size() / 3;
    if (primitive.indices >= 0) {
      RIGCOOK_RETURN_IF_ERROR(ReadUnsigned(accessors_, primitive.indices, 1, object + " indices", &data->indices));
      data->has_indices = true;
    }
    return Status::Ok();
  }

  // Triangle list indices for a primitive's mode; points and lines give none.
  Status TriangleIndices(int mode, AttributeData* data, const std::string& object,
                         std::vector<uint32_t>* triangles) {
    std::vector<uint32_t> indices = std::move(data->indices);
    if (!data->has_indices) {
      indices.resize(data->vertex_count);
      for (size_t i = 0; i < indices.size(); ++i) indices[i] = static_cast<uint32_t>(i);
    }
    for (size_t i = 0; i < indices.size(); ++i) {
      if (indices[i] >= data->vertex_count) {
        return Error(object, "index " + std::to_string(i) + " (" + std::to_string(indices[i]) +
                                 ") is out of range for " + std::to_string(data->vertex_count) +
                                 " vertices");
      }
    }
    triangles->clear();
    if (mode == TINYGLTF_MODE_TRIANGLES || mode == -1) {
      if (indices.size() % 3 != 0) return Error(object, "index count is not a multiple of 3");
      *triangles = std::move(indices);
    } else if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
      for (size_t i = 2; i < indices.size(); ++i) {
        const bool odd = (i % 2) == 1;
        triangles->insert(triangles->end(), {indices[i - 2], indices[odd ? i : i - 1],
                                             indices[odd ? i - 1 : i]});
      }
    } else if (mode == TINYGLTF_MODE_TRIANGLE_FAN) {
      for (size_t i = 2; i < indices.size(); ++i) {
        triangles->insert(triangles->end(), {indices[0], indices[i - 1], indices[i]});
      }
    }
    return Status::Ok();
  }

  Status ConvertPrimitive(size_t mesh_index, size_t primitive_index, const Json* primitive_json,
                          std::vector<Primitive>* out) {
    const tinygltf::Primitive& in = model_.meshes[mesh_index].primitives[primitive_index];
    const std::string object = Named("mesh", mesh_index, model_.meshes[mesh_index].name) +
                               " primitive " + std::to_string(primitive_index);
    if (in.mode == TINYGLTF_MODE_POINTS || in.mode == TINYGLTF_MODE_LINE ||
        in.mode == TINYGLTF_MODE_LINE_LOOP || in.mode == TINYGLTF_MODE_LINE_STRIP) {
      host_.Warn(file_, object, "points and lines are not supported; primitive dropped");
      return Status::Ok();
    }
    if (in.mode != -1 && in.mode != TINYGLTF_MODE_TRIANGLES &&
        in.mode != TINYGLTF_MODE_TRIANGLE_STRIP && in.mode != TINYGLTF_MODE_TRIANGLE_FAN) {
      return Error(object, "unknown mode " + std::to_string(in.mode));
    }
    AttributeData data;
    const Json* draco = nullptr;
    if (primitive_json != nullptr && primitive_json->contains("extensions") &&
        (*primitive_json)["extensions"].is_object() &&
        (*primitive_json)["extensions"].contains(kDracoExtension)) {
      draco = &(*primitive_json)["extensions"][kDracoExtension];
    }
    if (draco != nullptr) {
      RIGCOOK_RETURN_IF_ERROR(LoadDracoAttributes(in, *draco, object, &data));
    } else {
      RIGCOOK_RETURN_IF_ERROR(LoadAccessorAttributes(in, object, &data));
    }
    if (!data.values.count("POSITION") || data.vertex_count == 0) {
      return Error(object, "has no POSITION data");
    }
    for (const auto& [semantic, values] : data.values) {
      if (values.empty() || values.size() % data.vertex_count != 0 ||
          values.size() / data.vertex_count > 16) {
        return Error(object, semantic + " has " + std::to_string(values.size()) +
                                 " values for " + std::to_string(data.vertex_count) + " vertices");
      }
    }

    Primitive primitive;
    primitive.material = in.material;
    if (in.material < -1 || in.material >= static_cast<int>(model_.materials.size())) {
      return Error(object, "material " + std::to_string(in.material) + " is out of range");
    }
    RIGCOOK_RETURN_IF_ERROR(TriangleIndices(in.mode, &data, object, &primitive.indices));
    if (primitive.indices.empty()) {
      host_.Warn(file_, object, "has no triangles; primitive dropped");
      return Status::Ok();
    }
    const size_t vertices = data.vertex_count;
    auto take = [&](const char* semantic, int components, auto* target) -> Status {
      auto it = data.values.find(semantic);
      if (it == data.values.end()) return Status::Ok();
      if (it->second.size() != vertices * components) {
        return Error(object, std::string(semantic) + " must have " + std::to_string(components) +
                                 " components");
      }
      target->resize(vertices);
      std::memcpy(target->data(), it->second.data(), it->second.size() * sizeof(float));
      data.values.erase(it);
      return Status::Ok();
    };
    RIGCOOK_RETURN_IF_ERROR(take("POSITION", 3, &primitive.positions));
    RIGCOOK_RETURN_IF_ERROR(take("NORMAL", 3, &primitive.normals));
    RIGCOOK_RETURN_IF_ERROR(take("TEXCOORD_0", 2, &primitive.texcoords));
    for (size_t v = 0; v < vertices; ++v) {
      for (float c : primitive.positions[v]) {
        if (!std::isfinite(c)) {
          return Error(object, "vertex " + std::to_string(v) + " position is not finite");
        }
      }
    }
    if (const std::string repaired = RepairNormals(&primitive); !repaired.empty()) host_.Warn(file_, object, repaired);
    RIGCOOK_RETURN_IF_ERROR(ConvertInfluences(mesh_index, object, &data, &primitive));
    if (!data.values.empty()) {
      std::string dropped;
      for (const auto& entry : data.values) dropped += (dropped.empty() ? "" : ", ") + entry.first;
      host_.Warn(file_, object, "attributes not carried through: " + dropped);
    }
    out->push_back(std::move(primitive));
    return Status::Ok();
  }

  Status ConvertInfluences(size_t mesh_index, const std::string& object, AttributeData* data,
                           Primitive* primitive) {
    const bool has_joints = data->values.count("JOINTS_0") != 0;
    const bool has_weights = data->values.count("WEIGHTS_0") != 0;
    if (!has_joints && !has_weights) return Status::Ok();
    if (has_joints != has_weights) return Error(object, "has JOINTS_0 or WEIGHTS_0 without the other");
    const int skin = SkinOfMesh(mesh_index);
    const size_t joint_count = skin >= 0 ? scene_.skins[skin].joints.size() : 65536;
    std::vector<std::vector<float>> joint_sets, weight_sets;
    for (int set = 0;; ++set) {
      const std::string joints_name = "JOINTS_" + std::to_string(set);
      const std::string weights_name = "WEIGHTS_" + std::to_string(set);
      auto joints = data->values.find(joints_name);
      auto weights = data->values.find(weights_name);
      if (joints == data->values.end() || weights == data->values.end()) break;
      if (joints->second.size() != data->vertex_count * 4 ||
          weights->second.size() != data->vertex_count * 4) {
        return Error(object, joints_name + "/" + weights_name + " must be VEC4");
      }
      joint_sets.push_back(std::move(joints->second));
      weight_sets.push_back(std::move(weights->second));
      data->values.erase(joints);
      data->values.erase(weights);
    }
    const size_t vertices = data->vertex_count;
    const size_t sets = joint_sets.size();
    primitive->joints.resize(vertices);
    primitive->weights.resize(vertices);
    std::vector<uint32_t> joints(sets * 4);
    std::vector<float> weights(sets * 4);
    InfluenceRepairTally repairs;
    for (size_t v = 0; v < vertices; ++v) {
      for (size_t s = 0; s < sets; ++s) {
        for (int k = 0; k < 4; ++k) {
          const float joint = joint_sets[s][v * 4 + k];
          const float weight = weight_sets[s][v * 4 + k];
          if (!(joint >= 0.0f) || joint != std::floor(joint) ||
              (weight > 0.0f && joint >= static_cast<float>(joint_count))) {
            return Error(object, "vertex " + std::to_string(v) + " names joint " +
                                     std::to_string(joint) + ", out of range for " +
                                     std::to_string(joint_count) + " skin joints");
          }
          joints[s * 4 + k] = static_cast<uint32_t>(joint);
          weights[s * 4 + k] = weight;
        }
      }
      repairs.Add(ReduceInfluences(joints.data(), weights.data(), sets * 4, 0, &primitive->joints[v],
                                   &primitive->weights[v]));
    }
    for (const std::string& line : repairs.Messages("the skin's first joint")) host_.Warn(file_, object, line);
    return Status::Ok();
  }

  Status ConvertMeshes() {
    const Json* meshes_json = json_.contains("meshes") ? &json_["meshes"] : nullptr;
    std::vector<int32_t> remap(model_.meshes.size(), -1);
    for (size_t m = 0; m < model_.meshes.size(); ++m) {
      const tinygltf::Mesh& in = model_.meshes[m];
      Mesh mesh;
      mesh.name = in.name;
      for (size_t p = 0; p < in.primitives.size(); ++p) {
        const Json* primitive_json = nullptr;
        if (meshes_json && meshes_json->is_array() && m < meshes_json->size()) {
          const Json& mesh_json = (*meshes_json)[m];
          if (mesh_json.is_object() && mesh_json.contains("primitives") &&
              mesh_json["primitives"].is_array() && p < mesh_json["primitives"].size()) {
            primitive_json = &mesh_json["primitives"][p];
          }
        }
        RIGCOOK_RETURN_IF_ERROR(ConvertPrimitive(m, p, primitive_json, &mesh.primitives));
      }
      if (mesh.primitives.empty()) {
        host_.Warn(file_, Named("mesh", m, in.name), "has no triangle primitives; dropped");
        continue;
      }
      remap[m] = static_cast<int32_t>(scene_.meshes.size());
      scene_.meshes.push_back(std::move(mesh));
    }
    for (Node& node : scene_.nodes) {
      if (node.mesh < 0) continue;
      node.mesh = remap[node.mesh];
      if (node.mesh < 0) node.skin = -1;
    }
    return Status::Ok();
  }

  Status ConvertAnimations() {
    for (size_t a = 0; a < model_.animations.size(); ++a) {
      const tinygltf::Animation& in = model_.animations[a];
      Animation animation;
      animation.name = in.name;
      for (size_t c = 0; c < in.channels.size(); ++c) {
        const tinygltf::AnimationChannel& source = in.channels[c];
        const std::string object = Named("animation", a, in.name) + " channel " + std::to_string(c);
        if (source.target_node < 0) {
          host_.Warn(file_, object, "has no target node; skipped");
          continue;
        }
        if (static_cast<size_t>(source.target_node) >= model_.nodes.size()) {
          return Error(object, "target node " + std::to_string(source.target_node) + " is out of range");
        }
        Channel channel;
        channel.node = source.target_node;
        if (source.target_path == "translation") {
          channel.path = AnimationPath::kTranslation;
        } else if (source.target_path == "rotation") {
          channel.path = AnimationPath::kRotation;
        } else if (source.target_path == "scale") {
          channel.path = AnimationPath::kScale;
        } else if (source.target_path == "weights") {
          host_.Warn(file_, object, "morph target weights are not supported; skipped");
          continue;
        } else {
          return Error(object, "unknown target path '" + source.target_path + "'");
        }
        if (source.sampler < 0 || static_cast<size_t>(source.sampler) >= in.samplers.size()) {
          return Error(object, "sampler " + std::to_string(source.sampler) + " is out of range");
        }
        const tinygltf::AnimationSampler& sampler = in.samplers[source.sampler];
        if (sampler.interpolation == "STEP") {
          channel.interpolation = Interpolation::kStep;
        } else if (sampler.interpolation == "CUBICSPLINE") {
          channel.interpolation = Interpolation::kCubicSpline;
        } else if (sampler.interpolation == "LINEAR" || sampler.interpolation.empty()) {
          channel.interpolation = Interpolation::kLinear;
        } else {
          return Error(object, "unknown interpolation '" + sampler.interpolation + "'");
        }
        RIGCOOK_RETURN_IF_ERROR(ReadFloats(accessors_, sampler.input, 1, object + " input", &channel.times));
        RIGCOOK_RETURN_IF_ERROR(ReadFloats(accessors_, sampler.output, ComponentCount(channel.path),
                                           object + " output", &channel.values));
        if (channel.values.size() != channel.key_count() * channel.values_per_key()) {
          return Error(object, std::to_string(channel.values.size() / ComponentCount(channel.path)) +
                                   " output values for " + std::to_string(channel.key_count()) +
                                   " keys with " + InterpolationName(channel.interpolation));
        }
        if (channel.path == AnimationPath::kRotation && channel.interpolation != Interpolation::kCubicSpline) {
          // Keys stored as normalized integers are unit length only to within a
          // step; players normalize them, and so does the scene.
          for (size_t k = 0; k + 4 <= channel.values.size(); k += 4) {
            double length = 0.0;
            for (int i = 0; i < 4; ++i) length += double(channel.values[k + i]) * channel.values[k + i];
            length = std::sqrt(length);
            if (!(length > 0.0)) return Error(object, "key " + std::to_string(k / 4) + " is not a valid quaternion");
            if (std::fabs(length - 1.0) <= 5e-7) continue;  // a unit float quaternion: kept exactly
            for (int i = 0; i < 4; ++i) channel.values[k + i] = static_cast<float>(channel.values[k + i] / length);
          }
        }
        animation.channels.push_back(std::move(channel));
      }
      scene_.animations.push_back(std::move(animation));
    }
    return Status::Ok();
  }

  void ConvertMaterials() {
    auto copy_array = [&](const char* key, auto&& add) {
      const auto it = json_.find(key);
      if (it == json_.end() || !it->is_array()) return;
      for (const Json& entry : *it) add(entry);
    };
    copy_array("materials", [&](const Json& entry) {
      Material material;
      if (entry.is_object() && entry.contains("name") && entry["name"].is_string()) {
        material.name = entry["name"].get<std::string>();
      }
      material.json = entry.dump();
      scene_.materials.push_back(std::move(material));
    });
    copy_array("textures", [&](const Json& entry) { scene_.textures.push_back({entry.dump()}); });
    copy_array("samplers", [&](const Json& entry) { scene_.samplers.push_back({entry.dump()}); });
    for (const tinygltf::Image& in : model_.images) {
      Image image;
      image.name = in.name;
      image.bytes.assign(in.image.begin(), in.image.end());
      image.mime_type = SniffMimeType(in.image, in.mimeType);
      scene_.images.push_back(std::move(image));
    }
  }

  const tinygltf::Model& model_;
  const Json& json_;
  const std::string file_;
  plugin::Host& host_;
  AccessorContext accessors_;
  Scene scene_;
};

}  // namespace

StatusOr<Scene> ReadGltf(const std::string& path, const plugin::Options& options,
                         plugin::Host& host) {
  const auto limit = options.find("max_input_bytes");
  uint64_t max_bytes = kDefaultMaxInputBytes;
  if (limit != options.end()) {
    char* end = nullptr;
    max_bytes = std::strtoull(limit->second.c_str(), &end, 10);
    if (limit->second.empty() || *end != '\0') {
      return InvalidArgument("option max_input_bytes = '" + limit->second + "' is not a number");
    }
  }
  RIGCOOK_ASSIGN_OR_RETURN(std::vector<uint8_t> bytes, ReadFileBytes(path, max_bytes));
  if (bytes.size() > std::numeric_limits<unsigned int>::max()) {
    return InvalidInput(path, "", "files over 4 GiB are not supported");
  }
  const std::string folder = ParentFolder(path);
  const bool binary = LooksLikeGlb(bytes.data(), bytes.size());

  const uint8_t* json_data = bytes.data();
  size_t json_size = bytes.size();
  GlbChunks chunks;
  if (binary) {
    RIGCOOK_ASSIGN_OR_RETURN(chunks, ParseGlb(bytes.data(), bytes.size(), path));
    json_data = chunks.json;
    json_size = chunks.json_size;
  } else if (LowercaseExtension(path) == ".glb") {
    return InvalidInput(path, "GLB header", "bad magic (not a GLB file)");
  }
  RIGCOOK_ASSIGN_OR_RETURN(Json json, ParseJson(json_data, json_size, path));
  RIGCOOK_RETURN_IF_ERROR(Preflight(json, path));

  // tinygltf parses a self-contained GLB: every buffer and image gathered into
  // its BIN chunk, and no Draco indices (see StripDracoIndices).
  RIGCOOK_ASSIGN_OR_RETURN(std::vector<uint8_t> bin,
                           BundleResources(&json, binary ? &chunks : nullptr, folder, path, max_bytes));
  StripDracoIndices(&json);
  const std::vector<uint8_t> loader_glb = AssembleGlb(json.dump(), bin);
  bin = {};

  tinygltf::TinyGLTF loader;
  loader.SetFsCallbacks({NoFile, ExpandNothing, RefuseRead, RefuseWrite, nullptr});
  loader.SetImageLoader(KeepImageBytes, nullptr);
  tinygltf::Model model;
  std::string error, warning;
  const bool loaded = loader.LoadBinaryFromMemory(&model, &error, &warning, loader_glb.data(),
                                                  static_cast<unsigned int>(loader_glb.size()), folder);
  if (!loaded) {
    while (!error.empty() && (error.back() == '\n' || error.back() == ' ')) error.pop_back();
    for (char& c : error) {
      if (c == '\n') c = ';';
    }
    return InvalidInput(path, "", error.empty() ? "tinygltf could not load the file" : error);
  }
  if (!warning.empty()) {
    while (!warning.empty() && warning.back() == '\n') warning.pop_back();
    host.Warn(path, "", warning);
  }
  Converter converter(model, json, path, bytes.size(), host);
  RIGCOOK_ASSIGN_OR_RETURN(Scene scene, converter.Run());
  scene.source.path = path;
  scene.source.format = binary ? "GLB" : "glTF";
  scene.source.file_bytes = bytes.size();
  RIGCOOK_RETURN_IF_ERROR(scene.Validate());
  return scene;
}

}  // namespace rigcook::gltf
