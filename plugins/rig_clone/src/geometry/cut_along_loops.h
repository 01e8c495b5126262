// Cuts a surface along closed edge loops into patches and checks that every
// patch is a topological disk (one boundary loop, Euler characteristic 1), the
// precondition of a planar parameterization.
//
// A patch is a maximal set of faces connected across edges that are not on a
// loop. Vertices on a loop belong to every patch they border; each patch gets
// its own copy of them.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "mesh_connectivity.h"
#include "rigcook/status.h"

namespace rigcook::clone {

struct Patch {
  Eigen::MatrixXd V;              // P by 3, local vertices
  Eigen::MatrixXi F;              // Q by 3, local triangles (mesh winding)
  std::vector<int> mesh_vertex;   // local vertex -> mesh vertex (P)
  std::vector<int> mesh_face;     // local triangle -> mesh face (Q)
  Eigen::VectorXi boundary;       // local boundary loop, counter-clockwise seen from outside
  // Marked vertices (e.g. anchors) met along the boundary, in boundary order:
  // which marker (index into the `markers` argument) and at which boundary slot.
  std::vector<int> boundary_markers;
  std::vector<int> boundary_marker_slots;
};

// V: V by 3; F: F by 3; loops: vertex cycles (consecutive entries and last to
// first are joined by mesh edges); markers: mesh vertices to report where they
// lie on patch boundaries. Fails, naming the patch, when a loop step is not a
// mesh edge or a patch is not a disk.
StatusOr<std::vector<Patch>> CutAlongLoops(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                                           const MeshConnectivity& connectivity,
                                           const std::vector<std::vector<int>>& loops,
                                           const std::vector<int>& markers);

}  // namespace rigcook::clone
