// A smooth map of space through corresponding landmarks: the 3-D thin-plate
// spline (kernel |r|, the biharmonic Green's function in 3-D, plus an affine
// part), interpolating every landmark pair exactly.
//
// Used to give the reference the target's proportions before parameterizing
// it: a conformal map depends on the surface's metric, so two characters that
// differ by a stretch (taller and thinner, heavier) have conformal maps that
// disagree away from the landmarks. Parameterizing the reference as warped
// onto the target's landmarks removes the smooth, large-scale part of that
// difference and leaves the landmark alignment only the local remainder.
#pragma once

#include <optional>

#include <Eigen/Core>

namespace rigcook::clone {

class LandmarkWarp {
 public:
  enum class Kind {
    kThinPlate,          // global: minimal bending
    kMovingLeastSquares  // local: at each point the affine map that best fits the landmarks weighted by 1 / d^2
  };
  // from, to: N by 3 corresponding points. nullopt when fewer than four or
  // when they do not span space (all on one plane), or the system is singular.
  static std::optional<LandmarkWarp> Fit(const Eigen::MatrixXd& from, const Eigen::MatrixXd& to,
                                         Kind kind = Kind::kThinPlate);

  Eigen::Vector3d Apply(const Eigen::Vector3d& p) const;
  // Every row of V.
  Eigen::MatrixXd Apply(const Eigen::MatrixXd& V) const;

 private:
  Kind kind_ = Kind::kThinPlate;
  Eigen::MatrixXd centres_;  // N by 3
  Eigen::MatrixXd targets_;  // N by 3
  Eigen::MatrixXd weights_;  // N by 3
  Eigen::Matrix<double, 4, 3> affine_ = Eigen::Matrix<double, 4, 3>::Zero();  // rows: x, y, z, 1
};

}  // namespace rigcook::clone
