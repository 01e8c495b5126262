// Edge-collapse simplification of a triangle mesh to about a vertex budget
// (meshoptimizer's quadric simplifier), for the clones that only look for a
// target's pose: they need its joints, which a surface of a fifth of the
// vertices places to within a fraction of an edge.
//
// The simplifier keeps a closed surface closed and an open border on the
// border; where it folds a thin sheet onto itself (two triangles back to back
// on the same corners), both are dropped, so that no edge joins more than two
// faces. Deterministic: the same mesh gives the same result.
#pragma once

#include <Eigen/Core>

namespace rigcook::clone {

struct SimplifiedSurface {
  Eigen::MatrixXd V;  // the vertices still used, in their original order
  Eigen::MatrixXi F;
  double relative_error = 0;  // the simplifier's deviation, as a fraction of the mesh's extent
};

// target_vertices: the budget (faces about twice it); a mesh already within
// it comes back as it is (its unused vertices dropped).
SimplifiedSurface SimplifySurface(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, Eigen::Index target_vertices);

}  // namespace rigcook::clone
