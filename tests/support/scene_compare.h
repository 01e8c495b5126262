// Compares a scene before and after a lossy (quantizing, reordering) encode:
// output vertices are matched to input vertices by position, then every
// attribute is checked against its own tolerance.
#pragma once

#include <string>
#include <vector>

#include "rigcook/scene.h"

namespace rigcook::testing {

struct PrimitiveTolerance {
  float position = 0;      // per component, absolute
  float normal_degrees = 0;
  float texcoord = 0;      // per component, absolute
  float weight = 0;        // per joint, after normalization
};

// The quantization steps of a Draco encode with these bits: half a step per
// component for positions and texcoords (over each attribute's bounding range),
// and the given normal angle.
PrimitiveTolerance DracoTolerance(const Primitive& input, int position_bits, int texcoord_bits,
                                  int generic_bits, float normal_degrees);

struct PrimitiveComparison {
  size_t unmatched_vertices = 0;    // output vertices with no input vertex within tolerance
  size_t attribute_mismatches = 0;  // matched vertices whose normal/uv/skin differ too much
  size_t unmatched_triangles = 0;   // output triangles that are not input triangles
  float max_position_error = 0, max_normal_error_degrees = 0, max_texcoord_error = 0,
        max_weight_error = 0;
  std::string first_problem;
};

PrimitiveComparison ComparePrimitives(const Primitive& input, const Primitive& output,
                                      const PrimitiveTolerance& tolerance);

// Everything but the meshes and the clips' keys must survive exactly: nodes
// (names, parents, transforms), roots, skins (joints, inverse bind matrices),
// the clips' count and names, materials, textures, samplers and image bytes.
// Returns "" when equal, else the first difference.
std::string CompareExactParts(const Scene& input, const Scene& output);

// How far output's clips move anything from where input's put it: the largest
// distance, over every original key time of every clip, of a node origin or a
// skinned vertex of input's meshes posed by each side's clip, as a fraction of
// the rest pose's bounding-box diagonal. Clips are matched by index.
double LargestClipError(const Scene& input, const Scene& output);

}  // namespace rigcook::testing
