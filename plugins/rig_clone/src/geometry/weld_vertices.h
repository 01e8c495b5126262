// Merges coincident vertices so that primitives modelled apart, and UV or
// normal seams (one position stored several times), become one connected
// surface for cutting and mapping.
//
// Vertices closer than `tolerance` (chained: a ~ b ~ c merge even if a and c are
// farther apart) become one; the merged vertex takes the position of the lowest
// input index, so the result is deterministic. Triangles that collapse (two
// corners merged) and repeated triangles (the same three vertices in either
// winding) are dropped and counted. Cost: O(V + F) expected with a hash grid.
#pragma once

#include <vector>

#include <Eigen/Core>

namespace rigcook::clone {

struct WeldedSurface {
  Eigen::MatrixXd V;                 // W by 3
  Eigen::MatrixXi F;                 // G by 3, G <= input triangles
  std::vector<int> welded_of_input;  // input vertex -> welded vertex (V_in entries)
  std::vector<int> input_face;       // welded face -> input face (G entries)
  // Vertices split where the surface touches itself at a point (one copy per
  // extra fan, appended after the welded vertices): the vertex each copies.
  std::vector<int> split_from;
  int collapsed_triangles = 0;
  int duplicate_triangles = 0;
};

WeldedSurface WeldVertices(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, double tolerance);

}  // namespace rigcook::clone
