// rigcook/mesh_repair.h: the repairs readers apply to real-world meshes.
#pragma once

#include <cstddef>
#include <vector>

#include "rigcook/scene.h"

namespace rigcook {

// Area-weighted vertex normals of a triangle list (V positions, 3T indices),
// normalized. A vertex on no triangle of positive area gets (0, 1, 0).
std::vector<Float3> ComputeVertexNormals(const std::vector<Float3>& positions,
                                         const std::vector<uint32_t>& indices);

// What ReduceInfluences did to one vertex.
enum class InfluenceRepair { kNone, kRenormalized, kTruncated, kEmpty };

// Turns any number of (joint, weight) influences into the 4 largest, summing to
// 1. Ties keep the lower joint index, so the result is deterministic. Negative
// or non-finite weights count as 0. When no weight is positive the vertex is
// bound fully to fallback_joint and kEmpty is returned. Unused slots get joint 0
// and weight 0.
InfluenceRepair ReduceInfluences(const uint32_t* joints, const float* weights, size_t count,
                                 uint16_t fallback_joint, Joints4* out_joints,
                                 Float4* out_weights);

}  // namespace rigcook
