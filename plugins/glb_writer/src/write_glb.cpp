#include "write_glb.h"

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <exception>
#include <map>
#include <optional>
#include <set>
#include <thread>

#include <nlohmann/json.hpp>

#include "compact_clips.h"
#include "draco_encode.h"
#include "sanitize_materials.h"
#include "rigcook/file_io.h"
#include "rigcook/glb_container.h"

namespace rigcook::glb {
namespace {

using Json = nlohmann::json;

constexpr const char* kDracoExtension = "KHR_draco_mesh_compression";
constexpr int kFloat = 5126;
constexpr int kUnsignedByte = 5121;
constexpr int kShort = 5122;
constexpr int kUnsignedShort = 5123;
constexpr int kUnsignedInt = 5125;
constexpr int kArrayBuffer = 34962;
constexpr int kElementArrayBuffer = 34963;

// Each float as the double nearest its shortest decimal form, so that the JSON
// spells "0.1" rather than the float's exact binary value (0.100000001490116):
// the number a reader parses back rounds to the same float.
double ShortestDecimal(float value) {
  char text[32];
  const std::to_chars_result written = std::to_chars(text, text + sizeof(text), value);
  double shortest = static_cast<double>(value);
  std::from_chars(text, written.ptr, shortest);
  return shortest;
}

Json FloatArray(const float* values, size_t count) {
  Json array = Json::array();
  for (size_t i = 0; i < count; ++i) array.push_back(ShortestDecimal(values[i]));
  return array;
}

// Collects the names under every "extensions" object, at any depth.
void CollectExtensionNames(const Json& json, std::set<std::string>* names) {
  if (json.is_object()) {
    for (const auto& [key, value] : json.items()) {
      if (key == "extensions" && value.is_object()) {
        for (const auto& extension : value.items()) names->insert(extension.key());
      }
      CollectExtensionNames(value, names);
    }
  } else if (json.is_array()) {
    for (const Json& value : json) CollectExtensionNames(value, names);
  }
}

// The BIN chunk and the bufferViews into it, each 4-byte aligned.
class BinaryBuilder {
 public:
  // target: 0, or the GPU buffer kind (vertex attributes or indices).
  int AddView(const void* data, size_t size, int target = 0) {
    while (bin_.size() % 4 != 0) bin_.push_back(0);
    Json view = {{"buffer", 0}, {"byteLength", size}};
    if (!bin_.empty()) view["byteOffset"] = bin_.size();  // 0 is glTF's default
    if (target != 0) view["target"] = target;
    const auto* bytes = static_cast<const uint8_t*>(data);
    bin_.insert(bin_.end(), bytes, bytes + size);
    views_.push_back(std::move(view));
    return static_cast<int>(views_.size() - 1);
  }

  std::vector<uint8_t>& bin() { return bin_; }
  Json& views() { return views_; }

 private:
  std::vector<uint8_t> bin_;
  Json views_ = Json::array();
};

class GlbBuilder {
 public:
  GlbBuilder(const Scene& scene, bool draco, const QuantizationBits& bits, const DracoSpeed& speed,
             const ClipOptions& clip_options, plugin::Host& host)
      : scene_(scene), draco_(draco), bits_(bits), speed_(speed), clip_options_(clip_options), host_(host) {}

  StatusOr<std::vector<uint8_t>> Build() {
    root_["asset"] = {{"version", "2.0"}, {"generator", std::string("rigcook ") + RIGCOOK_VERSION}};
    materials_ = SanitizeMaterials(scene_);
    for (const auto& [object, what] : materials_.repairs) host_.Warn(scene_.source.path, object, what);
    WriteNodes();
    // The clips are compacted (every skinned vertex posed at every key) while
    // the meshes are Draco-encoded: the two only read the scene, and what each
    // adds to the file is still added in the same order.
    // An exception on either side reaches the plugin boundary as it would
    // without the thread: the compaction's is carried back, and the thread is
    // joined however WriteMeshes leaves.
    std::optional<StatusOr<std::vector<CompactClip>>> clips;
    std::exception_ptr compact_failure;
    auto compact = [&] {
      try {
        clips.emplace(CompactClips(scene_, clip_options_));
      } catch (...) {
        compact_failure = std::current_exception();
      }
    };
    Status meshes = Status::Ok();
    if (!scene_.animations.empty() && std::thread::hardware_concurrency() > 1) {
      std::thread compacting(compact);
      struct Joined {
        std::thread& thread;
        ~Joined() { thread.join(); }
      } joined{compacting};
      meshes = WriteMeshes();
    } else {
      meshes = WriteMeshes();
      compact();
    }
    if (compact_failure) std::rethrow_exception(compact_failure);
    RIGCOOK_RETURN_IF_ERROR(meshes);
    WriteSkins();
    RIGCOOK_RETURN_IF_ERROR(WriteAnimations(std::move(*clips)));
    WriteMaterials();
    WriteImages();
    std::set<std::string> used = extensions_used_;
    if (draco_ && !scene_.meshes.empty()) {
      used.insert(kDracoExtension);
      root_["extensionsRequired"] = Json::array({kDracoExtension});
    }
    if (!used.empty()) root_["extensionsUsed"] = Json(std::vector<std::string>(used.begin(), used.end()));
    if (!accessors_.empty()) root_["accessors"] = accessors_;
    if (!binary_.views().empty()) root_["bufferViews"] = binary_.views();
    if (!binary_.bin().empty()) root_["buffers"] = Json::array({{{"byteLength", binary_.bin().size()}}});
    return AssembleGlb(root_.dump(), binary_.bin());
  }

 private:
  int AddAccessor(Json accessor) {
    accessors_.push_back(std::move(accessor));
    return static_cast<int>(accessors_.size() - 1);
  }

  // A float accessor over data stored in a view of its own.
  int AddFloatAccessor(const float* values, size_t count, int components, const char* type) {
    return AddAccessor({{"bufferView", binary_.AddView(values, count * components * sizeof(float))},
                        {"componentType", kFloat},
                        {"count", count},
                        {"type", type}});
  }

  void WriteNodes() {
    Json nodes = Json::array();
    for (size_t i = 0; i < scene_.nodes.size(); ++i) {
      const Node& node = scene_.nodes[i];
      Json out = Json::object();
      if (!node.name.empty()) out["name"] = node.name;
      Json children = Json::array();
      for (size_t c = 0; c < scene_.nodes.size(); ++c) {
        if (scene_.nodes[c].parent == static_cast<int32_t>(i)) children.push_back(c);
      }
      if (!children.empty()) out["children"] = children;
      if (node.matrix) {
        if (*node.matrix != kIdentityMatrix) out["matrix"] = FloatArray(node.matrix->data(), 16);
      } else {
        if (node.translation != Float3{0, 0, 0}) out["translation"] = FloatArray(node.translation.data(), 3);
        if (node.rotation != Float4{0, 0, 0, 1}) out["rotation"] = FloatArray(node.rotation.data(), 4);
        if (node.scale != Float3{1, 1, 1}) out["scale"] = FloatArray(node.scale.data(), 3);
      }
      if (node.mesh >= 0) out["mesh"] = node.mesh;
      if (node.skin >= 0) out["skin"] = node.skin;
      nodes.push_back(std::move(out));
    }
    Json roots = Json(scene_.roots);
    if (scene_.roots.empty()) {
      for (size_t i = 0; i < scene_.nodes.size(); ++i) {
        if (scene_.nodes[i].parent == -1) roots.push_back(i);
      }
    }
    // A mesh no node draws gets a root node of its own (glTF draws nothing else).
    std::vector<bool> drawn(scene_.meshes.size(), false);
    for (const Node& node : scene_.nodes) {
      if (node.mesh >= 0) drawn[static_cast<size_t>(node.mesh)] = true;
    }
    for (size_t m = 0; m < scene_.meshes.size(); ++m) {
      if (drawn[m]) continue;
      host_.Warn(scene_.source.path, "mesh " + std::to_string(m), "is drawn by no node; given a root node");
      roots.push_back(nodes.size());
      nodes.push_back({{"mesh", m}});
    }
    if (!nodes.empty()) root_["nodes"] = std::move(nodes);
    Json scene = Json::object();
    if (!roots.empty()) scene["nodes"] = roots;
    root_["scenes"] = Json::array({scene});
    root_["scene"] = 0;
  }

  // Joints of the skin each mesh is drawn with (65536 when none binds it).
  std::vector<size_t> JointCountPerMesh() const {
    std::vector<size_t> counts(scene_.meshes.size(), 65536);
    for (const Node& node : scene_.nodes) {
      if (node.mesh >= 0 && node.skin >= 0) {
        counts[node.mesh] = std::min(counts[node.mesh], scene_.skins[node.skin].joints.size());
      }
    }
    return counts;
  }

  Status WriteMeshes() {
    const std::vector<size_t> joint_counts = JointCountPerMesh();
    Json meshes = Json::array();
    for (size_t m = 0; m < scene_.meshes.size(); ++m) {
      const Mesh& mesh = scene_.meshes[m];
      Json primitives = Json::array();
      for (size_t p = 0; p < mesh.primitives.size(); ++p) {
        const std::string object = "mesh " + std::to_string(m) + " primitive " + std::to_string(p);
        if (!draco_) {
          primitives.push_back(PlainPrimitiveJson(mesh.primitives[p], joint_counts[m]));
          continue;
        }
        RIGCOOK_ASSIGN_OR_RETURN(
            EncodedPrimitive encoded,
            EncodePrimitive(mesh.primitives[p], joint_counts[m], bits_, speed_, object));
        primitives.push_back(PrimitiveJson(mesh.primitives[p], encoded));
      }
      Json out = {{"primitives", std::move(primitives)}};
      if (!mesh.name.empty()) out["name"] = mesh.name;
      meshes.push_back(std::move(out));
    }
    if (!meshes.empty()) root_["meshes"] = std::move(meshes);
    return Status::Ok();
  }

  Json PrimitiveJson(const Primitive& primitive, const EncodedPrimitive& encoded) {
    const size_t count = encoded.point_count;
    auto attribute = [&](int component_type, const char* type) {
      return AddAccessor({{"componentType", component_type}, {"count", count}, {"type", type}});
    };
    Json attributes = Json::object();
    attributes["POSITION"] = AddAccessor({{"componentType", kFloat},
                                          {"count", count},
                                          {"type", "VEC3"},
                                          {"min", FloatArray(encoded.position_min.data(), 3)},
                                          {"max", FloatArray(encoded.position_max.data(), 3)}});
    if (!primitive.normals.empty()) attributes["NORMAL"] = attribute(kFloat, "VEC3");
    if (!primitive.texcoords.empty()) attributes["TEXCOORD_0"] = attribute(kFloat, "VEC2");
    if (primitive.skinned()) {
      attributes["JOINTS_0"] = attribute(kUnsignedShort, "VEC4");
      attributes["WEIGHTS_0"] = attribute(kFloat, "VEC4");
    }
    const int indices = AddAccessor({{"componentType", count <= 65535 ? kUnsignedShort : kUnsignedInt},
                                     {"count", encoded.index_count},
                                     {"type", "SCALAR"}});
    Json draco_attributes = Json::object();
    for (const auto& [semantic, id] : encoded.attribute_ids) draco_attributes[semantic] = id;
    Json out = {{"attributes", std::move(attributes)},
                {"indices", indices},
                {"mode", 4},
                {"extensions",
                 {{kDracoExtension,
                   {{"bufferView", binary_.AddView(encoded.bytes.data(), encoded.bytes.size())},
                    {"attributes", std::move(draco_attributes)}}}}}};
    if (primitive.material >= 0) out["material"] = MaterialOf(primitive);
    return out;
  }

  // The primitive's material, or its copy without textures when the primitive
  // has no texture coordinates.
  int MaterialOf(const Primitive& primitive) const {
    const size_t material = static_cast<size_t>(primitive.material);
    return primitive.texcoords.empty() ? materials_.untextured[material] : primitive.material;
  }

  // A vertex-attribute accessor over a view of its own.
  template <typename T>
  int AddVertexAccessor(const std::vector<T>& values, int component_type, const char* type, int target = kArrayBuffer) {
    return AddAccessor({{"bufferView", binary_.AddView(values.data(), values.size() * sizeof(values[0]), target)},
                        {"componentType", component_type},
                        {"count", values.size()},
                        {"type", type}});
  }

  // The primitive as plain accessors (--compression none): floats for
  // positions, normals, texture coordinates and weights (renormalized), the
  // smallest unsigned type for joints and indices, a view per attribute.
  Json PlainPrimitiveJson(const Primitive& primitive, size_t joint_count) {
    Json attributes = Json::object();
    Float3 low = primitive.positions.front(), high = low;
    for (const Float3& p : primitive.positions) {
      for (int k = 0; k < 3; ++k) {
        low[k] = std::min(low[k], p[k]);
        high[k] = std::max(high[k], p[k]);
      }
    }
    attributes["POSITION"] = AddVertexAccessor(primitive.positions, kFloat, "VEC3");
    accessors_.back()["min"] = FloatArray(low.data(), 3);
    accessors_.back()["max"] = FloatArray(high.data(), 3);
    if (!primitive.normals.empty()) attributes["NORMAL"] = AddVertexAccessor(primitive.normals, kFloat, "VEC3");
    if (!primitive.texcoords.empty()) attributes["TEXCOORD_0"] = AddVertexAccessor(primitive.texcoords, kFloat, "VEC2");
    if (primitive.skinned()) {
      // Slots without weight name joint 0, as the validator expects.
      std::vector<Float4> weights(primitive.vertex_count());
      std::vector<Joints4> joints(primitive.vertex_count());
      for (size_t v = 0; v < weights.size(); ++v) {
        double total = 0;
        for (int k = 0; k < 4; ++k) total += std::max(0.0f, primitive.weights[v][k]);
        for (int k = 0; k < 4; ++k) {
          const float w = std::max(0.0f, primitive.weights[v][k]);
          weights[v][k] = total > 0 ? static_cast<float>(w / total) : (k == 0 ? 1.0f : 0.0f);
          joints[v][k] = weights[v][k] > 0 ? primitive.joints[v][k] : 0;
        }
      }
      if (joint_count <= 256) {
        std::vector<std::array<uint8_t, 4>> bytes(joints.size());
        for (size_t v = 0; v < joints.size(); ++v) {
          for (int k = 0; k < 4; ++k) bytes[v][k] = static_cast<uint8_t>(joints[v][k]);
        }
        attributes["JOINTS_0"] = AddVertexAccessor(bytes, kUnsignedByte, "VEC4");
      } else {
        attributes["JOINTS_0"] = AddVertexAccessor(joints, kUnsignedShort, "VEC4");
      }
      attributes["WEIGHTS_0"] = AddVertexAccessor(weights, kFloat, "VEC4");
    }
    int indices = 0;
    if (primitive.vertex_count() <= 65535) {
      const std::vector<uint16_t> shorts(primitive.indices.begin(), primitive.indices.end());
      indices = AddVertexAccessor(shorts, kUnsignedShort, "SCALAR", kElementArrayBuffer);
    } else {
      indices = AddVertexAccessor(primitive.indices, kUnsignedInt, "SCALAR", kElementArrayBuffer);
    }
    Json out = {{"attributes", std::move(attributes)}, {"indices", indices}, {"mode", 4}};
    if (primitive.material >= 0) out["material"] = MaterialOf(primitive);
    return out;
  }

  void WriteSkins() {
    Json skins = Json::array();
    for (const Skin& skin : scene_.skins) {
      Json out = {{"joints", skin.joints},
                  {"inverseBindMatrices",
                   AddFloatAccessor(skin.inverse_bind_matrices.front().data(),
                                    skin.inverse_bind_matrices.size(), 16, "MAT4")}};
      if (!skin.name.empty()) out["name"] = skin.name;
      if (skin.skeleton >= 0) out["skeleton"] = skin.skeleton;
      skins.push_back(std::move(out));
    }
    if (!skins.empty()) root_["skins"] = std::move(skins);
  }

  // Every clip compacted (see compact_clips.h), all of its keys in one buffer
  // view; tracks with the same key times share one input accessor.
  Status WriteAnimations(StatusOr<std::vector<CompactClip>> compacted) {
    RIGCOOK_ASSIGN_OR_RETURN(const std::vector<CompactClip> clips, std::move(compacted));
    // Every clip's keys go in one view, added last: its index is the next one.
    const int view = static_cast<int>(binary_.views().size());
    std::vector<uint8_t> bytes;
    auto add = [&](const void* data, size_t size, Json accessor) {
      while (bytes.size() % 4 != 0) bytes.push_back(0);
      accessor["bufferView"] = view;
      if (!bytes.empty()) accessor["byteOffset"] = bytes.size();  // 0 is glTF's default
      const auto* begin = static_cast<const uint8_t*>(data);
      bytes.insert(bytes.end(), begin, begin + size);
      return AddAccessor(std::move(accessor));
    };
    std::map<std::vector<float>, int> time_accessors;
    Json animations = Json::array();
    for (size_t a = 0; a < scene_.animations.size(); ++a) {
      const Animation& animation = scene_.animations[a];
      const CompactClip& clip = clips[a];
      Json samplers = Json::array();
      Json channels = Json::array();
      for (const CompactTrack& track : clip.tracks) {
        auto found = time_accessors.find(track.times);
        int input = 0;
        if (found != time_accessors.end()) {
          input = found->second;
        } else {
          const float first = track.times.front(), last = track.times.back();
          input = add(track.times.data(), track.times.size() * sizeof(float),
                      {{"componentType", kFloat}, {"count", track.times.size()}, {"type", "SCALAR"},
                       {"min", FloatArray(&first, 1)}, {"max", FloatArray(&last, 1)}});
          time_accessors.emplace(track.times, input);
        }
        const int components = ComponentCount(track.path);
        const char* type = components == 4 ? "VEC4" : "VEC3";
        int output = 0;
        if (track.short_rotation()) {
          output = add(track.short_values.data(), track.short_values.size() * sizeof(int16_t),
                       {{"componentType", kShort}, {"normalized", true},
                        {"count", track.short_values.size() / 4}, {"type", type}});
        } else {
          output = add(track.values.data(), track.values.size() * sizeof(float),
                       {{"componentType", kFloat}, {"count", track.values.size() / components}, {"type", type}});
        }
        Json sampler = {{"input", input}, {"output", output}};
        // LINEAR is glTF's default.
        if (track.interpolation != Interpolation::kLinear) sampler["interpolation"] = InterpolationName(track.interpolation);
        samplers.push_back(std::move(sampler));
        channels.push_back({{"sampler", samplers.size() - 1},
                            {"target", {{"node", track.node}, {"path", AnimationPathName(track.path)}}}});
      }
      const std::string object = "animation '" + animation.name + "'";
      if (channels.empty()) {
        host_.Warn(scene_.source.path, object, "has no channels; not written");
        continue;
      }
      if (clip_options_.max_error > 0.0) {
        char line[200];
        std::snprintf(line, sizeof(line), "%zu of %zu keys kept in %zu of %zu tracks, pose error %.2g of the diagonal (bound %.2g)",
                      clip.keys_after, clip.keys_before, clip.tracks.size(), clip.tracks_before, clip.max_error,
                      clip_options_.max_error);
        host_.Info(scene_.source.path, object, line);
      }
      Json out = {{"samplers", std::move(samplers)}, {"channels", std::move(channels)}};
      if (!animation.name.empty()) out["name"] = animation.name;
      animations.push_back(std::move(out));
    }
    if (!animations.empty()) root_["animations"] = std::move(animations);
    if (!bytes.empty()) binary_.AddView(bytes.data(), bytes.size());
    return Status::Ok();
  }

  void WriteMaterials() {
    const std::pair<const char*, const Json*> arrays[] = {
        {"materials", &materials_.materials}, {"textures", &materials_.textures}, {"samplers", &materials_.samplers}};
    for (const auto& [key, array] : arrays) {
      if (array->empty()) continue;
      CollectExtensionNames(*array, &extensions_used_);
      root_[key] = *array;
    }
  }

  void WriteImages() {
    Json images = Json::array();
    for (const Image& image : scene_.images) {
      Json out = {{"bufferView", binary_.AddView(image.bytes.data(), image.bytes.size())},
                  {"mimeType", image.mime_type.empty() ? "image/png" : image.mime_type}};
      if (!image.name.empty()) out["name"] = image.name;
      images.push_back(std::move(out));
    }
    if (!images.empty()) root_["images"] = std::move(images);
  }

  const Scene& scene_;
  const bool draco_;
  const QuantizationBits bits_;
  const DracoSpeed speed_;
  const ClipOptions clip_options_;
  plugin::Host& host_;
  Json root_ = Json::object();
  Json accessors_ = Json::array();
  BinaryBuilder binary_;
  std::set<std::string> extensions_used_;
  SanitizedMaterials materials_;
};

StatusOr<QuantizationBits> ParseBits(const plugin::Options& options) {
  QuantizationBits bits;
  RIGCOOK_ASSIGN_OR_RETURN(bits.position, plugin::IntegerOption(options, "draco.position_bits", 14, 1, 30));
  RIGCOOK_ASSIGN_OR_RETURN(bits.normal, plugin::IntegerOption(options, "draco.normal_bits", 10, 1, 30));
  RIGCOOK_ASSIGN_OR_RETURN(bits.texcoord, plugin::IntegerOption(options, "draco.texcoord_bits", 12, 1, 30));
  RIGCOOK_ASSIGN_OR_RETURN(bits.generic, plugin::IntegerOption(options, "draco.generic_bits", 12, 2, 30));
  return bits;
}

}  // namespace

StatusOr<std::vector<uint8_t>> EncodeGlb(const Scene& scene, const plugin::Options& options,
                                         plugin::Host& host) {
  RIGCOOK_RETURN_IF_ERROR(scene.Validate());
  RIGCOOK_ASSIGN_OR_RETURN(QuantizationBits bits, ParseBits(options));
  ClipOptions clip_options;
  RIGCOOK_ASSIGN_OR_RETURN(clip_options.max_error,
                           plugin::NumberOption(options, "clips.max_error", clip_options.max_error, 0.0, 0.1));
  DracoSpeed speed;
  RIGCOOK_ASSIGN_OR_RETURN(speed.decoding, plugin::IntegerOption(options, "draco.decode_speed", 0, 0, 10));
  const auto compression = options.find("compression");
  const std::string method = compression == options.end() ? "draco" : compression->second;
  if (method != "draco" && method != "none") {
    return InvalidArgument("writer option compression: \"" + method + "\" is not draco or none");
  }
  // Without Draco the file is meant for other tools: rotations stay floats.
  clip_options.short_rotations = method == "draco";
  return GlbBuilder(scene, method == "draco", bits, speed, clip_options, host).Build();
}

Status WriteGlb(const Scene& scene, const std::string& path, const plugin::Options& options,
                plugin::Host& host) {
  RIGCOOK_ASSIGN_OR_RETURN(std::vector<uint8_t> bytes, EncodeGlb(scene, options, host));
  return WriteFileBytes(path, bytes.data(), bytes.size());
}

}  // namespace rigcook::glb
