// The closest point of a triangle to a point (Ericson, "Real-Time Collision
// Detection", section 5.1.5: the Voronoi regions of the triangle's corners,
// edges and face).
#pragma once

#include <Eigen/Core>

namespace rigcook::clone {

// Barycentric weights of the point of triangle (a, b, c) closest to p: they
// sum to 1 and none is negative. A degenerate triangle gives its first corner
// when no corner or edge is closest.
Eigen::Vector3d ClosestPointBarycentric(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                        const Eigen::Vector3d& b, const Eigen::Vector3d& c);

// The closest point itself; barycentric (optional) gets its weights.
inline Eigen::Vector3d ClosestPointOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                              const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                                              Eigen::Vector3d* barycentric = nullptr) {
  const Eigen::Vector3d w = ClosestPointBarycentric(p, a, b, c);
  if (barycentric != nullptr) *barycentric = w;
  return w[0] * a + w[1] * b + w[2] * c;
}

}  // namespace rigcook::clone
