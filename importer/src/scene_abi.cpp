// Scene <-> rc_scene conversion for the plugin boundary.
#include "rigcook/scene_abi.h"

#include <cstring>

namespace rigcook {
namespace {

template <typename T>
const T* DataOrNull(const std::vector<T>& values) {
  return values.empty() ? nullptr : values.data();
}

const float* FloatsOrNull(const void* data, size_t count) {
  return count == 0 ? nullptr : static_cast<const float*>(data);
}

std::string CopyString(const char* text) { return text ? std::string(text) : std::string(); }

// Copies count items of T from an untrusted pointer; a NULL pointer with a
// non-zero count is an error.
template <typename T>
Status CopyArray(const void* data, uint64_t count, const char* what, std::vector<T>* out) {
  out->clear();
  if (count == 0) return Status::Ok();
  if (data == nullptr) {
    return Internal(std::string("plugin scene: ") + what + " is NULL with a non-zero count");
  }
  out->resize(count);
  std::memcpy(out->data(), data, count * sizeof(T));
  return Status::Ok();
}

}  // namespace

SceneView::SceneView(const Scene& scene) {
  nodes_.reserve(scene.nodes.size());
  for (const Node& node : scene.nodes) {
    rc_node out = {};
    out.name = node.name.c_str();
    out.parent = node.parent;
    out.mesh = node.mesh;
    out.skin = node.skin;
    out.has_matrix = node.matrix ? 1u : 0u;
    std::memcpy(out.translation, node.translation.data(), sizeof(out.translation));
    std::memcpy(out.rotation, node.rotation.data(), sizeof(out.rotation));
    std::memcpy(out.scale, node.scale.data(), sizeof(out.scale));
    const Matrix4& matrix = node.matrix ? *node.matrix : kIdentityMatrix;
    std::memcpy(out.matrix, matrix.data(), sizeof(out.matrix));
    nodes_.push_back(out);
  }
  primitives_.resize(scene.meshes.size());
  meshes_.reserve(scene.meshes.size());
  for (size_t m = 0; m < scene.meshes.size(); ++m) {
    const Mesh& mesh = scene.meshes[m];
    for (const Primitive& primitive : mesh.primitives) {
      rc_primitive out = {};
      out.vertex_count = primitive.positions.size();
      out.positions = FloatsOrNull(primitive.positions.data(), primitive.positions.size());
      out.normals = FloatsOrNull(primitive.normals.data(), primitive.normals.size());
      out.texcoords = FloatsOrNull(primitive.texcoords.data(), primitive.texcoords.size());
      out.joints = primitive.joints.empty() ? nullptr : primitive.joints.front().data();
      out.weights = FloatsOrNull(primitive.weights.data(), primitive.weights.size());
      out.index_count = primitive.indices.size();
      out.indices = DataOrNull(primitive.indices);
      out.material = primitive.material;
      primitives_[m].push_back(out);
    }
    meshes_.push_back({mesh.name.c_str(), static_cast<uint32_t>(primitives_[m].size()),
                       DataOrNull(primitives_[m])});
  }
  for (const Skin& skin : scene.skins) {
    skins_.push_back({skin.name.c_str(), skin.skeleton, static_cast<uint32_t>(skin.joints.size()),
                      DataOrNull(skin.joints),
                      FloatsOrNull(skin.inverse_bind_matrices.data(),
                                   skin.inverse_bind_matrices.size())});
  }
  channels_.resize(scene.animations.size());
  for (size_t a = 0; a < scene.animations.size(); ++a) {
    const Animation& animation = scene.animations[a];
    for (const Channel& channel : animation.channels) {
      channels_[a].push_back({channel.node, static_cast<int32_t>(channel.path),
                              static_cast<int32_t>(channel.interpolation), channel.times.size(),
                              DataOrNull(channel.times), channel.values.size(),
                              DataOrNull(channel.values)});
    }
    animations_.push_back({animation.name.c_str(), static_cast<uint32_t>(channels_[a].size()),
                           DataOrNull(channels_[a])});
  }
  for (const Material& material : scene.materials) {
    materials_.push_back({material.name.c_str(), material.json.c_str()});
  }
  for (const Texture& texture : scene.textures) textures_.push_back({texture.json.c_str()});
  for (const Sampler& sampler : scene.samplers) samplers_.push_back({sampler.json.c_str()});
  for (const Image& image : scene.images) {
    images_.push_back({image.name.c_str(), image.mime_type.c_str(), image.bytes.size(),
                       DataOrNull(image.bytes)});
  }

  view_.node_count = static_cast<uint32_t>(nodes_.size());
  view_.nodes = DataOrNull(nodes_);
  view_.root_count = static_cast<uint32_t>(scene.roots.size());
  view_.roots = DataOrNull(scene.roots);
  view_.mesh_count = static_cast<uint32_t>(meshes_.size());
  view_.meshes = DataOrNull(meshes_);
  view_.skin_count = static_cast<uint32_t>(skins_.size());
  view_.skins = DataOrNull(skins_);
  view_.animation_count = static_cast<uint32_t>(animations_.size());
  view_.animations = DataOrNull(animations_);
  view_.material_count = static_cast<uint32_t>(materials_.size());
  view_.materials = DataOrNull(materials_);
  view_.texture_count = static_cast<uint32_t>(textures_.size());
  view_.textures = DataOrNull(textures_);
  view_.sampler_count = static_cast<uint32_t>(samplers_.size());
  view_.samplers = DataOrNull(samplers_);
  view_.image_count = static_cast<uint32_t>(images_.size());
  view_.images = DataOrNull(images_);
  view_.source = {scene.source.path.c_str(), scene.source.format.c_str(), scene.source.file_bytes,
                  scene.source.draco_compressed ? 1u : 0u};
}

StatusOr<Scene> SceneFromView(const rc_scene& view) {
  Scene scene;
  auto check = [](const void* data, uint64_t count, const char* what) -> Status {
    if (count != 0 && data == nullptr) {
      return Internal(std::string("plugin scene: ") + what + " is NULL with a non-zero count");
    }
    return Status::Ok();
  };
  RIGCOOK_RETURN_IF_ERROR(check(view.nodes, view.node_count, "nodes"));
  scene.nodes.resize(view.node_count);
  for (uint32_t i = 0; i < view.node_count; ++i) {
    const rc_node& in = view.nodes[i];
    Node& node = scene.nodes[i];
    node.name = CopyString(in.name);
    node.parent = in.parent;
    node.mesh = in.mesh;
    node.skin = in.skin;
    std::memcpy(node.translation.data(), in.translation, sizeof(in.translation));
    std::memcpy(node.rotation.data(), in.rotation, sizeof(in.rotation));
    std::memcpy(node.scale.data(), in.scale, sizeof(in.scale));
    if (in.has_matrix) {
      Matrix4 matrix;
      std::memcpy(matrix.data(), in.matrix, sizeof(in.matrix));
      node.matrix = matrix;
    }
  }
  RIGCOOK_RETURN_IF_ERROR(CopyArray(view.roots, view.root_count, "roots", &scene.roots));

  RIGCOOK_RETURN_IF_ERROR(check(view.meshes, view.mesh_count, "meshes"));
  scene.meshes.resize(view.mesh_count);
  for (uint32_t m = 0; m < view.mesh_count; ++m) {
    const rc_mesh& in = view.meshes[m];
    Mesh& mesh = scene.meshes[m];
    mesh.name = CopyString(in.name);
    RIGCOOK_RETURN_IF_ERROR(check(in.primitives, in.primitive_count, "primitives"));
    mesh.primitives.resize(in.primitive_count);
    for (uint32_t p = 0; p < in.primitive_count; ++p) {
      const rc_primitive& source = in.primitives[p];
      Primitive& primitive = mesh.primitives[p];
      const uint64_t v = source.vertex_count;
      RIGCOOK_RETURN_IF_ERROR(CopyArray(source.positions, v, "positions", &primitive.positions));
      RIGCOOK_RETURN_IF_ERROR(
          CopyArray(source.normals, source.normals ? v : 0, "normals", &primitive.normals));
      RIGCOOK_RETURN_IF_ERROR(CopyArray(source.texcoords, source.texcoords ? v : 0, "texcoords",
                                        &primitive.texcoords));
      RIGCOOK_RETURN_IF_ERROR(
          CopyArray(source.joints, source.joints ? v : 0, "joints", &primitive.joints));
      RIGCOOK_RETURN_IF_ERROR(
          CopyArray(source.weights, source.weights ? v : 0, "weights", &primitive.weights));
      RIGCOOK_RETURN_IF_ERROR(
          CopyArray(source.indices, source.index_count, "indices", &primitive.indices));
      primitive.material = source.material;
    }
  }

  RIGCOOK_RETURN_IF_ERROR(check(view.skins, view.skin_count, "skins"));
  scene.skins.resize(view.skin_count);
  for (uint32_t s = 0; s < view.skin_count; ++s) {
    const rc_skin& in = view.skins[s];
    Skin& skin = scene.skins[s];
    skin.name = CopyString(in.name);
    skin.skeleton = in.skeleton;
    RIGCOOK_RETURN_IF_ERROR(CopyArray(in.joints, in.joint_count, "skin joints", &skin.joints));
    RIGCOOK_RETURN_IF_ERROR(CopyArray(in.inverse_bind_matrices, in.joint_count,
                                      "inverse bind matrices", &skin.inverse_bind_matrices));
  }

  RIGCOOK_RETURN_IF_ERROR(check(view.animations, view.animation_count, "animations"));
  scene.animations.resize(view.animation_count);
  for (uint32_t a = 0; a < view.animation_count; ++a) {
    const rc_animation& in = view.animations[a];
    Animation& animation = scene.animations[a];
    animation.name = CopyString(in.name);
    RIGCOOK_RETURN_IF_ERROR(check(in.channels, in.channel_count, "channels"));
    animation.channels.resize(in.channel_count);
    for (uint32_t c = 0; c < in.channel_count; ++c) {
      const rc_channel& source = in.channels[c];
      Channel& channel = animation.channels[c];
      channel.node = source.node;
      if (source.path < RC_PATH_TRANSLATION || source.path > RC_PATH_SCALE ||
          source.interpolation < RC_INTERPOLATION_LINEAR ||
          source.interpolation > RC_INTERPOLATION_CUBICSPLINE) {
        return Internal("plugin scene: animation channel has an unknown path or interpolation");
      }
      channel.path = static_cast<AnimationPath>(source.path);
      channel.interpolation = static_cast<Interpolation>(source.interpolation);
      RIGCOOK_RETURN_IF_ERROR(CopyArray(source.times, source.key_count, "times", &channel.times));
      RIGCOOK_RETURN_IF_ERROR(
          CopyArray(source.values, source.value_count, "values", &channel.values));
    }
  }

  RIGCOOK_RETURN_IF_ERROR(check(view.materials, view.material_count, "materials"));
  for (uint32_t i = 0; i < view.material_count; ++i) {
    scene.materials.push_back(
        {CopyString(view.materials[i].name), CopyString(view.materials[i].json)});
  }
  RIGCOOK_RETURN_IF_ERROR(check(view.textures, view.texture_count, "textures"));
  for (uint32_t i = 0; i < view.texture_count; ++i) {
    scene.textures.push_back({CopyString(view.textures[i].json)});
  }
  RIGCOOK_RETURN_IF_ERROR(check(view.samplers, view.sampler_count, "samplers"));
  for (uint32_t i = 0; i < view.sampler_count; ++i) {
    scene.samplers.push_back({CopyString(view.samplers[i].json)});
  }
  RIGCOOK_RETURN_IF_ERROR(check(view.images, view.image_count, "images"));
  for (uint32_t i = 0; i < view.image_count; ++i) {
    const rc_image& in = view.images[i];
    Image image;
    image.name = CopyString(in.name);
    image.mime_type = CopyString(in.mime_type);
    RIGCOOK_RETURN_IF_ERROR(CopyArray(in.bytes, in.byte_count, "image bytes", &image.bytes));
    scene.images.push_back(std::move(image));
  }
  scene.source.path = CopyString(view.source.path);
  scene.source.format = CopyString(view.source.format);
  scene.source.file_bytes = view.source.file_bytes;
  scene.source.draco_compressed = view.source.draco_compressed != 0;
  return scene;
}

rc_status_code ToStatusCode(StatusCode code) {
  switch (code) {
    case StatusCode::kOk: return RC_OK;
    case StatusCode::kInvalidArgument: return RC_INVALID_ARGUMENT;
    case StatusCode::kInvalidInput: return RC_INVALID_INPUT;
    case StatusCode::kNotFound: return RC_NOT_FOUND;
    case StatusCode::kIoError: return RC_IO_ERROR;
    case StatusCode::kUnsupported: return RC_UNSUPPORTED;
    case StatusCode::kInternal: return RC_INTERNAL_ERROR;
  }
  return RC_INTERNAL_ERROR;
}

StatusCode FromStatusCode(int32_t code) {
  switch (code) {
    case RC_OK: return StatusCode::kOk;
    case RC_INVALID_ARGUMENT: return StatusCode::kInvalidArgument;
    case RC_INVALID_INPUT: return StatusCode::kInvalidInput;
    case RC_NOT_FOUND: return StatusCode::kNotFound;
    case RC_IO_ERROR: return StatusCode::kIoError;
    case RC_UNSUPPORTED: return StatusCode::kUnsupported;
    default: return StatusCode::kInternal;
  }
}

}  // namespace rigcook
