// Tests of SubdivideMidpoints: four pieces per face, one new vertex per edge
// exactly halfway, the surface (area, orientation, closedness) kept, and the
// piece kinds inherited.
#include "geometry/subdivide_midpoints.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "geometry/mesh_connectivity.h"
#include "grid_mesh.h"

namespace rigcook::clone {
namespace {

double Area(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F) {
  double area = 0;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
    area += 0.5 * (b - a).cross(c - a).norm();
  }
  return area;
}

TEST(SubdivideMidpoints, QuartersFacesAndKeepsTheSurface) {
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  GridMesh(3, 0.5, &V, &F);
  V.col(2) = 0.1 * V.col(0).cwiseProduct(V.col(1));  // not flat
  const double area = Area(V, F);
  const MeshConnectivity before(static_cast<int>(V.rows()), F);
  const Eigen::Index vertices = V.rows(), faces = F.rows();
  std::vector<char> kind(static_cast<size_t>(faces), 0);
  kind[4] = 1;
  const Eigen::MatrixXi old_F = F;
  const std::vector<InsertedVertex> inserted = SubdivideMidpoints(&V, &F, &kind);
  EXPECT_EQ(static_cast<int>(inserted.size()), before.edge_count());
  EXPECT_EQ(V.rows(), vertices + before.edge_count());
  EXPECT_EQ(F.rows(), 4 * faces);
  ASSERT_EQ(kind.size(), static_cast<size_t>(F.rows()));
  for (const InsertedVertex& vertex : inserted) {
    EXPECT_LE((V.row(vertex.vertex) - 0.5 * (V.row(vertex.corners[0]) + V.row(vertex.corners[1]))).norm(), 1e-15);
    EXPECT_DOUBLE_EQ(vertex.barycentric.sum(), 1.0);
  }
  EXPECT_NEAR(Area(V, F), area, 1e-12);  // the pieces of a planar triangle tile it exactly
  const MeshConnectivity after(static_cast<int>(V.rows()), F);
  EXPECT_EQ(after.non_manifold_edge_count(), 0);
  EXPECT_EQ(after.edge_count(), 2 * before.edge_count() + 3 * static_cast<int>(faces));
  // Every piece faces the way its parent did; the pieces of face 4 are of its kind.
  for (Eigen::Index f = 0; f < faces; ++f) {
    const Eigen::Vector3d a = V.row(old_F(f, 0)), b = V.row(old_F(f, 1)), c = V.row(old_F(f, 2));
    const Eigen::Vector3d parent = (b - a).cross(c - a);
    for (const Eigen::Index piece : {f, faces + 3 * f, faces + 3 * f + 1, faces + 3 * f + 2}) {
      const Eigen::Vector3d p = V.row(F(piece, 0)), q = V.row(F(piece, 1)), r = V.row(F(piece, 2));
      EXPECT_GT((q - p).cross(r - p).dot(parent), 0) << "piece " << piece;
      EXPECT_EQ(kind[static_cast<size_t>(piece)], f == 4 ? 1 : 0) << "piece " << piece;
    }
  }
}

}  // namespace
}  // namespace rigcook::clone
