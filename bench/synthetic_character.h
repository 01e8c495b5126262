// A synthetic skinned, animated character of any joint and vertex count, for
// runtime benchmarks that need sizes no asset has (53 joints with a clip,
// thousands of instances of a CesiumMan-size mesh).
#pragma once

#include <cstdint>
#include <string>

#include "rigcook/scene.h"

namespace rigcook::bench {

// joint_count joints in a tree (joint j hangs from (j - 1) / 2), a mesh of
// about vertex_count vertices (a grid rolled into a tube), each vertex with 4
// influences of different joints, and one 1 s clip of LINEAR rotation keys at
// 30 per second on every joint plus the root's translation. Deterministic in
// `seed`.
Scene SyntheticCharacter(int joint_count, int vertex_count, uint32_t seed);

// Writes it as a cooked (Draco) GLB with the built plugins; returns the path,
// or an empty string after printing why.
std::string CookSyntheticCharacter(int joint_count, int vertex_count, uint32_t seed);

}  // namespace rigcook::bench
