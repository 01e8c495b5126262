// `rigcook inspect`: a one-screen summary of a scene.
#pragma once

#include <string>

#include "rigcook/scene.h"

namespace rigcook::cli {

// Meshes, primitives, vertices, triangles, joints, clips with durations,
// materials, whether the file was Draco-compressed, and its size.
std::string DescribeScene(const Scene& scene);

}  // namespace rigcook::cli
