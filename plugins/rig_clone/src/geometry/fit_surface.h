// Non-rigid fit of one surface onto another: the reference, already warped
// onto the target's landmarks (landmark_warp.h), is moved the rest of the way
// onto the target's surface, so that the stages after it (the reference's cut
// following the target's, its boundary placed by projection, the closest-point
// refinement of the correspondence) see two surfaces that lie on each other.
//
// Iterative closest points with a shape-preserving regularizer: each round
// finds every vertex's closest point on the target (trusted only where the two
// normals agree and the point is near, so an arm does not snap onto the trunk
// beside it), then solves
//
//   min_X  sum_i w_i |x_i - c_i|^2
//        + stiffness * sum_(i,j) edges |(x_i - x_j) - (x0_i - x0_j)|^2
//        + pin_weight * sum_p |x_p - t_p|^2
//
// for all three coordinates at once (one sparse Cholesky factorization per
// round, the pattern analyzed once), X0 the shape given. The stiffness falls
// geometrically from initial_stiffness to final_stiffness over the rounds, so
// the large-scale misfit is taken out before the detail. Cost: per round a
// k-d tree query per vertex and one factorization of a V by V matrix with
// about 7 V non-zeros.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "surface_closest_points.h"

namespace rigcook::clone {

struct SurfaceFitOptions {
  int rounds = 6;
  double initial_stiffness = 30;  // relative to a data weight of 1 per vertex
  double final_stiffness = 3;
  double pin_weight = 100;
  // A closest point counts only when the two normals' cosine is at least this
  // and it lies within max_distance (a fraction of the target's bounding-box
  // diagonal).
  double min_normal_cosine = 0.5;
  double max_distance = 0.04;
  // Each round holds the shape the previous one reached (a smooth
  // displacement per round, which adds up to any shape) rather than the shape
  // given (which keeps its curvature).
  bool follow_fitted_shape = false;
};

struct SurfaceFitResult {
  double mean_distance_before = 0;  // from V's vertices to the target surface
  double mean_distance_after = 0;
  int trusted_vertices = 0;         // with a closest point in the last round
};

// V: V by 3 vertices of the surface to move (faces F, F by 3, counter-
// clockwise seen from outside), moved in place. target: the surface to fit
// onto. pinned: vertices of V held at pinned_positions (P by 3), the landmarks.
SurfaceFitResult FitSurface(const SurfaceClosestPoints& target, const Eigen::MatrixXi& F, const std::vector<int>& pinned,
                            const Eigen::MatrixXd& pinned_positions, const SurfaceFitOptions& options,
                            Eigen::MatrixXd* V);

}  // namespace rigcook::clone
