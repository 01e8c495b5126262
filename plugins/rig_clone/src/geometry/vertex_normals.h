// Area-weighted unit vertex normals of a triangle mesh: each vertex takes the
// sum of its faces' area vectors, normalized (zero for a vertex in no face or
// whose faces cancel). V: V by 3; F: F by 3, counter-clockwise seen from
// outside; returns V by 3.
#pragma once

#include <Eigen/Core>

namespace rigcook::clone {

Eigen::MatrixXd VertexNormals(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F);

}  // namespace rigcook::clone
