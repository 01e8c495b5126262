// A smooth map of space through corresponding landmarks, interpolating every
// landmark pair exactly: a large-scale part (the best similarity, corrected by
// an affine map fitted with a ridge so that directions the landmarks barely
// span keep the similarity's scale) plus a 3-D thin-plate spline of what is
// left (kernel |r|, the biharmonic Green's function in 3-D).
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
  // from, to: N by 3 corresponding points. nullopt when fewer than four or
  // when they do not span space (all on one plane), or the system is singular.
  // stiffness >= 0 (a length) trades exact interpolation for less bending:
  // 0 interpolates, very large values leave only the affine part.
  static std::optional<LandmarkWarp> Fit(const Eigen::MatrixXd& from, const Eigen::MatrixXd& to,
                                         double stiffness = 0);

  Eigen::Vector3d Apply(const Eigen::Vector3d& p) const;
  // Every row of V.
  Eigen::MatrixXd Apply(const Eigen::MatrixXd& V) const;

 private:
  Eigen::MatrixXd centres_;  // N by 3
  Eigen::MatrixXd weights_;  // N by 3
  Eigen::Matrix3d linear_ = Eigen::Matrix3d::Identity();  // the large-scale part: linear_ p + offset_
  Eigen::Vector3d offset_ = Eigen::Vector3d::Zero();
};

}  // namespace rigcook::clone
