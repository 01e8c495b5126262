// Closest points on a triangle surface, for many queries: a k-d tree over the
// vertices finds the nearest few, and the faces around them are measured
// exactly (closest_point.h). That finds the true closest face on meshes whose
// triangles are not much larger than their neighbours, the case of every
// character surface here; a query costs a k-d tree search and a few dozen
// triangle tests.
#pragma once

#include <memory>
#include <vector>

#include <Eigen/Core>

namespace rigcook::clone {

struct SurfaceClosestPoint {
  int face = -1;                                          // -1 when the surface has no face near
  Eigen::Vector3d barycentric = Eigen::Vector3d::Zero();  // weights of F(face, 0..2)
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  Eigen::Vector3d face_normal = Eigen::Vector3d::Zero();  // unit, of that face
};

class SurfaceClosestPoints {
 public:
  // V: V by 3; F: F by 3, counter-clockwise seen from outside. Both are copied.
  SurfaceClosestPoints(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F);
  ~SurfaceClosestPoints();
  SurfaceClosestPoints(const SurfaceClosestPoints&) = delete;
  SurfaceClosestPoints& operator=(const SurfaceClosestPoints&) = delete;

  SurfaceClosestPoint Find(const Eigen::Vector3d& p) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rigcook::clone
