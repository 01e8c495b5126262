// rigcook/mesh_repair.h: the repairs readers apply to real-world meshes.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "rigcook/scene.h"

namespace rigcook {

// Area-weighted vertex normals of a triangle list (V positions, 3T indices),
// normalized. A vertex on no triangle of positive area gets (0, 1, 0).
std::vector<Float3> ComputeVertexNormals(const std::vector<Float3>& positions,
                                         const std::vector<uint32_t>& indices);

// Normalizes a primitive's normals. When it has none, computes area-weighted
// ones; zero or non-finite ones are replaced by computed ones. Returns what
// was repaired as one line for a warning, or "" when nothing was.
std::string RepairNormals(Primitive* primitive);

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

// ReduceInfluences' repairs over a primitive's vertices, counted, and worded
// as warnings: one line per kind of repair that happened (renormalized,
// truncated, empty); empty_binding says where empty vertices went ("the skin's
// first joint").
struct InfluenceRepairTally {
  size_t renormalized = 0, truncated = 0, empty = 0;

  void Add(InfluenceRepair repair);
  std::vector<std::string> Messages(const std::string& empty_binding) const;
};

}  // namespace rigcook
