#include "support/gltf_builder.h"

#include <algorithm>
#include <cstring>
#include <limits>

namespace rigcook::testing {

std::string Base64(const std::vector<uint8_t>& bytes) {
  static const char* alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (size_t i = 0; i < bytes.size(); i += 3) {
    uint32_t chunk = static_cast<uint32_t>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) chunk |= static_cast<uint32_t>(bytes[i + 1]) << 8;
    if (i + 2 < bytes.size()) chunk |= bytes[i + 2];
    out += alphabet[(chunk >> 18) & 63];
    out += alphabet[(chunk >> 12) & 63];
    out += i + 1 < bytes.size() ? alphabet[(chunk >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? alphabet[chunk & 63] : '=';
  }
  return out;
}

nlohmann::json TriangleGltf(const std::vector<float>& positions,
                            const std::vector<uint16_t>& indices) {
  std::vector<uint8_t> buffer(indices.size() * 2);
  std::memcpy(buffer.data(), indices.data(), buffer.size());
  while (buffer.size() % 4 != 0) buffer.push_back(0);
  const size_t position_offset = buffer.size();
  buffer.resize(position_offset + positions.size() * 4);
  std::memcpy(buffer.data() + position_offset, positions.data(), positions.size() * 4);

  std::vector<float> minimum(3, std::numeric_limits<float>::max());
  std::vector<float> maximum(3, -std::numeric_limits<float>::max());
  for (size_t i = 0; i < positions.size(); ++i) {
    minimum[i % 3] = std::min(minimum[i % 3], positions[i]);
    maximum[i % 3] = std::max(maximum[i % 3], positions[i]);
  }
  using nlohmann::json;
  return json{
      {"asset", {{"version", "2.0"}}},
      {"scene", 0},
      {"scenes", json::array({{{"nodes", {0}}}})},
      {"nodes", json::array({{{"mesh", 0}, {"name", "triangle"}}})},
      {"meshes", json::array({{{"primitives", json::array({{{"attributes", {{"POSITION", 1}}},
                                                            {"indices", 0}}})}}})},
      {"accessors", json::array({{{"bufferView", 0},
                                  {"componentType", 5123},
                                  {"count", indices.size()},
                                  {"type", "SCALAR"}},
                                 {{"bufferView", 1},
                                  {"componentType", 5126},
                                  {"count", positions.size() / 3},
                                  {"type", "VEC3"},
                                  {"min", minimum},
                                  {"max", maximum}}})},
      {"bufferViews", json::array({{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", indices.size() * 2}},
                                   {{"buffer", 0},
                                    {"byteOffset", position_offset},
                                    {"byteLength", positions.size() * 4}}})},
      {"buffers", json::array({{{"byteLength", buffer.size()},
                                {"uri", "data:application/octet-stream;base64," + Base64(buffer)}}})}};
}

nlohmann::json SingleTriangleGltf() {
  return TriangleGltf({0, 0, 0, 1, 0, 0, 0, 1, 0}, {0, 1, 2});
}

}  // namespace rigcook::testing
