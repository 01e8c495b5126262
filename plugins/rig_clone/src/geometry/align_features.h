// Feature alignment in the plane: moves chosen vertices of an embedding onto
// target positions while keeping the embedding free of fold-overs, in the spirit
// of Fujimura and Makarov 1998 ("Foldover-free image warping"), which the paper
// uses. The boundary stays where it is.
//
// Guarantee: if the input embedding has no flipped triangle, neither has the
// output, and each feature vertex ends within tolerance of its target when the
// targets are reachable (strictly inside the domain and in the same order
// relative to each other as the features; otherwise the result reports the
// residual that remains).
#pragma once

#include <vector>

#include <Eigen/Core>

#include "rigcook/status.h"

namespace rigcook::clone {

struct AlignmentOptions {
  double tolerance = 1e-7;  // residual goal, as a fraction of the domain diameter
  int max_iterations = 2000;
};

struct AlignmentResult {
  double max_residual = 0;  // largest |feature - target| left, as a fraction of the domain diameter
  int foldovers = 0;        // flipped triangles in the output (0 when the input had none)
  int iterations = 0;
};

// F: F by 3; fixed: V flags for vertices that must not move (the boundary);
// features: K vertex indices (not fixed, distinct); targets: K by 2; UV: V by 2,
// updated in place.
StatusOr<AlignmentResult> AlignFeatures(const Eigen::MatrixXi& F, const std::vector<bool>& fixed,
                                        const std::vector<int>& features,
                                        const Eigen::MatrixXd& targets,
                                        const AlignmentOptions& options, Eigen::MatrixXd* UV);

}  // namespace rigcook::clone
