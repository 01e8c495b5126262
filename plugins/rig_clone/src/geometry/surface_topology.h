// Topological facts about a triangle mesh: connected parts, boundary loops and
// the Euler characteristic, for checking that a patch is a disk (one boundary
// loop, V - E + F = 1) and that a body is a sphere (no boundary, V - E + F = 2).
#pragma once

#include <vector>

#include <Eigen/Core>

#include "mesh_connectivity.h"

namespace rigcook::clone {

// Face-connected parts (through manifold or non-manifold edges alike): a part
// index per face (F entries) and the number of parts.
std::vector<int> FaceComponents(const MeshConnectivity& connectivity, const Eigen::MatrixXi& F,
                                int* component_count);

// Boundary loops, each a vertex cycle in the direction the faces' windings give
// their boundary edges (counter-clockwise around the surface seen from outside).
// A boundary vertex touched by several loops (a pinch) is reported in each;
// *pinched is set when that happens.
std::vector<std::vector<int>> BoundaryLoops(const MeshConnectivity& connectivity,
                                            const Eigen::MatrixXi& F, bool* pinched);

// V - E + F over the vertices that some face uses.
int EulerCharacteristic(const MeshConnectivity& connectivity, const Eigen::MatrixXi& F);

}  // namespace rigcook::clone
