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

// Every vertex of every primitive of every mesh node, posed by world (skinned,
// or carried rigidly), in node then primitive order.
std::vector<Float3> PosedVertices(const Scene& scene, const std::vector<Matrix4>& world);

// Every node's origin (in node order), then PosedVertices: the points a pose
// is judged by.
std::vector<Float3> PosedPoints(const Scene& scene, const std::vector<Matrix4>& world);

// The length of the diagonal of the points' bounding box (0 for none).
double BoundsDiagonal(const std::vector<Float3>& points);

// Every key time of the clip's channels, sorted, each once.
std::vector<float> KeyTimes(const Animation& animation);

// The largest distance, at any of the times, between where clip a and clip b
// put a node origin or a vertex of the scene (PosedPoints), in metres.
double LargestDisplacement(const Scene& scene, const Animation& a, const Animation& b,
                           const std::vector<float>& times);

}  // namespace rigcook
