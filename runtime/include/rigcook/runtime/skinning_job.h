// rigcook/runtime/skinning_job.h: linear blend skinning of positions and
// normals with up to 4 influences per vertex.
//
// Reads the compact SkinVertex stream (32 bytes: position, packed normal, 8-bit
// joints, 16-bit weights) and writes SkinnedVertex (16 bytes: position and
// packed normal), one aligned 16-byte store per vertex, so a vertex costs 48
// bytes of memory traffic. The normal is transformed by the blended matrix's
// upper 3x3 and renormalized (exact for rotations and uniform scale, which is
// what rigs hold).
//
// Three implementations, chosen per call by `path`: kScalar (the reference),
// kSse2 (the x86-64 baseline) and kAvx2 (AVX2 + FMA, two matrix columns per
// register); kAuto takes the widest the CPU supports. They agree to float
// rounding; tests hold SIMD to the scalar path.
#pragma once

#include "rigcook/runtime/character.h"
#include "rigcook/runtime/math.h"
#include "rigcook/runtime/span.h"

namespace rigcook::runtime {

enum class SkinningPath { kAuto, kScalar, kSse2, kAvx2 };

// The path kAuto resolves to on this CPU.
SkinningPath BestSkinningPath();
const char* ToString(SkinningPath path);

struct SkinningJob {
  Span<const Float4x4> palette;       // SkinningPaletteJob's output, joint_count matrices
  Span<const SkinVertex> vertices;    // every joint index < palette.size()
  Span<SkinnedVertex> output;         // vertices.size(); must not overlap the input
  SkinningPath path = SkinningPath::kAuto;

  // Checks sizes and that the requested path is available. It does not scan
  // the vertices' joint indices (the loader guarantees them); see
  // ValidateJointIndices for untrusted streams.
  bool Validate() const;
  bool Run() const;
};

// True when every vertex's joint indices are below joint_count. O(vertices).
bool ValidateJointIndices(Span<const SkinVertex> vertices, size_t joint_count);

}  // namespace rigcook::runtime
