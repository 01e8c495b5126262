// Reads glTF accessors out of a loaded tinygltf::Model with every range checked.
//
// Element data may be interleaved (byteStride), of any component type, normalized
// or not, and sparse. Bounds are checked against the real buffer sizes before
// anything is allocated, so a file that declares ten million elements over a
// kilobyte of data fails at once rather than allocating.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <tiny_gltf.h>

#include "rigcook/status.h"

namespace rigcook::gltf {

struct AccessorContext {
  const tinygltf::Model* model = nullptr;
  std::string file;                // for messages
  uint64_t max_virtual_elements = 0;  // bound for accessors with no bufferView
};

// Components per element of a tinygltf accessor type (SCALAR 1 ... MAT4 16), 0 if unknown.
int ComponentsOf(int accessor_type);

// Reads accessor `index` as floats, components_expected per element, applying
// the normalization rules of glTF 2.0 3.11 for normalized integer types.
// `purpose` names the use in messages ("mesh 0 primitive 1 POSITION").
Status ReadFloats(const AccessorContext& context, int index, int components_expected,
                  const std::string& purpose, std::vector<float>* out);

// Reads an integer accessor (indices, joints) as unsigned 32-bit values.
Status ReadUnsigned(const AccessorContext& context, int index, int components_expected,
                    const std::string& purpose, std::vector<uint32_t>* out);

// The element count an accessor declares, after checking the index is in range.
StatusOr<size_t> AccessorCount(const AccessorContext& context, int index,
                               const std::string& purpose);

}  // namespace rigcook::gltf
