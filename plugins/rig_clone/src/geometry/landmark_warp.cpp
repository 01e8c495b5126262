#include "geometry/landmark_warp.h"

#include <Eigen/Dense>

namespace rigcook::clone {

std::optional<LandmarkWarp> LandmarkWarp::Fit(const Eigen::MatrixXd& from, const Eigen::MatrixXd& to, Kind kind) {
  const Eigen::Index n = from.rows();
  if (n < 4 || to.rows() != n || from.cols() != 3 || to.cols() != 3) return std::nullopt;
  // The points must span space, or the affine part is undetermined.
  const Eigen::RowVector3d mean = from.colwise().mean();
  const Eigen::MatrixXd centred = from.rowwise() - mean;
  const Eigen::JacobiSVD<Eigen::MatrixXd> spread(centred);
  const Eigen::Vector3d sigma = spread.singularValues();
  if (!(sigma[2] > 1e-6 * sigma[0])) return std::nullopt;
  if (kind == Kind::kMovingLeastSquares) {
    LandmarkWarp warp;
    warp.kind_ = kind;
    warp.centres_ = from;
    warp.targets_ = to;
    return warp;
  }

  // [K P; P^T 0] [w; a] = [to; 0], K_ij = |from_i - from_j|, P = [from 1].
  Eigen::MatrixXd system = Eigen::MatrixXd::Zero(n + 4, n + 4);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < n; ++j) system(i, j) = (from.row(i) - from.row(j)).norm();
    system.block<1, 3>(i, n) = from.row(i);
    system(i, n + 3) = 1;
  }
  system.block(n, 0, 4, n) = system.block(0, n, n, 4).transpose();
  Eigen::MatrixXd right = Eigen::MatrixXd::Zero(n + 4, 3);
  right.topRows(n) = to;
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(system);
  if (!lu.isInvertible()) return std::nullopt;
  const Eigen::MatrixXd solution = lu.solve(right);
  if (!solution.allFinite()) return std::nullopt;
  LandmarkWarp warp;
  warp.centres_ = from;
  warp.weights_ = solution.topRows(n);
  warp.affine_ = solution.bottomRows(4);
  return warp;
}

Eigen::Vector3d LandmarkWarp::Apply(const Eigen::Vector3d& p) const {
  if (kind_ == Kind::kMovingLeastSquares) {
    // Schaefer, McPhail and Warren 2006, affine moving least squares in 3-D.
    const Eigen::Index n = centres_.rows();
    double weight_sum = 0;
    Eigen::Vector3d from_mean = Eigen::Vector3d::Zero(), to_mean = Eigen::Vector3d::Zero();
    for (Eigen::Index i = 0; i < n; ++i) {
      const double d2 = (centres_.row(i).transpose() - p).squaredNorm();
      if (!(d2 > 0)) return targets_.row(i).transpose();
      const double w = 1 / d2;
      weight_sum += w;
      from_mean += w * centres_.row(i).transpose();
      to_mean += w * targets_.row(i).transpose();
    }
    from_mean /= weight_sum;
    to_mean /= weight_sum;
    Eigen::Matrix3d moment = Eigen::Matrix3d::Zero(), cross = Eigen::Matrix3d::Zero();
    for (Eigen::Index i = 0; i < n; ++i) {
      const double w = 1 / (centres_.row(i).transpose() - p).squaredNorm();
      const Eigen::Vector3d x = centres_.row(i).transpose() - from_mean;
      const Eigen::Vector3d y = targets_.row(i).transpose() - to_mean;
      moment += w * x * x.transpose();
      cross += w * x * y.transpose();
    }
    const Eigen::Matrix3d map = moment.ldlt().solve(cross);  // row-vector convention: y^T = x^T map
    return to_mean + map.transpose() * (p - from_mean);
  }
  Eigen::Vector3d out = affine_.topRows<3>().transpose() * p + affine_.row(3).transpose();
  for (Eigen::Index i = 0; i < centres_.rows(); ++i) {
    out += (centres_.row(i).transpose() - p).norm() * weights_.row(i).transpose();
  }
  return out;
}

Eigen::MatrixXd LandmarkWarp::Apply(const Eigen::MatrixXd& V) const {
  Eigen::MatrixXd out(V.rows(), 3);
  for (Eigen::Index v = 0; v < V.rows(); ++v) out.row(v) = Apply(Eigen::Vector3d(V.row(v).transpose())).transpose();
  return out;
}

}  // namespace rigcook::clone
