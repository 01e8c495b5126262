#include "import_assimp.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <memory>
#include <set>

#include <assimp/IOStream.hpp>
#include <assimp/IOSystem.hpp>
#include <assimp/Importer.hpp>
#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <nlohmann/json.hpp>

#include "isolated_import.h"
#include "rigcook/file_io.h"
#include "rigcook/mesh_repair.h"
#include "rigcook/scene_evaluation.h"

namespace rigcook::assimp {
namespace {


using Json = nlohmann::json;
namespace fs = std::filesystem;

// ---------------------------------------------------------------------------
// Bounded file access for Assimp: only files inside the asset's folder, each
// and all together within the byte limit.

class BytesStream : public Assimp::IOStream {
 public:
  explicit BytesStream(std::vector<uint8_t> bytes) : bytes_(std::move(bytes)) {}
  size_t Read(void* buffer, size_t size, size_t count) override {
    if (size == 0 || count == 0) return 0;
    const size_t whole = std::min(count, (bytes_.size() - at_) / size);
    if (whole == 0) return 0;
    std::memcpy(buffer, bytes_.data() + at_, whole * size);
    at_ += whole * size;
    return whole;
  }
  size_t Write(const void*, size_t, size_t) override { return 0; }
  aiReturn Seek(size_t offset, aiOrigin origin) override {
    size_t target = 0;
    switch (origin) {
      case aiOrigin_SET: target = offset; break;
      case aiOrigin_CUR: target = at_ + offset; break;
      case aiOrigin_END: target = bytes_.size() - offset; break;
      default: return aiReturn_FAILURE;
    }
    if (target > bytes_.size() || (origin == aiOrigin_END && offset > bytes_.size())) return aiReturn_FAILURE;
    at_ = target;
    return aiReturn_SUCCESS;
  }
  size_t Tell() const override { return at_; }
  size_t FileSize() const override { return bytes_.size(); }
  void Flush() override {}

 private:
  std::vector<uint8_t> bytes_;
  size_t at_ = 0;
};

class FolderIOSystem : public Assimp::IOSystem {
 public:
  FolderIOSystem(std::string folder, uint64_t max_bytes) : folder_(std::move(folder)), max_bytes_(max_bytes) {}

  bool Exists(const char* file) const override {
    std::error_code error;
    return IsInsideFolder(file, folder_) && fs::is_regular_file(file, error);
  }
  char getOsSeparator() const override { return '/'; }

  Assimp::IOStream* Open(const char* file, const char* mode) override {
    if (mode == nullptr || std::strchr(mode, 'w') != nullptr || std::strchr(mode, 'a') != nullptr) return nullptr;
    if (!IsInsideFolder(file, folder_)) {
      if (refusal_.empty()) refusal_ = std::string("'") + file + "' lies outside the asset's folder; not opened";
      return nullptr;
    }
    const uint64_t left = max_bytes_ > read_ ? max_bytes_ - read_ : 0;
    StatusOr<std::vector<uint8_t>> bytes = ReadFileBytes(file, left);
    if (!bytes.ok()) {
      if (bytes.status().code() != StatusCode::kNotFound && refusal_.empty()) refusal_ = bytes.status().message();
      return nullptr;
    }
    read_ += bytes->size();
    return new BytesStream(std::move(bytes).value());
  }
  void Close(Assimp::IOStream* stream) override { delete stream; }

  // Why a file was not opened (empty when none was refused).
  const std::string& refusal() const { return refusal_; }

 private:
  std::string folder_;
  uint64_t max_bytes_;
  uint64_t read_ = 0;
  std::string refusal_;
};

// ---------------------------------------------------------------------------
// Matrices: Assimp's are row-major (a1..a4 the first row), the scene's
// column-major.

Matrix4 ToMatrix4(const aiMatrix4x4& m) {
  return {m.a1, m.b1, m.c1, m.d1, m.a2, m.b2, m.c2, m.d2, m.a3, m.b3, m.c3, m.d3, m.a4, m.b4, m.c4, m.d4};
}

bool Finite(const aiMatrix4x4& m) {
  const float* values = &m.a1;
  return std::all_of(values, values + 16, [](float v) { return std::isfinite(v); });
}

// Sets the node's transform to m as TRS (and no matrix); returns whether the
// TRS reproduces m (a matrix with shear does not).
bool ToTrs(const aiMatrix4x4& m, Node* node) {
  aiVector3D scaling, position;
  aiQuaternion rotation;
  m.Decompose(scaling, rotation, position);
  rotation.Normalize();
  node->matrix.reset();
  node->translation = {position.x, position.y, position.z};
  node->rotation = {rotation.x, rotation.y, rotation.z, rotation.w};
  node->scale = {scaling.x, scaling.y, scaling.z};
  for (float v : {position.x, position.y, position.z, rotation.x, rotation.y, rotation.z, rotation.w, scaling.x,
                  scaling.y, scaling.z}) {
    if (!std::isfinite(v)) return false;
  }
  const Matrix4 recomposed = LocalMatrix(*node);
  const Matrix4 original = ToMatrix4(m);
  float largest = 1.0f, worst = 0.0f;
  for (int i = 0; i < 16; ++i) {
    largest = std::max(largest, std::fabs(original[i]));
    worst = std::max(worst, std::fabs(original[i] - recomposed[i]));
  }
  return worst <= 1e-5f * largest;
}

aiMatrix4x4 FromMatrix4(const Matrix4& m) {
  aiMatrix4x4 out;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) out[r][c] = m[c * 4 + r];
  }
  return out;
}

// The node's local transform m: as TRS when that reproduces it, else as the
// matrix (and an identity TRS).
void SetTransform(const aiMatrix4x4& m, Node* node) {
  if (ToTrs(m, node)) return;
  node->translation = {0, 0, 0};
  node->rotation = {0, 0, 0, 1};
  node->scale = {1, 1, 1};
  node->matrix = ToMatrix4(m);
}

const char* SniffImage(const uint8_t* bytes, size_t size) {
  if (size >= 8 && std::memcmp(bytes, "\x89PNG\r\n\x1a\n", 8) == 0) return "image/png";
  if (size >= 3 && std::memcmp(bytes, "\xFF\xD8\xFF", 3) == 0) return "image/jpeg";
  return nullptr;
}

float Clamp01(float v, float fallback) { return std::isfinite(v) ? std::clamp(v, 0.0f, 1.0f) : fallback; }

// ---------------------------------------------------------------------------

class SceneBuilder {
 public:
  SceneBuilder(const aiScene& source, const std::string& file, uint64_t max_bytes, plugin::Host& host)
      : source_(source), file_(file), folder_(ParentFolder(file)), max_bytes_(max_bytes), host_(host) {}

  StatusOr<Scene> Build() {
    if (source_.mRootNode == nullptr) return InvalidInput(file_, "scene", "has no nodes");
    RIGCOOK_RETURN_IF_ERROR(AddNode(*source_.mRootNode, -1, 0));
    scene_.roots = {0};
    ApplyUnitsAndAxes();
    RIGCOOK_ASSIGN_OR_RETURN(shared_skin_, SharedSkin());
    const size_t source_nodes = ai_nodes_.size();
    for (size_t n = 0; n < source_nodes; ++n) RIGCOOK_RETURN_IF_ERROR(AddMeshes(n));
    if (scene_.meshes.empty()) {
      return InvalidInput(file_, "scene", "has no triangle meshes (only points, lines, cameras or lights?)");
    }
    RIGCOOK_RETURN_IF_ERROR(AddAnimations());
    ReportDropped();
    scene_.source.path = file_;
    std::string format = LowercaseExtension(file_);
    if (!format.empty()) format.erase(0, 1);
    for (char& c : format) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    scene_.source.format = format;
    std::error_code error;
    scene_.source.file_bytes = fs::file_size(file_, error);
    RIGCOOK_RETURN_IF_ERROR(scene_.Validate());
    return std::move(scene_);
  }

 private:
  static constexpr int kMaxDepth = 1024;

  Status AddNode(const aiNode& node, int32_t parent, int depth) {
    if (depth > kMaxDepth) return InvalidInput(file_, "node '" + std::string(node.mName.C_Str()) + "'", "nests deeper than 1024 levels");
    if (!Finite(node.mTransformation)) {
      return InvalidInput(file_, "node '" + std::string(node.mName.C_Str()) + "'", "has a non-finite transform");
    }
    const int32_t index = static_cast<int32_t>(scene_.nodes.size());
    Node out;
    out.name = node.mName.C_Str();
    out.parent = parent;
    SetTransform(node.mTransformation, &out);
    scene_.nodes.push_back(out);
    ai_nodes_.push_back(&node);
    if (!out.name.empty()) node_by_name_.emplace(out.name, index);
    for (unsigned c = 0; c < node.mNumChildren; ++c) {
      if (node.mChildren[c] == nullptr) continue;
      RIGCOOK_RETURN_IF_ERROR(AddNode(*node.mChildren[c], index, depth + 1));
    }
    return Status::Ok();
  }

  // FBX states its unit (centimetres per unit) and axes in the global
  // settings, and Assimp leaves both to the caller: applied at the root.
  void ApplyUnitsAndAxes() {
    if (LowercaseExtension(file_) != ".fbx" || source_.mMetaData == nullptr) return;
    const aiMetadata& meta = *source_.mMetaData;
    double unit = 1.0;
    float unit_float = 1.0f;
    if (!meta.Get("UnitScaleFactor", unit)) unit = meta.Get("UnitScaleFactor", unit_float) ? unit_float : 1.0;
    if (!std::isfinite(unit) || unit <= 0) unit = 1.0;
    int32_t up = 1, up_sign = 1, front = 2, front_sign = 1, coord = 0, coord_sign = 1;
    meta.Get("UpAxis", up);
    meta.Get("UpAxisSign", up_sign);
    meta.Get("FrontAxis", front);
    meta.Get("FrontAxisSign", front_sign);
    meta.Get("CoordAxis", coord);
    meta.Get("CoordAxisSign", coord_sign);
    const double scale = unit / 100.0;
    // Rows: the file's right (coord), up and front axes become +X, +Y, +Z.
    float rows[3][3] = {};
    const bool axes_valid = up >= 0 && up < 3 && front >= 0 && front < 3 && coord >= 0 && coord < 3 && up != front &&
                            up != coord && front != coord;
    if (axes_valid) {
      rows[0][coord] = coord_sign < 0 ? -1.0f : 1.0f;
      rows[1][up] = up_sign < 0 ? -1.0f : 1.0f;
      rows[2][front] = front_sign < 0 ? -1.0f : 1.0f;
    } else {
      rows[0][0] = rows[1][1] = rows[2][2] = 1.0f;
      host_.Warn(file_, "FBX global settings", "name invalid axes; kept as they are");
    }
    const float determinant = rows[0][0] * (rows[1][1] * rows[2][2] - rows[1][2] * rows[2][1]) -
                              rows[0][1] * (rows[1][0] * rows[2][2] - rows[1][2] * rows[2][0]) +
                              rows[0][2] * (rows[1][0] * rows[2][1] - rows[1][1] * rows[2][0]);
    if (determinant < 0) {
      // A left-handed axis declaration: mirror the file's right axis instead.
      for (float& v : rows[0]) v = -v;
      host_.Warn(file_, "FBX global settings", "declare left-handed axes; the right axis is mirrored");
    }
    const bool identity = scale == 1.0 && rows[0][0] == 1 && rows[1][1] == 1 && rows[2][2] == 1;
    if (identity) return;
    Matrix4 conversion = kIdentityMatrix;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) conversion[c * 4 + r] = static_cast<float>(rows[r][c] * scale);
    }
    Node& root = scene_.nodes[0];
    SetTransform(FromMatrix4(Multiply(conversion, LocalMatrix(root))), &root);
  }

  // The skin of node n's skinned meshes: their bones, and the nodes between.
  StatusOr<int32_t> AddSkin(size_t n, const std::vector<const aiMesh*>& meshes) {
    std::map<int32_t, aiMatrix4x4> offsets;  // bone node -> offset
    std::set<std::string> missing;
    for (const aiMesh* mesh : meshes) {
      for (unsigned b = 0; b < mesh->mNumBones; ++b) {
        const aiBone* bone = mesh->mBones[b];
        if (bone == nullptr) continue;
        const auto found = node_by_name_.find(bone->mName.C_Str());
        if (found == node_by_name_.end()) {
          missing.insert(bone->mName.C_Str());
          continue;
        }
        if (!Finite(bone->mOffsetMatrix)) {
          return InvalidInput(file_, "bone '" + std::string(bone->mName.C_Str()) + "'", "has a non-finite offset matrix");
        }
        offsets.emplace(found->second, bone->mOffsetMatrix);
      }
    }
    for (const std::string& name : missing) {
      host_.Warn(file_, "bone '" + name + "'", "names no node; its weights are dropped");
    }
    if (offsets.empty()) return -1;
    // Nodes on the path from a bone up to the nearest bone above it join the
    // skin; their inverse bind matrices follow from the bone below them.
    std::map<int32_t, aiMatrix4x4> joints = offsets;
    for (const auto& [bone, offset] : offsets) {
      std::vector<int32_t> path;
      int32_t above = scene_.nodes[static_cast<size_t>(bone)].parent;
      while (above >= 0 && !offsets.count(above)) {
        path.push_back(above);
        above = scene_.nodes[static_cast<size_t>(above)].parent;
      }
      if (above < 0) continue;  // a root bone
      aiMatrix4x4 chain = ai_nodes_[static_cast<size_t>(bone)]->mTransformation;
      for (const int32_t node : path) {
        if (!joints.count(node)) joints.emplace(node, chain * offset);
        chain = ai_nodes_[static_cast<size_t>(node)]->mTransformation * chain;
      }
    }
    Skin skin;
    skin.name = meshes.size() > 1 && n == 0 ? std::string("skin") : scene_.nodes[n].name;
    for (const auto& [node, inverse_bind] : joints) {
      skin_joint_.emplace(std::make_pair(scene_.skins.size(), node), skin.joints.size());
      skin.joints.push_back(node);
      skin.inverse_bind_matrices.push_back(ToMatrix4(inverse_bind));
    }
    if (skin.joints.size() > 65535) return InvalidInput(file_, "node '" + skin.name + "'", "has a skin of over 65535 joints");
    scene_.skins.push_back(std::move(skin));
    return static_cast<int32_t>(scene_.skins.size() - 1);
  }

  // One skin for every skinned mesh when each bone has the same offset in all
  // of them (a character in pieces); -1 when they disagree or none is skinned.
  StatusOr<int32_t> SharedSkin() {
    std::vector<const aiMesh*> skinned;
    std::map<std::string, const aiMatrix4x4*> offsets;
    for (size_t n = 0; n < ai_nodes_.size(); ++n) {
      const aiNode& node = *ai_nodes_[n];
      for (unsigned m = 0; m < node.mNumMeshes; ++m) {
        if (node.mMeshes[m] >= source_.mNumMeshes || source_.mMeshes[node.mMeshes[m]] == nullptr) continue;
        const aiMesh* mesh = source_.mMeshes[node.mMeshes[m]];
        if (mesh->mNumBones == 0) continue;
        skinned.push_back(mesh);
        for (unsigned b = 0; b < mesh->mNumBones; ++b) {
          if (mesh->mBones[b] == nullptr) continue;
          const auto [at, added] = offsets.emplace(mesh->mBones[b]->mName.C_Str(), &mesh->mBones[b]->mOffsetMatrix);
          if (added) continue;
          const float* x = &at->second->a1;
          const float* y = &mesh->mBones[b]->mOffsetMatrix.a1;
          for (int i = 0; i < 16; ++i) {
            if (!(std::fabs(x[i] - y[i]) <= 1e-5f * std::max(1.0f, std::fabs(x[i])))) return -1;
          }
        }
      }
    }
    if (skinned.size() < 2) return -1;
    return AddSkin(0, skinned);
  }

  Status AddMeshes(size_t n) {
    const aiNode& node = *ai_nodes_[n];
    std::vector<const aiMesh*> skinned, rigid;
    for (unsigned m = 0; m < node.mNumMeshes; ++m) {
      if (node.mMeshes[m] >= source_.mNumMeshes || source_.mMeshes[node.mMeshes[m]] == nullptr) {
        return InvalidInput(file_, "node '" + scene_.nodes[n].name + "'", "names a mesh that does not exist");
      }
      const aiMesh* mesh = source_.mMeshes[node.mMeshes[m]];
      if (!(mesh->mPrimitiveTypes & aiPrimitiveType_TRIANGLE) || mesh->mNumFaces == 0) {
        ++dropped_meshes_;
        continue;
      }
      (mesh->mNumBones > 0 ? skinned : rigid).push_back(mesh);
    }
    int32_t skin = -1;
    if (!skinned.empty() && shared_skin_ >= 0) {
      skin = shared_skin_;
    } else if (!skinned.empty()) {
      RIGCOOK_ASSIGN_OR_RETURN(skin, AddSkin(n, skinned));
      if (skin < 0) rigid.insert(rigid.end(), skinned.begin(), skinned.end()), skinned.clear();
    }
    auto add = [&](const std::vector<const aiMesh*>& meshes, int32_t skin_index, int32_t at_node) -> Status {
      Mesh mesh;
      mesh.name = meshes.front()->mName.length > 0 ? meshes.front()->mName.C_Str() : scene_.nodes[n].name;
      for (const aiMesh* source : meshes) {
        RIGCOOK_ASSIGN_OR_RETURN(Primitive primitive, MakePrimitive(*source, skin_index));
        if (primitive.indices.empty()) continue;
        mesh.primitives.push_back(std::move(primitive));
      }
      if (mesh.primitives.empty()) return Status::Ok();
      scene_.nodes[static_cast<size_t>(at_node)].mesh = static_cast<int32_t>(scene_.meshes.size());
      scene_.nodes[static_cast<size_t>(at_node)].skin = skin_index;
      scene_.meshes.push_back(std::move(mesh));
      return Status::Ok();
    };
    if (!skinned.empty()) RIGCOOK_RETURN_IF_ERROR(add(skinned, skin, static_cast<int32_t>(n)));
    if (!rigid.empty()) {
      int32_t at = static_cast<int32_t>(n);
      if (!skinned.empty()) {
        // A node draws one mesh with one skin: the rigid meshes go on a child.
        Node child;
        child.name = scene_.nodes[n].name + "_rigid";
        child.parent = static_cast<int32_t>(n);
        at = static_cast<int32_t>(scene_.nodes.size());
        scene_.nodes.push_back(child);
        ai_nodes_.push_back(nullptr);
      }
      RIGCOOK_RETURN_IF_ERROR(add(rigid, -1, at));
    }
    return Status::Ok();
  }

  StatusOr<Primitive> MakePrimitive(const aiMesh& mesh, int32_t skin) {
    const std::string object = "mesh '" + std::string(mesh.mName.C_Str()) + "'";
    Primitive primitive;
    const size_t count = mesh.mNumVertices;
    if (count == 0 || mesh.mVertices == nullptr) return primitive;
    if (count > (size_t{1} << 26)) return InvalidInput(file_, object, "has over 67 million vertices");
    primitive.positions.resize(count);
    for (size_t v = 0; v < count; ++v) {
      const aiVector3D& p = mesh.mVertices[v];
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
        return InvalidInput(file_, object, "vertex " + std::to_string(v) + " has a non-finite position");
      }
      primitive.positions[v] = {p.x, p.y, p.z};
    }
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices != 3 || face.mIndices == nullptr) continue;
      for (int k = 0; k < 3; ++k) {
        if (face.mIndices[k] >= count) return InvalidInput(file_, object, "face " + std::to_string(f) + " names a vertex out of range");
      }
      primitive.indices.insert(primitive.indices.end(), face.mIndices, face.mIndices + 3);
    }
    if (primitive.indices.empty()) return Primitive();
    if (mesh.mNormals != nullptr) {
      primitive.normals.resize(count);
      for (size_t v = 0; v < count; ++v) primitive.normals[v] = {mesh.mNormals[v].x, mesh.mNormals[v].y, mesh.mNormals[v].z};
    }
    if (const std::string repaired = RepairNormals(&primitive); !repaired.empty()) host_.Warn(file_, object, repaired);
    if (mesh.mTextureCoords[0] != nullptr) {
      primitive.texcoords.resize(count);
      bool finite = true;
      for (size_t v = 0; v < count && finite; ++v) {
        const aiVector3D& t = mesh.mTextureCoords[0][v];
        finite = std::isfinite(t.x) && std::isfinite(t.y);
        primitive.texcoords[v] = {t.x, 1.0f - t.y};  // glTF's origin is the top left
      }
      if (!finite) {
        primitive.texcoords.clear();
        host_.Warn(file_, object, "has non-finite texture coordinates; dropped");
      }
    }
    if (mesh.mColors[0] != nullptr) dropped_attributes_.insert("vertex colours");
    if (mesh.mTextureCoords[1] != nullptr) dropped_attributes_.insert("texture coordinate sets after the first");
    if (mesh.mNumAnimMeshes > 0) dropped_attributes_.insert("morph targets");
    if (skin >= 0) RIGCOOK_RETURN_IF_ERROR(AddWeights(mesh, static_cast<size_t>(skin), object, &primitive));
    primitive.material = MaterialFor(mesh.mMaterialIndex, !primitive.texcoords.empty());
    return primitive;
  }

  Status AddWeights(const aiMesh& mesh, size_t skin, const std::string& object, Primitive* primitive) {
    const size_t count = primitive->vertex_count();
    // Every vertex's (joint, weight) influences, contiguous: first counted per
    // vertex, then placed.
    std::vector<size_t> start(count + 1, 0);
    auto each_weight = [&](auto&& visit) -> Status {
      for (unsigned b = 0; b < mesh.mNumBones; ++b) {
        const aiBone* bone = mesh.mBones[b];
        if (bone == nullptr) continue;
        const auto node = node_by_name_.find(bone->mName.C_Str());
        if (node == node_by_name_.end()) continue;
        const uint32_t joint = static_cast<uint32_t>(skin_joint_.at({skin, node->second}));
        for (unsigned w = 0; w < bone->mNumWeights; ++w) {
          const aiVertexWeight& weight = bone->mWeights[w];
          if (weight.mVertexId >= count) {
            return InvalidInput(file_, "bone '" + std::string(bone->mName.C_Str()) + "'",
                                "weights vertex " + std::to_string(weight.mVertexId) + " of a " +
                                    std::to_string(count) + "-vertex mesh");
          }
          visit(weight.mVertexId, joint, weight.mWeight);
        }
      }
      return Status::Ok();
    };
    RIGCOOK_RETURN_IF_ERROR(each_weight([&](unsigned v, uint32_t, float) { ++start[v + 1]; }));
    for (size_t v = 0; v < count; ++v) start[v + 1] += start[v];
    std::vector<uint32_t> joints(start[count]);
    std::vector<float> weights(start[count]);
    std::vector<size_t> next(start.begin(), start.end() - 1);
    RIGCOOK_RETURN_IF_ERROR(each_weight([&](unsigned v, uint32_t joint, float weight) {
      joints[next[v]] = joint;
      weights[next[v]++] = weight;
    }));
    primitive->joints.resize(count);
    primitive->weights.resize(count);
    InfluenceRepairTally repairs;
    for (size_t v = 0; v < count; ++v) {
      repairs.Add(ReduceInfluences(joints.data() + start[v], weights.data() + start[v], start[v + 1] - start[v], 0,
                                   &primitive->joints[v], &primitive->weights[v]));
    }
    const std::string first = scene_.nodes[static_cast<size_t>(scene_.skins[skin].joints[0])].name;
    for (const std::string& line : repairs.Messages("joint 0 ('" + first + "')")) host_.Warn(file_, object, line);
    return Status::Ok();
  }

  // The glTF material for an Assimp material, with its texture only where the
  // primitive has texture coordinates for it.
  int32_t MaterialFor(unsigned index, bool has_texcoords) {
    if (index >= source_.mNumMaterials || source_.mMaterials[index] == nullptr) return -1;
    const auto key = std::make_pair(index, has_texcoords);
    if (const auto found = materials_.find(key); found != materials_.end()) return found->second;
    const aiMaterial& material = *source_.mMaterials[index];
    Json pbr = Json::object();
    aiColor4D diffuse(1, 1, 1, 1);
    aiColor4D base;
    if (material.Get(AI_MATKEY_BASE_COLOR, base) == aiReturn_SUCCESS) diffuse = base;
    else material.Get(AI_MATKEY_COLOR_DIFFUSE, diffuse);
    float opacity = 1.0f;
    if (material.Get(AI_MATKEY_OPACITY, opacity) != aiReturn_SUCCESS) opacity = diffuse.a;
    const float color[4] = {Clamp01(diffuse.r, 1), Clamp01(diffuse.g, 1), Clamp01(diffuse.b, 1), Clamp01(opacity, 1)};
    if (color[0] != 1 || color[1] != 1 || color[2] != 1 || color[3] != 1) {
      pbr["baseColorFactor"] = Json::array({color[0], color[1], color[2], color[3]});
    }
    pbr["metallicFactor"] = 0.0;
    pbr["roughnessFactor"] = 1.0;
    if (has_texcoords) {
      const int32_t texture = TextureFor(material);
      if (texture >= 0) pbr["baseColorTexture"] = {{"index", texture}};
    }
    Json json = {{"pbrMetallicRoughness", pbr}};
    aiString name;
    if (material.Get(AI_MATKEY_NAME, name) == aiReturn_SUCCESS && name.length > 0) json["name"] = name.C_Str();
    int two_sided = 0;
    if (material.Get(AI_MATKEY_TWOSIDED, two_sided) == aiReturn_SUCCESS && two_sided != 0) json["doubleSided"] = true;
    if (color[3] < 1.0f) json["alphaMode"] = "BLEND";
    Material out;
    out.name = json.value("name", std::string());
    out.json = json.dump();
    scene_.materials.push_back(std::move(out));
    const int32_t added = static_cast<int32_t>(scene_.materials.size() - 1);
    materials_.emplace(key, added);
    return added;
  }

  int32_t TextureFor(const aiMaterial& material) {
    aiString path;
    if (material.GetTexture(aiTextureType_BASE_COLOR, 0, &path) != aiReturn_SUCCESS &&
        material.GetTexture(aiTextureType_DIFFUSE, 0, &path) != aiReturn_SUCCESS) {
      return -1;
    }
    const std::string name = path.C_Str();
    if (name.empty()) return -1;
    if (const auto found = textures_.find(name); found != textures_.end()) return found->second;
    std::vector<uint8_t> bytes;
    std::string problem;
    if (const aiTexture* embedded = source_.GetEmbeddedTexture(name.c_str())) {
      if (embedded->mHeight == 0 && embedded->pcData != nullptr) {
        const auto* data = reinterpret_cast<const uint8_t*>(embedded->pcData);
        bytes.assign(data, data + embedded->mWidth);
      } else {
        problem = "is embedded as raw texels (only PNG and JPEG files are passed on)";
      }
    } else {
      std::string relative = name;
      std::replace(relative.begin(), relative.end(), '\\', '/');
      const std::string resolved = (fs::path(folder_) / relative).string();
      if (relative.empty() || fs::path(relative).is_absolute() || !IsInsideFolder(resolved, folder_)) {
        problem = "lies outside the asset's folder; not opened";
      } else {
        StatusOr<std::vector<uint8_t>> read = ReadFileBytes(resolved, max_bytes_);
        if (read.ok()) bytes = std::move(read).value();
        else problem = read.status().code() == StatusCode::kNotFound ? "is not there" : read.status().message();
      }
    }
    const char* mime = problem.empty() ? SniffImage(bytes.data(), bytes.size()) : nullptr;
    if (problem.empty() && mime == nullptr) problem = "is neither PNG nor JPEG";
    int32_t texture = -1;
    if (!problem.empty()) {
      host_.Warn(file_, "texture '" + name + "'", problem + "; the material keeps its colour only");
    } else {
      Image image;
      image.name = fs::path(name).stem().string();
      image.mime_type = mime;
      image.bytes = std::move(bytes);
      scene_.images.push_back(std::move(image));
      Texture out;
      out.json = Json{{"source", scene_.images.size() - 1}}.dump();
      scene_.textures.push_back(std::move(out));
      texture = static_cast<int32_t>(scene_.textures.size() - 1);
    }
    textures_.emplace(name, texture);
    return texture;
  }

  // Keys sorted by time, one per time (the last given), all finite.
  template <typename Key, typename Value>
  bool AddTrack(const Key* keys, unsigned count, double ticks_per_second, AnimationPath path, int32_t node,
                Value&& value_of, Animation* animation) {
    if (count == 0 || keys == nullptr) return true;
    std::vector<std::pair<double, std::array<float, 4>>> sorted;
    sorted.reserve(count);
    for (unsigned k = 0; k < count; ++k) {
      const double t = keys[k].mTime / ticks_per_second;
      std::array<float, 4> v = value_of(keys[k].mValue);
      if (!std::isfinite(t) || !std::all_of(v.begin(), v.end(), [](float x) { return std::isfinite(x); })) return false;
      sorted.emplace_back(t, v);
    }
    std::stable_sort(sorted.begin(), sorted.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    Channel channel;
    channel.node = node;
    channel.path = path;
    channel.interpolation = Interpolation::kLinear;
    const int components = ComponentCount(path);
    for (size_t k = 0; k < sorted.size(); ++k) {
      const float t = static_cast<float>(sorted[k].first);
      if (!channel.times.empty() && t <= channel.times.back()) {
        channel.values.resize(channel.values.size() - components);  // the later key wins
        channel.times.pop_back();
      }
      channel.times.push_back(t);
      channel.values.insert(channel.values.end(), sorted[k].second.begin(), sorted[k].second.begin() + components);
    }
    animation->channels.push_back(std::move(channel));
    return true;
  }

  Status AddAnimations() {
    std::set<int32_t> animated;
    for (unsigned a = 0; a < source_.mNumAnimations; ++a) {
      const aiAnimation* clip = source_.mAnimations[a];
      if (clip == nullptr) continue;
      Animation animation;
      animation.name = clip->mName.length > 0 ? clip->mName.C_Str() : "animation " + std::to_string(a);
      const std::string object = "animation '" + animation.name + "'";
      const double ticks = clip->mTicksPerSecond > 0 && std::isfinite(clip->mTicksPerSecond) ? clip->mTicksPerSecond : 25.0;
      for (unsigned c = 0; c < clip->mNumChannels; ++c) {
        const aiNodeAnim* channel = clip->mChannels[c];
        if (channel == nullptr) continue;
        const auto node = node_by_name_.find(channel->mNodeName.C_Str());
        if (node == node_by_name_.end()) {
          host_.Warn(file_, object, "channel for '" + std::string(channel->mNodeName.C_Str()) + "' names no node; dropped");
          continue;
        }
        const bool finite =
            AddTrack(channel->mPositionKeys, channel->mNumPositionKeys, ticks, AnimationPath::kTranslation, node->second,
                     [](const aiVector3D& v) { return std::array<float, 4>{v.x, v.y, v.z, 0}; }, &animation) &&
            AddTrack(channel->mRotationKeys, channel->mNumRotationKeys, ticks, AnimationPath::kRotation, node->second,
                     [](const aiQuaternion& q) {
                       const float length = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w);
                       return std::array<float, 4>{q.x / length, q.y / length, q.z / length, q.w / length};
                     },
                     &animation) &&
            AddTrack(channel->mScalingKeys, channel->mNumScalingKeys, ticks, AnimationPath::kScale, node->second,
                     [](const aiVector3D& v) { return std::array<float, 4>{v.x, v.y, v.z, 0}; }, &animation);
        if (!finite) {
          return InvalidInput(file_, object, "channel for '" + std::string(channel->mNodeName.C_Str()) + "' has a non-finite key");
        }
        animated.insert(node->second);
      }
      if (clip->mNumMeshChannels > 0 || clip->mNumMorphMeshChannels > 0) dropped_attributes_.insert("mesh and morph animation");
      if (animation.channels.empty()) {
        host_.Warn(file_, object, "moves no node; dropped");
        continue;
      }
      if (animation.duration_s() == 0 && HoldsTheRestPose(animation)) {
        // (SMD and MDL files store their reference pose as a one-frame clip)
        host_.Warn(file_, object, "holds one instant, the rest pose; dropped");
        continue;
      }
      float start = 0;
      for (const Channel& channel : animation.channels) start = std::min(start, channel.times.front());
      if (start < 0) {
        for (Channel& channel : animation.channels) {
          for (float& t : channel.times) t -= start;
        }
        host_.Warn(file_, object, "starts before 0 s; shifted to start at 0");
      }
      scene_.animations.push_back(std::move(animation));
    }
    for (const int32_t n : animated) {
      Node& node = scene_.nodes[static_cast<size_t>(n)];
      if (!node.matrix) continue;
      ToTrs(FromMatrix4(*node.matrix), &node);
      host_.Warn(file_, "node '" + node.name + "'", "is animated but its rest transform has shear; the shear is dropped");
    }
    return Status::Ok();
  }

  // Whether the clip leaves every vertex where the rest pose puts it.
  bool HoldsTheRestPose(const Animation& animation) {
    if (rest_vertices_.empty()) rest_vertices_ = PosedVertices(scene_, PoseWorldMatrices(scene_, nullptr, 0));
    const std::vector<Float3>& rest = rest_vertices_;
    const std::vector<Float3> posed = PosedVertices(scene_, PoseWorldMatrices(scene_, &animation, 0));
    const double tolerance = 1e-7 * BoundsDiagonal(rest);
    for (size_t v = 0; v < rest.size(); ++v) {
      for (int k = 0; k < 3; ++k) {
        if (!(std::fabs(rest[v][k] - posed[v][k]) <= tolerance)) return false;
      }
    }
    return true;
  }

  void ReportDropped() {
    if (dropped_meshes_ > 0) {
      host_.Warn(file_, "scene", std::to_string(dropped_meshes_) + " meshes of points or lines only; dropped");
    }
    for (const std::string& what : dropped_attributes_) host_.Warn(file_, "scene", what + " not carried through");
  }

  const aiScene& source_;
  const std::string file_;
  const std::string folder_;
  const uint64_t max_bytes_;
  plugin::Host& host_;
  Scene scene_;
  std::vector<const aiNode*> ai_nodes_;  // per scene node; nullptr for nodes added here
  std::map<std::string, int32_t> node_by_name_;
  std::map<std::pair<size_t, int32_t>, size_t> skin_joint_;  // (skin, node) -> joint index
  std::map<std::pair<unsigned, bool>, int32_t> materials_;
  std::map<std::string, int32_t> textures_;
  std::set<std::string> dropped_attributes_;
  size_t dropped_meshes_ = 0;
  int32_t shared_skin_ = -1;
  std::vector<Float3> rest_vertices_;  // the rest pose, once a clip needs comparing with it
};

}  // namespace

StatusOr<Scene> ImportWithAssimp(const std::string& path, uint64_t max_bytes, plugin::Host& host) {
  Assimp::Importer importer;
  auto* io = new FolderIOSystem(ParentFolder(path), max_bytes);
  importer.SetIOHandler(io);  // the importer owns it
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  importer.SetPropertyBool(AI_CONFIG_IMPORT_FBX_PRESERVE_PIVOTS, false);
  importer.SetPropertyBool(AI_CONFIG_IMPORT_NO_SKELETON_MESHES, true);
  importer.SetPropertyBool(AI_CONFIG_IMPORT_FBX_READ_CAMERAS, false);
  importer.SetPropertyBool(AI_CONFIG_IMPORT_FBX_READ_LIGHTS, false);
  const unsigned flags = aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_SortByPType |
                         aiProcess_ValidateDataStructure | aiProcess_FindInvalidData;
  const aiScene* scene = importer.ReadFile(path, flags);
  if (scene == nullptr) {
    std::string reason = io->refusal().empty() ? importer.GetErrorString() : io->refusal();
    for (char& c : reason) {
      if (c == '\n' || c == '\r') c = ' ';
    }
    while (!reason.empty() && reason.back() == ' ') reason.pop_back();
    return InvalidInput(path, "", "Assimp cannot read it: " + (reason.empty() ? std::string("unknown error") : reason));
  }
  if (!io->refusal().empty()) host.Warn(path, "", io->refusal());
  return SceneBuilder(*scene, path, max_bytes, host).Build();
}

int ImportHelperMain(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s FILE MAX_INPUT_BYTES (run by rigcook's Assimp reader plugin)\n", argv[0]);
    return 2;
  }
  const std::string path = argv[1];
  const uint64_t max_bytes = std::strtoull(argv[2], nullptr, 10);
  return RunImportHelper([&](plugin::Host& host) { return ImportWithAssimp(path, max_bytes, host); });
}

}  // namespace rigcook::assimp
