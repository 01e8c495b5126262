#include "geometry/fit_surface.h"

#include <cmath>

#include <gtest/gtest.h>

#include "geometry/surface_closest_points.h"

namespace rigcook::clone {
namespace {

// A closed UV sphere of unit radius: rings - 1 latitude circles of segments
// vertices between two poles, faces counter-clockwise seen from outside.
void Sphere(int rings, int segments, Eigen::MatrixXd* V, Eigen::MatrixXi* F) {
  const int circles = rings - 1;
  V->resize(circles * segments + 2, 3);
  for (int r = 0; r < circles; ++r) {
    const double polar = M_PI * (r + 1) / rings;
    for (int s = 0; s < segments; ++s) {
      const double azimuth = 2 * M_PI * s / segments;
      V->row(r * segments + s) << std::sin(polar) * std::cos(azimuth), std::cos(polar), std::sin(polar) * std::sin(azimuth);
    }
  }
  const int north = circles * segments, south = north + 1;
  V->row(north) << 0, 1, 0;
  V->row(south) << 0, -1, 0;
  std::vector<Eigen::Vector3i> faces;
  for (int s = 0; s < segments; ++s) {
    const int next = (s + 1) % segments;
    faces.emplace_back(north, next, s);
    for (int r = 0; r + 1 < circles; ++r) {
      const int a = r * segments + s, b = r * segments + next, c = (r + 1) * segments + s, d = (r + 1) * segments + next;
      faces.emplace_back(a, b, d);
      faces.emplace_back(a, d, c);
    }
    faces.emplace_back(south, (circles - 1) * segments + s, (circles - 1) * segments + next);
  }
  F->resize(static_cast<Eigen::Index>(faces.size()), 3);
  for (size_t f = 0; f < faces.size(); ++f) F->row(static_cast<Eigen::Index>(f)) = faces[f].transpose();
}

double MeanDistance(const Eigen::MatrixXd& points, const Eigen::MatrixXd& V, const Eigen::MatrixXi& F) {
  const SurfaceClosestPoints surface(V, F);
  double sum = 0;
  for (Eigen::Index i = 0; i < points.rows(); ++i) sum += (surface.Find(points.row(i).transpose()).point - points.row(i).transpose()).norm();
  return sum / static_cast<double>(points.rows());
}

TEST(SurfaceClosestPoints, FindsThePointOnTheFaceBelow) {
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  Sphere(24, 48, &V, &F);
  const SurfaceClosestPoints surface(V, F);
  const SurfaceClosestPoint found = surface.Find(Eigen::Vector3d(0.3, 1.5, 0.2));
  ASSERT_GE(found.face, 0);
  EXPECT_NEAR(found.point.norm(), 1.0, 0.01);
  EXPECT_GT(found.face_normal.dot(Eigen::Vector3d(0.3, 1.5, 0.2).normalized()), 0.95);
  EXPECT_NEAR(found.barycentric.sum(), 1.0, 1e-12);
}

// An ellipsoid fitted onto the sphere lands on it, its pins held.
TEST(FitSurface, MovesAnEllipsoidOntoASphere) {
  Eigen::MatrixXd target_V, V;
  Eigen::MatrixXi target_F, F;
  Sphere(40, 80, &target_V, &target_F);
  Sphere(20, 40, &V, &F);
  V.col(0) *= 1.15;
  V.col(1) *= 0.9;
  const std::vector<int> pinned = {static_cast<int>(V.rows()) - 2};  // the north pole, onto the sphere's
  Eigen::MatrixXd pinned_positions(1, 3);
  pinned_positions << 0, 1, 0;
  const double before = MeanDistance(V, target_V, target_F);
  // Holding the shape given keeps its curvature: part of the way.
  Eigen::MatrixXd held = V;
  FitSurface(SurfaceClosestPoints(target_V, target_F), F, pinned, pinned_positions, SurfaceFitOptions{}, &held);
  EXPECT_LT(MeanDistance(held, target_V, target_F), before / 3);
  // Following the fitted shape round by round: all of it.
  SurfaceFitOptions follow;
  follow.follow_fitted_shape = true;
  const SurfaceFitResult result = FitSurface(SurfaceClosestPoints(target_V, target_F), F, pinned, pinned_positions, follow, &V);
  const double after = MeanDistance(V, target_V, target_F);
  EXPECT_GT(before, 0.05);
  EXPECT_LT(after, before / 10);
  EXPECT_NEAR(result.mean_distance_before, before, 1e-9);
  EXPECT_NEAR(result.mean_distance_after, after, 1e-9);
  EXPECT_LT((V.row(pinned[0]) - pinned_positions.row(0)).norm(), 0.01);
  EXPECT_EQ(result.trusted_vertices, V.rows());
}

// Where the normals disagree (a surface facing the other way) nothing is
// trusted and nothing moves but what the pins pull.
TEST(FitSurface, IgnoresClosestPointsFacingAway) {
  Eigen::MatrixXd target_V, V;
  Eigen::MatrixXi target_F, F;
  Sphere(20, 40, &target_V, &target_F);
  Sphere(20, 40, &V, &F);
  V *= 0.8;
  F.col(1).swap(F.col(2));  // inside out: every normal points inwards
  const Eigen::MatrixXd before = V;
  const SurfaceFitResult result = FitSurface(SurfaceClosestPoints(target_V, target_F), F, {}, Eigen::MatrixXd(0, 3), SurfaceFitOptions{}, &V);
  EXPECT_EQ(result.trusted_vertices, 0);
  EXPECT_LT((V - before).cwiseAbs().maxCoeff(), 1e-6);
}

TEST(FitSurface, IsDeterministic) {
  Eigen::MatrixXd target_V, first, second;
  Eigen::MatrixXi target_F, F;
  Sphere(30, 60, &target_V, &target_F);
  Sphere(16, 32, &first, &F);
  first.col(2) *= 1.3;
  second = first;
  FitSurface(SurfaceClosestPoints(target_V, target_F), F, {}, Eigen::MatrixXd(0, 3), SurfaceFitOptions{}, &first);
  FitSurface(SurfaceClosestPoints(target_V, target_F), F, {}, Eigen::MatrixXd(0, 3), SurfaceFitOptions{}, &second);
  EXPECT_EQ(first, second);
}

}  // namespace
}  // namespace rigcook::clone
