// Tests of SimplifySurface: about the vertex budget, the surface still closed
// and manifold (every edge between exactly two faces), close to the original,
// and the same result every time.
#include "geometry/simplify_surface.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <utility>

namespace rigcook::clone {
namespace {

// A latitude-longitude sphere of radius 1 with `rings` bands of `segments`.
void Sphere(int rings, int segments, Eigen::MatrixXd* V, Eigen::MatrixXi* F) {
  V->resize((rings - 1) * segments + 2, 3);
  V->row(0) << 0, 0, 1;
  for (int r = 1; r < rings; ++r) {
    const double theta = M_PI * r / rings;
    for (int s = 0; s < segments; ++s) {
      const double phi = 2 * M_PI * s / segments;
      V->row(1 + (r - 1) * segments + s) << std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta);
    }
  }
  const int south = static_cast<int>(V->rows()) - 1;
  V->row(south) << 0, 0, -1;
  auto at = [&](int r, int s) { return 1 + (r - 1) * segments + (s % segments); };
  std::vector<Eigen::Vector3i> faces;
  for (int s = 0; s < segments; ++s) {
    faces.emplace_back(0, at(1, s), at(1, s + 1));
    faces.emplace_back(south, at(rings - 1, s + 1), at(rings - 1, s));
    for (int r = 1; r + 1 < rings; ++r) {
      faces.emplace_back(at(r, s), at(r + 1, s), at(r + 1, s + 1));
      faces.emplace_back(at(r, s), at(r + 1, s + 1), at(r, s + 1));
    }
  }
  F->resize(static_cast<Eigen::Index>(faces.size()), 3);
  for (size_t f = 0; f < faces.size(); ++f) F->row(static_cast<Eigen::Index>(f)) = faces[f].transpose();
}

// Faces per undirected edge.
std::map<std::pair<int, int>, int> EdgeFaces(const Eigen::MatrixXi& F) {
  std::map<std::pair<int, int>, int> count;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const int a = F(f, k), b = F(f, (k + 1) % 3);
      ++count[{std::min(a, b), std::max(a, b)}];
    }
  }
  return count;
}

TEST(SimplifySurface, MeetsTheBudgetAndKeepsAClosedSurfaceClose) {
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  Sphere(100, 200, &V, &F);  // 19,802 vertices
  const SimplifiedSurface simplified = SimplifySurface(V, F, 2000);
  EXPECT_LE(simplified.V.rows(), 2020);  // about the budget: a closed surface has F / 2 + 2 vertices
  EXPECT_GE(simplified.V.rows(), 1800);
  for (const auto& [edge, faces] : EdgeFaces(simplified.F)) {
    ASSERT_EQ(faces, 2) << "edge " << edge.first << "-" << edge.second;
  }
  for (Eigen::Index f = 0; f < simplified.F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) ASSERT_LT(simplified.F(f, k), simplified.V.rows());
  }
  // Every vertex is one of the sphere's, and every face's centre close to it.
  double worst = 0;
  for (Eigen::Index f = 0; f < simplified.F.rows(); ++f) {
    const Eigen::Vector3d centre = (simplified.V.row(simplified.F(f, 0)) + simplified.V.row(simplified.F(f, 1)) +
                                    simplified.V.row(simplified.F(f, 2))) / 3;
    worst = std::max(worst, 1 - centre.norm());
  }
  EXPECT_LT(worst, 0.01);
  for (Eigen::Index v = 0; v < simplified.V.rows(); ++v) EXPECT_NEAR(simplified.V.row(v).norm(), 1.0, 1e-12);
  // The same every time.
  const SimplifiedSurface again = SimplifySurface(V, F, 2000);
  EXPECT_EQ(again.V, simplified.V);
  EXPECT_EQ(again.F, simplified.F);
}

// Thin sheets back to back (a flattened ellipsoid, a ribbon) folded onto each
// other by the collapses leave no edge between more than two faces: without
// dropping the folded pairs, the two thinnest at 30 vertices keep 1 and 2.
TEST(SimplifySurface, LeavesNoFoldedSheets) {
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  for (double thickness : {0.1, 0.02, 0.002, 1e-5}) {
    for (int budget : {30, 100, 300}) {
      Sphere(60, 120, &V, &F);
      V.col(2) *= thickness;
      V.col(1) *= 0.1;
      const SimplifiedSurface simplified = SimplifySurface(V, F, budget);
      int bad = 0;
      for (const auto& [edge, faces] : EdgeFaces(simplified.F)) bad += faces > 2;
      EXPECT_EQ(bad, 0) << thickness << " " << budget;
    }
  }
}

TEST(SimplifySurface, AMeshWithinTheBudgetIsKept) {
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  Sphere(10, 20, &V, &F);
  Eigen::MatrixXd with_unused(V.rows() + 1, 3);
  with_unused << V, Eigen::RowVector3d(5, 5, 5);
  const SimplifiedSurface kept = SimplifySurface(with_unused, F, 1000);
  EXPECT_EQ(kept.V, V);
  EXPECT_EQ(kept.F, F);
  EXPECT_EQ(kept.relative_error, 0);
}

}  // namespace
}  // namespace rigcook::clone
