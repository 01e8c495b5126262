// Ray casts against a triangle mesh through Embree, for the joint markers that
// lie where a ray from a joint leaves the body.
#pragma once

#include <memory>
#include <optional>

#include <Eigen/Core>

namespace rigcook::clone {

struct RayHit {
  int face = -1;
  Eigen::Vector3d barycentric = Eigen::Vector3d::Zero();  // weights of F(face, 0..2)
  double distance = 0;                                    // along the unit direction
  bool leaving = false;  // the ray crosses the face from inside to outside
};

class RayCaster {
 public:
  // V: V by 3; F: F by 3, counter-clockwise seen from outside. Both are copied.
  RayCaster(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F);
  ~RayCaster();
  RayCaster(const RayCaster&) = delete;
  RayCaster& operator=(const RayCaster&) = delete;

  // The nearest hit along origin + t * direction for t in (min_distance, inf);
  // direction need not be unit length.
  std::optional<RayHit> Cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                             double min_distance = 0) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rigcook::clone
