// Builds small glTF documents in code for reader tests: one triangle mesh with
// an embedded (data URI) buffer, as JSON that a test may then break on purpose.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace rigcook::testing {

std::string Base64(const std::vector<uint8_t>& bytes);

// A valid glTF with one mesh: positions (V*3 floats), uint16 indices, one node,
// one scene. The buffer holds indices then positions, both 4-byte aligned.
// Accessor 0 = indices, accessor 1 = POSITION; bufferView 0 = indices,
// bufferView 1 = positions.
nlohmann::json TriangleGltf(const std::vector<float>& positions,
                            const std::vector<uint16_t>& indices);

// A unit right triangle in the z = 0 plane.
nlohmann::json SingleTriangleGltf();

}  // namespace rigcook::testing
