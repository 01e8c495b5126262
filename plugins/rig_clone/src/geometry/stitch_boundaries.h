// Stitches separate parts whose open boundaries lie against each other (a head
// modelled apart resting in the neck hole of a torso, a hand pushed into a
// sleeve end) into one surface, so that cutting and mapping see one body.
//
// Two boundary loops of different face-connected parts are a seam when each
// vertex of either loop lies within `tolerance` of the other loop's polyline,
// and within half the smaller loop's radius (perimeter / 2 pi), so that a small
// hole is never matched to a large one nearby. Loops are paired greedily by
// that distance (closest pair first, each loop used once), the pair must run in
// opposite directions (consistently oriented parts), and the gap between them is
// closed by a strip of triangles that zips the two loops together, always taking
// the shorter diagonal. The strip adds no vertex; its faces are meant as
// temporary fill, dropped after mapping.
//
// Cost: O(L^2) loop bounding-box tests for L loops, then O(|A| |B|) per
// candidate pair (boundaries are short next to the mesh).
#pragma once

#include <vector>

#include <Eigen/Core>

namespace rigcook::clone {

struct StitchedSeam {
  int first_part = -1, second_part = -1;  // face-part labels (FaceComponents)
  int loop_vertices = 0;                  // vertices of both loops
  double gap = 0;                         // the larger one-sided distance between the loops
};

struct StitchResult {
  Eigen::MatrixXi bridge_faces;  // new faces only, wound consistently with the parts'
  std::vector<StitchedSeam> seams;
};

// `part` labels each face of F (FaceComponents). Boundary loops that touch a
// pinched vertex are left alone.
StitchResult StitchOpenBoundaries(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                                  const std::vector<int>& part, double tolerance);

}  // namespace rigcook::clone
