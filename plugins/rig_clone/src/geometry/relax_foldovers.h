// Removes fold-overs from a planar embedding by spring relaxation, as in Luo,
// Huang, Chen and Liu, section 4.2: every vertex within the effect radius r of a
// fold-over vertex (a vertex of a flipped triangle) moves to
//   v_i <- v_i - sum_j (v_i - v_j) |v_i - v_j|^(c - 1) / sum_j |v_i - v_j|^(c - 1)
// over its one-ring neighbours j, i.e. to the centroid of its neighbours weighted
// by edge length to the power c - 1 (c = 2 in the paper: long edges pull hardest
// and get shorter). Sweeps repeat until no flipped triangle is left. Fixed
// vertices (the patch boundary) never move.
//
// Spring relaxation is not guaranteed to converge; when it has not removed every
// fold-over within max_sweeps, the affected region (grown until it is enclosed by
// valid triangles) is re-embedded with Floater's mean value coordinates, which is
// fold-over free for a convex region boundary, and that is reported.
#pragma once

#include <vector>

#include <Eigen/Core>

namespace rigcook::clone {

struct RelaxationOptions {
  double effect_radius = 0.05;  // r, as a fraction of the domain's diameter
  double spring_exponent = 2.0;  // c
  int max_sweeps = 60;
};

struct RelaxationResult {
  int initial_foldovers = 0;    // flipped triangles before
  int remaining_foldovers = 0;  // after (0 unless the input is hopeless)
  int sweeps = 0;
  int relaxed_vertices = 0;     // distinct vertices moved
  bool used_fallback = false;   // mean value re-embedding was needed
};

// V: V by 3 patch positions (used by the fallback's weights); F: F by 3; fixed:
// V flags (true for boundary vertices); UV: V by 2, updated in place.
RelaxationResult RelaxFoldovers(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                                const std::vector<bool>& fixed, const RelaxationOptions& options,
                                Eigen::MatrixXd* UV);

}  // namespace rigcook::clone
