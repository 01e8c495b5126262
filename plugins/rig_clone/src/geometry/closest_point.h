// The closest point of a triangle to a point (Ericson, "Real-Time Collision
// Detection", section 5.1.5: the Voronoi regions of the triangle's corners,
// edges and face), and of a segment.
#pragma once

#include <algorithm>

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

// The parameter t in [0, 1] of the point a + t (b - a) of segment (a, b)
// closest to p; 0 for a degenerate segment.
inline double ClosestSegmentParameter(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double length_squared = ab.squaredNorm();
  return length_squared > 0 ? std::clamp((p - a).dot(ab) / length_squared, 0.0, 1.0) : 0.0;
}

}  // namespace rigcook::clone
