// Draco-encodes one primitive for KHR_draco_mesh_compression.
//
// Attribute values shared by several points are merged before encoding (a
// position on a texture seam is stored once, and the connectivity stays whole
// across the seam). The four influence slots of every vertex are arranged so
// that each joint keeps one slot wherever it can (see ArrangeInfluenceSlots):
// the weights then vary smoothly within a slot and Draco predicts them well.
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

// Draco's speed settings, 0 (smallest data) to 10 (fastest). The defaults favour
// size: the valence-driven Edgebreaker and constrained multi-parallelogram
// prediction.
struct DracoSpeed {
  int encoding = 0;
  int decoding = 0;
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

// Rearranges each vertex's (joint, weight) pairs among the four slots, keeping
// every pair: each joint gets a home slot (greedily, heaviest joint first, the
// slot where it shares the least weight with the joints already there) and
// takes it unless a stronger influence of the vertex holds it; empty slots get
// weight 0 and the joint that most often shares that slot's weight with the
// vertex's strongest joint. Deterministic.
void ArrangeInfluenceSlots(const std::vector<Joints4>& joints, const std::vector<Float4>& weights,
                           std::vector<Joints4>* arranged_joints,
                           std::vector<Float4>* arranged_weights);

// joint_count: joints in the skin the primitive is drawn with (0: not skinned).
StatusOr<EncodedPrimitive> EncodePrimitive(const Primitive& primitive, size_t joint_count,
                                           const QuantizationBits& bits,
                                           const DracoSpeed& speed, const std::string& object);

}  // namespace rigcook::glb
