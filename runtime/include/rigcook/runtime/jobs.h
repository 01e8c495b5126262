// rigcook/runtime/jobs.h: the per-frame animation jobs. Each is a struct of
// spans in and spans out with Validate() and Run(): it owns nothing and
// allocates nothing, so a frame's work is a chain of jobs over buffers the
// caller allocated once:
//
//   SamplingJob -> (BlendingJob) -> LocalToModelJob -> SkinningPaletteJob -> SkinningJob
//   (joint locals)                  (joint model      (joint model x inverse  (skinning_job.h)
//                                    matrices)         bind: for GPU skinning too)
//
// Run() returns false, doing nothing, when Validate() fails.
#pragma once

#include <cstdint>

#include "rigcook/runtime/character.h"
#include "rigcook/runtime/math.h"
#include "rigcook/runtime/span.h"

namespace rigcook::runtime {

// The cursor of forward playback: per track, the key last sampled, so that a
// clip played forward finds each key in O(1); any time can still be sampled
// (a backward step searches). One context per playing clip instance; `cursors`
// holds one entry per track of the animation (Animation::tracks().size()).
struct SamplingContext {
  Span<uint32_t> cursors;
};

// Samples an animation at time_s (clamped to [0, duration]) into one local
// transform per skeleton joint. Joints without a track keep the rest pose
// (`rest_pose`, Skeleton::rest_pose()). Rotations: LINEAR is slerp the short
// way, STEP holds, CUBICSPLINE is Hermite then normalized.
struct SamplingJob {
  const Animation* animation = nullptr;
  Span<const Transform> rest_pose;  // joint_count
  SamplingContext context;
  float time_s = 0;
  Span<Transform> output;  // joint_count

  bool Validate() const;
  bool Run() const;
};

// Blends two poses: output = a * (1 - weight) + b * weight per joint
// (rotations by normalized lerp the short way). weight in [0, 1].
struct BlendingJob {
  Span<const Transform> a, b;
  float weight = 0;
  Span<Transform> output;  // same size as a and b; may alias a or b

  bool Validate() const;
  bool Run() const;
};

// Joint locals to model matrices: model[j] = model[parent[j]] * local[j], a
// root's parent being Skeleton::root_parents()[j] (times `root`).
struct LocalToModelJob {
  const Skeleton* skeleton = nullptr;
  Span<const Transform> locals;  // joint_count
  Float4x4 root;                 // placement of the whole character (identity by default)
  Span<Float4x4> models;         // joint_count

  bool Validate() const;
  bool Run() const;
};

// The skinning palette: palette[j] = model[j] * inverse_bind[j]. Engines that
// skin on the GPU upload this; SkinningJob reads it.
struct SkinningPaletteJob {
  Span<const Float4x4> models;
  Span<const Float4x4> inverse_bind_matrices;  // SkinnedMesh::inverse_bind_matrices()
  Span<Float4x4> palette;                      // same size

  bool Validate() const;
  bool Run() const;
};

}  // namespace rigcook::runtime
