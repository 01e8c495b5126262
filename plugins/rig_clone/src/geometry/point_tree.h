// A k-d tree over 3D points (nanoflann), on its own row-major copy of them:
// each point's coordinates contiguous and the dimension fixed at compile
// time, which the search's inner loop needs to run fast (a column-major
// Eigen::MatrixXd, nanoflann's usual adaptor, strides every coordinate read
// across the whole matrix and loops over a run-time dimension).
#pragma once

#include <memory>

#include <Eigen/Core>
#include <nanoflann.hpp>

namespace rigcook::clone {

class PointTree {
 public:
  using Points = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;

  // points: N by 3 (copied). leaf_size: points per leaf.
  template <typename Derived>
  explicit PointTree(const Eigen::MatrixBase<Derived>& points, int leaf_size = 10) : points_(points) {
    if (points_.rows() > 0) tree_ = std::make_unique<Adaptor>(3, std::cref(points_), leaf_size);
  }

  bool empty() const { return !tree_; }
  Eigen::Index size() const { return points_.rows(); }

  // The k nearest points of p (at most k; fewer when the tree holds fewer),
  // nearest first: indices and squared distances. Returns how many.
  size_t Nearest(const double* p, size_t k, Eigen::Index* indices, double* distances_squared) const {
    if (!tree_) return 0;
    return tree_->index->knnSearch(p, k, indices, distances_squared);
  }
  // The nearest point's index (the tree must not be empty).
  Eigen::Index Nearest(const double* p, double* distance_squared = nullptr) const {
    Eigen::Index index = 0;
    double d = 0;
    tree_->index->knnSearch(p, 1, &index, &d);
    if (distance_squared) *distance_squared = d;
    return index;
  }

 private:
  using Adaptor = nanoflann::KDTreeEigenMatrixAdaptor<Points>;
  Points points_;
  std::unique_ptr<Adaptor> tree_;
};

}  // namespace rigcook::clone
