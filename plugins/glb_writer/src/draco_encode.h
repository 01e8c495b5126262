// Draco-encodes one primitive for KHR_draco_mesh_compression.
//
// POSITION, NORMAL and TEXCOORD_0 are quantized with the given bits over their
// bounding range. WEIGHTS_0 is snapped, before encoding, to the exact grid the
// decoder reconstructs (k / (2^generic_bits - 1)) with the integers of each
// vertex summing to the grid maximum, so decoded weights sum to 1. JOINTS_0 is
// encoded losslessly as unsigned 16-bit integers.
//
// The encoded data is decoded once more to learn what a reader will see: Draco
// may reorder points, drop unreferenced ones and split non-manifold ones, so the
// glTF accessors are sized from the decoded mesh, and the decoded skin data is
// checked (joints in range, weights finite and summing to 1).
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "rigcook/scene.h"
#include "rigcook/status.h"

namespace rigcook::glb {

struct QuantizationBits {
  int position = 14;
  int normal = 10;
  int texcoord = 12;
  int generic = 12;
};

struct EncodedPrimitive {
  std::vector<uint8_t> bytes;
  std::map<std::string, int> attribute_ids;  // glTF semantic -> Draco unique id
  size_t point_count = 0;                     // after decoding
  size_t index_count = 0;                     // 3 per decoded face
  Float3 position_min = {0, 0, 0};            // of the decoded positions
  Float3 position_max = {0, 0, 0};
};

// Snaps one vertex's weights to integers over max_quantized (e.g. 4095) that sum
// exactly to max_quantized, by largest remainder; ties go to the lower slot.
std::array<uint32_t, 4> QuantizeWeights(const Float4& weights, uint32_t max_quantized);

// joint_count: joints in the skin the primitive is drawn with (0: not skinned).
StatusOr<EncodedPrimitive> EncodePrimitive(const Primitive& primitive, size_t joint_count,
                                           const QuantizationBits& bits,
                                           const std::string& object);

}  // namespace rigcook::glb
