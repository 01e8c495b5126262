// rigcook/scene_evaluation.h: evaluates a scene's animation and skinning on the
// CPU, as a reference implementation for tests and quality measurements (the
// runtime library has the fast version).
//
//   std::vector<Matrix4> world = rigcook::PoseWorldMatrices(scene, &scene.animations[0], 0.5f);
//   std::vector<Float3> skinned = rigcook::SkinPositions(scene, mesh_node, 0, world);
#pragma once

#include <vector>

#include "rigcook/scene.h"

namespace rigcook {

// The value of a channel at time_s (clamped to the key range), glTF 2.0
// semantics: LINEAR (rotations by shortest-path slerp), STEP, CUBICSPLINE
// (Hermite, rotations normalized). out gets ComponentCount(channel.path) floats.
void SampleChannel(const Channel& channel, float time_s, float* out);

// Every node's world matrix with `animation` applied at time_s (nullptr: the
// rest pose). Animated nodes use TRS even if they carry a matrix at rest.
std::vector<Matrix4> PoseWorldMatrices(const Scene& scene, const Animation* animation, float time_s);

// Linear blend skinning of one primitive of the mesh drawn by `node` (which must
// have a skin) with the given world matrices. Unskinned primitives, or nodes
// without a skin, are transformed rigidly by the node's world matrix.
std::vector<Float3> SkinPositions(const Scene& scene, int node, int primitive,
                                  const std::vector<Matrix4>& world);

}  // namespace rigcook
