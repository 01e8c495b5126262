// Closest points on a triangle surface, for many queries: a k-d tree over the
// vertices finds the nearest few, and the faces around them are measured
// exactly (closest_point.h). That finds the true closest face on meshes whose
// triangles are not much larger than their neighbours, the case of every
// character surface here; a query costs a k-d tree search and a few dozen
// triangle tests. The same tree answers nearest-vertex queries.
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
  // V: V by 3; F: F by 3, counter-clockwise seen from outside. Both are
  // copied. Only the first face_count faces are searched (-1: all of them; a
  // CharacterSurface's real faces come before its temporary fill), around
  // the `neighbours` vertices nearest each query.
  SurfaceClosestPoints(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, Eigen::Index face_count = -1,
                       int neighbours = 4);
  ~SurfaceClosestPoints();
  SurfaceClosestPoints(const SurfaceClosestPoints&) = delete;
  SurfaceClosestPoints& operator=(const SurfaceClosestPoints&) = delete;

  SurfaceClosestPoint Find(const Eigen::Vector3d& p) const;
  // Distance from p to the nearest vertex (infinity for an empty surface).
  double NearestVertexDistance(const Eigen::Vector3d& p) const;

  const Eigen::MatrixXd& V() const;
  const Eigen::MatrixXi& F() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rigcook::clone
