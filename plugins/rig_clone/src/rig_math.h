// Small conversions between the scene model's float matrices and Eigen.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <Eigen/SVD>

#include "rigcook/scene.h"

namespace rigcook::clone {

inline Eigen::Matrix4d ToEigen(const Matrix4& m) {
  Eigen::Matrix4d out;
  for (int c = 0; c < 4; ++c) {
    for (int r = 0; r < 4; ++r) out(r, c) = m[c * 4 + r];
  }
  return out;
}

inline Matrix4 FromEigen(const Eigen::Matrix4d& m) {
  Matrix4 out;
  for (int c = 0; c < 4; ++c) {
    for (int r = 0; r < 4; ++r) out[c * 4 + r] = static_cast<float>(m(r, c));
  }
  return out;
}

// The nearest rotation to a 3x3 matrix (polar decomposition).
inline Eigen::Matrix3d Orthonormalize(const Eigen::Matrix3d& m) {
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d u = svd.matrixU();
  if ((u * svd.matrixV().transpose()).determinant() < 0) u.col(2) *= -1;
  return u * svd.matrixV().transpose();
}

// The similarity (4 by 4) that best maps the points `from` (N by 3) onto
// `to` (Umeyama); the identity for fewer than 3 points.
inline Eigen::Matrix4d BestSimilarity(const Eigen::MatrixXd& from, const Eigen::MatrixXd& to) {
  if (from.rows() < 3) return Eigen::Matrix4d::Identity();
  return Eigen::umeyama(from.transpose(), to.transpose(), true);
}

}  // namespace rigcook::clone
