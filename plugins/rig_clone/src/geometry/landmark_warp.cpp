#include "geometry/landmark_warp.h"

#include <Eigen/Dense>
#include <Eigen/Geometry>

namespace rigcook::clone {
namespace {

// The ridge on the affine correction: (this fraction of the landmarks' RMS
// spread)^2 per landmark.
constexpr double kRidgeFraction = 0.05;

}  // namespace

std::optional<LandmarkWarp> LandmarkWarp::Fit(const Eigen::MatrixXd& from, const Eigen::MatrixXd& to, double stiffness) {
  const Eigen::Index n = from.rows();
  if (n < 4 || to.rows() != n || from.cols() != 3 || to.cols() != 3) return std::nullopt;
  // The points must span space, or the affine part is undetermined.
  const Eigen::RowVector3d mean = from.colwise().mean();
  const Eigen::MatrixXd centred = from.rowwise() - mean;
  const Eigen::JacobiSVD<Eigen::MatrixXd> spread(centred);
  const Eigen::Vector3d sigma = spread.singularValues();
  if (!(sigma[2] > 1e-6 * sigma[0])) return std::nullopt;
  // The large-scale part: the best similarity, then an affine correction
  // fitted by ridge regression, so that a direction the landmarks barely span
  // (a silhouette loop is nearly planar) keeps the similarity's scale instead
  // of an arbitrary one.
  const Eigen::Matrix4d similarity = Eigen::umeyama(from.transpose(), to.transpose(), true);
  const Eigen::Matrix3d rotation_scale = similarity.topLeftCorner<3, 3>();
  const Eigen::Vector3d shift = similarity.topRightCorner<3, 1>();
  const Eigen::MatrixXd moved = (from * rotation_scale.transpose()).rowwise() + shift.transpose();
  const Eigen::RowVector3d moved_mean = moved.colwise().mean();
  const Eigen::MatrixXd X = moved.rowwise() - moved_mean;
  const Eigen::MatrixXd R = to - moved;
  const double spread2 = X.squaredNorm() / static_cast<double>(n);
  const double ridge = static_cast<double>(n) * kRidgeFraction * kRidgeFraction * spread2;
  const Eigen::Matrix3d normal = X.transpose() * X + ridge * Eigen::Matrix3d::Identity();
  const Eigen::Matrix3d correction = normal.ldlt().solve(X.transpose() * (R.rowwise() - R.colwise().mean())).transpose();
  LandmarkWarp warp;
  warp.linear_ = (Eigen::Matrix3d::Identity() + correction) * rotation_scale;
  warp.offset_ = (Eigen::Matrix3d::Identity() + correction) * shift - correction * moved_mean.transpose() +
                 R.colwise().mean().transpose();
  // The rest interpolated exactly: [K 1; 1^T 0] [w; c] = [residual; 0], kernel |r|
  // (conditionally positive definite of order 1, so a constant suffices).
  const Eigen::MatrixXd base = (from * warp.linear_.transpose()).rowwise() + warp.offset_.transpose();
  Eigen::MatrixXd system = Eigen::MatrixXd::Zero(n + 1, n + 1);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < n; ++j) system(i, j) = (from.row(i) - from.row(j)).norm();
    system(i, i) += stiffness;
    system(i, n) = 1;
    system(n, i) = 1;
  }
  Eigen::MatrixXd right = Eigen::MatrixXd::Zero(n + 1, 3);
  right.topRows(n) = to - base;
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(system);
  if (!lu.isInvertible()) return std::nullopt;
  const Eigen::MatrixXd solution = lu.solve(right);
  if (!solution.allFinite() || !warp.linear_.allFinite()) return std::nullopt;
  warp.centres_ = from;
  warp.weights_ = solution.topRows(n);
  warp.offset_ += solution.row(n).transpose();
  return warp;
}

Eigen::Vector3d LandmarkWarp::Apply(const Eigen::Vector3d& p) const {
  Eigen::Vector3d out = linear_ * p + offset_;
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
