// Tests of ClosestPointBarycentric against sampling the triangle.
#include "geometry/closest_point.h"

#include <gtest/gtest.h>

#include <random>

namespace rigcook::clone {
namespace {

TEST(ClosestPointBarycentric, NoSampledPointOfTheTriangleIsCloser) {
  std::mt19937 random(7);
  std::uniform_real_distribution<double> coordinate(-1, 1), unit(0, 1);
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Vector3d a(coordinate(random), coordinate(random), coordinate(random));
    const Eigen::Vector3d b(coordinate(random), coordinate(random), coordinate(random));
    const Eigen::Vector3d c(coordinate(random), coordinate(random), coordinate(random));
    const Eigen::Vector3d p = 2 * Eigen::Vector3d(coordinate(random), coordinate(random), coordinate(random));
    const Eigen::Vector3d w = ClosestPointBarycentric(p, a, b, c);
    EXPECT_NEAR(w.sum(), 1.0, 1e-12);
    EXPECT_GE(w.minCoeff(), -1e-12);
    const double found = (w[0] * a + w[1] * b + w[2] * c - p).norm();
    for (int s = 0; s < 500; ++s) {
      double u = unit(random), v = unit(random);
      if (u + v > 1) u = 1 - u, v = 1 - v;
      EXPECT_LE(found, ((1 - u - v) * a + u * b + v * c - p).norm() + 1e-12);
    }
  }
}

}  // namespace
}  // namespace rigcook::clone
