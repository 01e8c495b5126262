// Decodes a KHR_draco_mesh_compression primitive into flat attribute arrays.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "rigcook/status.h"

namespace rigcook::gltf {

// One decoded attribute: point_count * components floats, point order.
struct DecodedAttribute {
  int components = 0;
  std::vector<float> values;
};

struct DecodedPrimitive {
  size_t point_count = 0;
  std::vector<uint32_t> indices;                       // 3 per face
  std::map<std::string, DecodedAttribute> attributes;  // by glTF semantic
};

// bytes: the extension's bufferView. attribute_ids: glTF semantic -> Draco unique
// id, from the extension's "attributes" object. components: the expected
// component count per semantic (from the glTF accessor types). Integer
// attributes (JOINTS_n) come out as exact floats.
StatusOr<DecodedPrimitive> DecodeDracoPrimitive(const uint8_t* bytes, size_t size,
                                                const std::map<std::string, int>& attribute_ids,
                                                const std::map<std::string, int>& components,
                                                const std::string& file,
                                                const std::string& object);

}  // namespace rigcook::gltf
