// gltf_buffer_writer.h: appends typed arrays to a tinygltf::Model's first
// buffer as bufferViews with accessors. Internal to the procedural generators.
#pragma once

#include <tiny_gltf.h>

#include <algorithm>
#include <cstring>
#include <vector>

namespace rigcook::procedural {

// Appends typed arrays to the model's only buffer, one 4-byte-aligned buffer view
// and one accessor each. Assumes a little-endian host, as glTF data is.
class BufferWriter {
 public:
  explicit BufferWriter(tinygltf::Model& model) : model_(model) {
    if (model_.buffers.empty()) model_.buffers.emplace_back();
  }

  // `components` holds count * components-of-type values; target is
  // TINYGLTF_TARGET_ARRAY_BUFFER, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER or 0.
  template <typename Component>
  int AddAccessor(const std::vector<Component>& components, int component_type, int type,
                  int target) {
    std::vector<unsigned char>& bytes = model_.buffers[0].data;
    bytes.resize((bytes.size() + 3) / 4 * 4, 0);
    tinygltf::BufferView view;
    view.buffer = 0;
    view.byteOffset = bytes.size();
    view.byteLength = components.size() * sizeof(Component);
    view.target = target;
    bytes.resize(view.byteOffset + view.byteLength);
    std::memcpy(bytes.data() + view.byteOffset, components.data(), view.byteLength);
    model_.bufferViews.push_back(view);

    tinygltf::Accessor accessor;
    accessor.bufferView = static_cast<int>(model_.bufferViews.size()) - 1;
    accessor.componentType = component_type;
    accessor.type = type;
    accessor.count =
        components.size() /
        static_cast<size_t>(tinygltf::GetNumComponentsInType(static_cast<uint32_t>(type)));
    model_.accessors.push_back(accessor);
    return static_cast<int>(model_.accessors.size()) - 1;
  }

  // A FLOAT accessor; with_bounds adds min and max (required for POSITION and
  // animation inputs), computed from the stored float values so they match exactly.
  int AddFloats(const std::vector<float>& components, int type, int target, bool with_bounds) {
    const int index = AddAccessor(components, TINYGLTF_COMPONENT_TYPE_FLOAT, type, target);
    if (with_bounds) {
      tinygltf::Accessor& accessor = model_.accessors[index];
      const size_t width = components.size() / accessor.count;
      accessor.minValues.assign(components.begin(), components.begin() + width);
      accessor.maxValues = accessor.minValues;
      for (size_t i = width; i < components.size(); ++i) {
        accessor.minValues[i % width] =
            std::min(accessor.minValues[i % width], double{components[i]});
        accessor.maxValues[i % width] =
            std::max(accessor.maxValues[i % width], double{components[i]});
      }
    }
    return index;
  }

 private:
  tinygltf::Model& model_;
};

// One animated property of one joint, as the generators build it.
struct ChannelKeys {
  int joint;                  // skin order
  const char* path;           // "translation", "rotation" or "scale"
  const char* interpolation;  // "LINEAR", "STEP" or "CUBICSPLINE"
  std::vector<float> times_s;
  std::vector<float> values;  // 3 or 4 per key; CUBICSPLINE: in-tangent, value, out-tangent
};

// Adds an animation of the given channels; joint j is node first_joint_node + j.
inline void AddAnimation(const char* name, const std::vector<ChannelKeys>& channels, int first_joint_node,
                         BufferWriter& buffer, tinygltf::Model& model) {
  tinygltf::Animation animation;
  animation.name = name;
  for (const ChannelKeys& keys : channels) {
    tinygltf::AnimationSampler sampler;
    sampler.interpolation = keys.interpolation;
    sampler.input = buffer.AddFloats(keys.times_s, TINYGLTF_TYPE_SCALAR, 0, true);
    const bool rotation = std::strcmp(keys.path, "rotation") == 0;
    sampler.output =
        buffer.AddFloats(keys.values, rotation ? TINYGLTF_TYPE_VEC4 : TINYGLTF_TYPE_VEC3, 0, false);
    tinygltf::AnimationChannel channel;
    channel.sampler = static_cast<int>(animation.samplers.size());
    channel.target_node = first_joint_node + keys.joint;
    channel.target_path = keys.path;
    animation.samplers.push_back(std::move(sampler));
    animation.channels.push_back(std::move(channel));
  }
  model.animations.push_back(std::move(animation));
}

}  // namespace rigcook::procedural
