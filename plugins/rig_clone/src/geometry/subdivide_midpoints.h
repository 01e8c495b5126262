// Midpoint subdivision of a triangle mesh: every face is cut in four at the
// midpoints of its edges, which leaves the surface exactly as it was (the new
// vertices lie on the old edges) and halves every edge.
//
// Cloning refines the coarser of the two characters this way: a discrete
// conformal map is piecewise linear over the mesh, so on a coarse mesh (a
// game character of a few thousand vertices) it differs from the map of a
// fine one of the same surface by an error of the order of its edge length.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "geometry/insert_surface_points.h"

namespace rigcook::clone {

// V (N by 3) and F (M by 3) are replaced by the subdivided mesh: the old
// vertices keep their ids, one vertex per edge is appended, and face f's
// corner piece at F(f, 0) keeps row f while the other three are appended;
// kind (M entries) is extended with each piece's parent's kind. Returns the
// new vertices, each halfway between the two corners it records.
std::vector<InsertedVertex> SubdivideMidpoints(Eigen::MatrixXd* V, Eigen::MatrixXi* F, std::vector<char>* kind);

}  // namespace rigcook::clone
