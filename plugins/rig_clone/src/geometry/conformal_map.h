// Discrete conformal map of a disk-like patch onto a convex planar domain with
// a prescribed boundary (Desbrun, Meyer and Alliez 2002, "Intrinsic
// parameterizations of surface meshes": the minimizer of
// dirichlet_weight * E_A + chi_weight * E_chi with the boundary fixed).
//
// E_A (Dirichlet) gives the cotangent weights (cot(alpha_ij) + cot(beta_ij));
// E_chi (authalic) the weights (cot(gamma_ij) + cot(delta_ij)) / |x_i - x_j|^2,
// where alpha, beta are the angles opposite edge ij and gamma, delta the angles
// at x_j beside it. With the boundary fixed the interior solves a sparse linear
// system; ConformalMapSolver factors it once per patch and reuses the factor for
// any number of boundary placements.
//
// Cotangent weights can be negative on obtuse meshes, so the result may fold
// over; relax_foldovers.h repairs that.
#pragma once

#include <memory>
#include <vector>

#include <Eigen/Core>

#include "rigcook/status.h"

namespace rigcook::clone {

struct ConformalMapOptions {
  double dirichlet_weight = 1.0;  // lambda in the paper
  double chi_weight = 0.0;        // mu in the paper
};

class ConformalMapSolver {
 public:
  // V: V by 3 positions; F: F by 3 triangles of a topological disk, counter-
  // clockwise seen from the side that should face the viewer in the plane;
  // boundary: the boundary loop's vertex indices in order (B entries, the loop
  // running counter-clockwise around the patch). Fails with a message when the
  // system cannot be factored (e.g. degenerate triangles everywhere).
  static StatusOr<std::unique_ptr<ConformalMapSolver>> Create(const Eigen::MatrixXd& V,
                                                              const Eigen::MatrixXi& F,
                                                              const Eigen::VectorXi& boundary,
                                                              const ConformalMapOptions& options);
  ~ConformalMapSolver();

  // boundary_uv: B by 2, the fixed positions of the boundary vertices (on a
  // convex curve, counter-clockwise). Writes UV: V by 2.
  Status Solve(const Eigen::MatrixXd& boundary_uv, Eigen::MatrixXd* UV) const;

 private:
  ConformalMapSolver();
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Places a boundary loop on the unit circle (counter-clockwise): the loop
// vertices boundary[anchor_slots[k]] go to angle anchor_angles[k] (radians,
// strictly increasing, within [anchor_angles[0], anchor_angles[0] + 2 pi)), and
// the vertices between two anchors are spread by the surface arc length between
// them. With no anchors the whole loop is spread by arc length from angle 0.
// Returns B by 2.
Eigen::MatrixXd PlaceBoundaryOnCircle(const Eigen::MatrixXd& V, const Eigen::VectorXi& boundary,
                                      const std::vector<int>& anchor_slots,
                                      const std::vector<double>& anchor_angles);

// Signed doubled areas of the triangles of a planar embedding (F entries);
// positive means counter-clockwise.
Eigen::VectorXd SignedDoubleAreas(const Eigen::MatrixXd& UV, const Eigen::MatrixXi& F);

// Triangles whose signed area is not positive: folded over or degenerate.
int CountFoldovers(const Eigen::MatrixXd& UV, const Eigen::MatrixXi& F);

}  // namespace rigcook::clone
