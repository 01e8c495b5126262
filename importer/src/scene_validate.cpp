// Scene::Validate(): every rule stated in rigcook/scene.h, with messages that
// name the object that breaks it.
#include <cmath>
#include <set>
#include <string>

#include "rigcook/scene.h"

namespace rigcook {
namespace {

bool InRange(int32_t index, size_t count) {
  return index >= 0 && static_cast<size_t>(index) < count;
}

template <size_t N>
bool AllFinite(const std::array<float, N>& values) {
  for (float value : values) {
    if (!std::isfinite(value)) return false;
  }
  return true;
}

std::string Named(const std::string& kind, size_t index, const std::string& name) {
  std::string text = kind + " " + std::to_string(index);
  if (!name.empty()) text += " '" + name + "'";
  return text;
}

class Validator {
 public:
  explicit Validator(const Scene& scene) : scene_(scene), file_(scene.source.path) {}

  Status Run() {
    RIGCOOK_RETURN_IF_ERROR(CheckNodes());
    RIGCOOK_RETURN_IF_ERROR(CheckRoots());
    for (size_t i = 0; i < scene_.meshes.size(); ++i) RIGCOOK_RETURN_IF_ERROR(CheckMesh(i));
    for (size_t i = 0; i < scene_.skins.size(); ++i) RIGCOOK_RETURN_IF_ERROR(CheckSkin(i));
    RIGCOOK_RETURN_IF_ERROR(CheckSkinnedMeshJoints());
    for (size_t i = 0; i < scene_.animations.size(); ++i) {
      RIGCOOK_RETURN_IF_ERROR(CheckAnimation(i));
    }
    for (size_t i = 0; i < scene_.materials.size(); ++i) {
      if (scene_.materials[i].json.empty()) {
        return Error(Named("material", i, scene_.materials[i].name), "has no JSON object");
      }
    }
    return Status::Ok();
  }

 private:
  Status Error(const std::string& object, const std::string& what) const {
    return InvalidInput(file_, object, what);
  }

  Status CheckNodes() const {
    const size_t count = scene_.nodes.size();
    for (size_t i = 0; i < count; ++i) {
      const Node& node = scene_.nodes[i];
      const std::string object = Named("node", i, node.name);
      if (node.parent != -1 && !InRange(node.parent, count)) {
        return Error(object, "parent " + std::to_string(node.parent) + " is out of range");
      }
      if (node.parent == static_cast<int32_t>(i)) return Error(object, "is its own parent");
      if (node.mesh != -1 && !InRange(node.mesh, scene_.meshes.size())) {
        return Error(object, "mesh " + std::to_string(node.mesh) + " is out of range");
      }
      if (node.skin != -1) {
        if (!InRange(node.skin, scene_.skins.size())) {
          return Error(object, "skin " + std::to_string(node.skin) + " is out of range");
        }
        if (node.mesh == -1) return Error(object, "has a skin but no mesh");
      }
      if (node.matrix) {
        if (!AllFinite(*node.matrix)) return Error(object, "matrix is not finite");
      } else {
        if (!AllFinite(node.translation) || !AllFinite(node.rotation) || !AllFinite(node.scale)) {
          return Error(object, "transform is not finite");
        }
        const Float4& q = node.rotation;
        const float length = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
        if (std::fabs(length - 1.0f) > 1e-3f) {
          return Error(object, "rotation is not a unit quaternion (length " +
                                   std::to_string(length) + ")");
        }
      }
    }
    // A walk up from any node must end within `count` steps.
    for (size_t i = 0; i < count; ++i) {
      int32_t node = static_cast<int32_t>(i);
      size_t steps = 0;
      while (node != -1) {
        node = scene_.nodes[node].parent;
        if (++steps > count) {
          return Error(Named("node", i, scene_.nodes[i].name), "is part of a parent cycle");
        }
      }
    }
    return Status::Ok();
  }

  Status CheckRoots() const {
    std::set<int32_t> seen;
    for (int32_t root : scene_.roots) {
      if (!InRange(root, scene_.nodes.size())) {
        return Error("scene", "root node " + std::to_string(root) + " is out of range");
      }
      if (scene_.nodes[root].parent != -1) {
        return Error(Named("node", root, scene_.nodes[root].name),
                     "is listed as a scene root but has a parent");
      }
      if (!seen.insert(root).second) {
        return Error("scene", "root node " + std::to_string(root) + " is listed twice");
      }
    }
    return Status::Ok();
  }

  Status CheckMesh(size_t mesh_index) const {
    const Mesh& mesh = scene_.meshes[mesh_index];
    for (size_t p = 0; p < mesh.primitives.size(); ++p) {
      const Primitive& primitive = mesh.primitives[p];
      const std::string object =
          Named("mesh", mesh_index, mesh.name) + " primitive " + std::to_string(p);
      const size_t vertices = primitive.vertex_count();
      if (vertices == 0) return Error(object, "has no vertices");
      if (vertices > UINT32_MAX) return Error(object, "has more than 2^32 vertices");
      auto sized = [&](size_t size, const char* what) -> Status {
        if (size != 0 && size != vertices) {
          return Error(object, std::string(what) + " has " + std::to_string(size) +
                                   " entries for " + std::to_string(vertices) + " vertices");
        }
        return Status::Ok();
      };
      RIGCOOK_RETURN_IF_ERROR(sized(primitive.normals.size(), "NORMAL"));
      RIGCOOK_RETURN_IF_ERROR(sized(primitive.texcoords.size(), "TEXCOORD_0"));
      RIGCOOK_RETURN_IF_ERROR(sized(primitive.joints.size(), "JOINTS_0"));
      if (primitive.weights.size() != primitive.joints.size()) {
        return Error(object, "WEIGHTS_0 and JOINTS_0 differ in length");
      }
      if (primitive.indices.empty() || primitive.indices.size() % 3 != 0) {
        return Error(object, "index count " + std::to_string(primitive.indices.size()) +
                                 " is not a positive multiple of 3");
      }
      for (size_t i = 0; i < primitive.indices.size(); ++i) {
        if (primitive.indices[i] >= vertices) {
          return Error(object, "index " + std::to_string(i) + " (" +
                                   std::to_string(primitive.indices[i]) +
                                   ") is out of range for " + std::to_string(vertices) +
                                   " vertices");
        }
      }
      for (size_t v = 0; v < vertices; ++v) {
        if (!AllFinite(primitive.positions[v])) {
          return Error(object, "vertex " + std::to_string(v) + " position is not finite");
        }
        if (!primitive.normals.empty() && !AllFinite(primitive.normals[v])) {
          return Error(object, "vertex " + std::to_string(v) + " normal is not finite");
        }
        if (!primitive.texcoords.empty() && !AllFinite(primitive.texcoords[v])) {
          return Error(object, "vertex " + std::to_string(v) + " TEXCOORD_0 is not finite");
        }
        if (!primitive.weights.empty()) RIGCOOK_RETURN_IF_ERROR(CheckWeights(primitive, v, object));
      }
      if (primitive.material != -1 && !InRange(primitive.material, scene_.materials.size())) {
        return Error(object, "material " + std::to_string(primitive.material) + " is out of range");
      }
    }
    return Status::Ok();
  }

  Status CheckWeights(const Primitive& primitive, size_t v, const std::string& object) const {
    const Float4& weights = primitive.weights[v];
    float sum = 0.0f;
    for (float weight : weights) {
      if (!std::isfinite(weight) || weight < 0.0f) {
        return Error(object, "vertex " + std::to_string(v) + " has a negative or non-finite weight");
      }
      sum += weight;
    }
    if (std::fabs(sum - 1.0f) > 1e-3f) {
      return Error(object, "vertex " + std::to_string(v) + " weights sum to " +
                               std::to_string(sum) + ", not 1");
    }
    return Status::Ok();
  }

  Status CheckSkin(size_t skin_index) const {
    const Skin& skin = scene_.skins[skin_index];
    const std::string object = Named("skin", skin_index, skin.name);
    if (skin.joints.empty()) return Error(object, "has no joints");
    if (skin.joints.size() > 65535) return Error(object, "has more than 65535 joints");
    if (skin.inverse_bind_matrices.size() != skin.joints.size()) {
      return Error(object, std::to_string(skin.inverse_bind_matrices.size()) +
                               " inverse bind matrices for " + std::to_string(skin.joints.size()) +
                               " joints");
    }
    std::set<int32_t> seen;
    for (size_t j = 0; j < skin.joints.size(); ++j) {
      if (!InRange(skin.joints[j], scene_.nodes.size())) {
        return Error(object, "joint " + std::to_string(j) + " names node " +
                                 std::to_string(skin.joints[j]) + ", out of range");
      }
      if (!seen.insert(skin.joints[j]).second) {
        return Error(object, "node " + std::to_string(skin.joints[j]) + " is listed twice as a joint");
      }
      if (!AllFinite(skin.inverse_bind_matrices[j])) {
        return Error(object, "inverse bind matrix " + std::to_string(j) + " is not finite");
      }
    }
    if (skin.skeleton != -1 && !InRange(skin.skeleton, scene_.nodes.size())) {
      return Error(object, "skeleton node " + std::to_string(skin.skeleton) + " is out of range");
    }
    return Status::Ok();
  }

  Status CheckSkinnedMeshJoints() const {
    for (size_t n = 0; n < scene_.nodes.size(); ++n) {
      const Node& node = scene_.nodes[n];
      if (node.skin == -1) continue;
      const size_t joint_count = scene_.skins[node.skin].joints.size();
      const Mesh& mesh = scene_.meshes[node.mesh];
      for (size_t p = 0; p < mesh.primitives.size(); ++p) {
        const Primitive& primitive = mesh.primitives[p];
        for (size_t v = 0; v < primitive.joints.size(); ++v) {
          for (int k = 0; k < kMaxInfluences; ++k) {
            if (primitive.joints[v][k] >= joint_count && primitive.weights[v][k] > 0.0f) {
              return Error(Named("mesh", node.mesh, mesh.name) + " primitive " + std::to_string(p),
                           "vertex " + std::to_string(v) + " names joint " +
                               std::to_string(primitive.joints[v][k]) + " of skin " +
                               std::to_string(node.skin) + ", which has " +
                               std::to_string(joint_count));
            }
          }
        }
      }
    }
    return Status::Ok();
  }

  Status CheckAnimation(size_t animation_index) const {
    const Animation& animation = scene_.animations[animation_index];
    for (size_t c = 0; c < animation.channels.size(); ++c) {
      const Channel& channel = animation.channels[c];
      const std::string object =
          Named("animation", animation_index, animation.name) + " channel " + std::to_string(c);
      if (!InRange(channel.node, scene_.nodes.size())) {
        return Error(object, "target node " + std::to_string(channel.node) + " is out of range");
      }
      if (scene_.nodes[channel.node].matrix) {
        return Error(object, "animates node " + std::to_string(channel.node) +
                                 ", which has a matrix transform");
      }
      if (channel.times.empty()) return Error(object, "has no keys");
      for (size_t k = 0; k < channel.times.size(); ++k) {
        if (!std::isfinite(channel.times[k]) || channel.times[k] < 0.0f) {
          return Error(object, "key " + std::to_string(k) + " time is negative or not finite");
        }
        if (k > 0 && !(channel.times[k] > channel.times[k - 1])) {
          return Error(object, "key times are not strictly increasing at key " + std::to_string(k));
        }
      }
      if (channel.values.size() != channel.key_count() * channel.values_per_key()) {
        return Error(object, std::to_string(channel.values.size()) + " values for " +
                                 std::to_string(channel.key_count()) + " " +
                                 AnimationPathName(channel.path) + " keys");
      }
      for (float value : channel.values) {
        if (!std::isfinite(value)) return Error(object, "has a non-finite value");
      }
    }
    return Status::Ok();
  }

  const Scene& scene_;
  const std::string file_;
};

}  // namespace

Status Scene::Validate() const { return Validator(*this).Run(); }

}  // namespace rigcook
