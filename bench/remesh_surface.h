// remesh_surface.h (quality benchmark): a closed triangle mesh remeshed to a
// new topology, with every new vertex's pre-image on the original surface.
//
// The signed distance to the mesh (magnitude from the closest triangle among
// those around the nearest vertices, sign by ray parity along x) is sampled on
// a lattice, meshed by surface nets, and each new vertex is moved onto the
// exact closest point of the original surface (brute force over triangles), so
// the remesh is the identity map and its pre-images are known.
#pragma once

#include <vector>

#include <Eigen/Core>

namespace rigcook::bench {

struct RemeshedSurface {
  Eigen::MatrixXd vertices;           // N by 3, on the original surface
  Eigen::MatrixXi triangles;          // M by 3, counter-clockwise seen from outside
  std::vector<int> source_triangle;   // N, the original triangle holding each vertex
  Eigen::MatrixXd barycentric;        // N by 3, in that triangle
};

// V by 3 positions and F by 3 triangles of a closed surface (seams of duplicated
// positions are fine; parity only needs the triangles to tile the surface).
// cell_size_m is the lattice spacing. Cost: O(lattice lines x F) for the
// parity, O(N x F) for the projection.
RemeshedSurface RemeshSurface(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, double cell_size_m);

}  // namespace rigcook::bench
