// Tests of InsertSurfacePoints: exact placement,
// corners and edges reused or split, surface area and orientation kept, the
// mesh stays manifold (and closed when it was), fill faces are never
// projected onto, and the Delaunay flips remove the slivers a near-edge split
// would leave.
#include "geometry/insert_surface_points.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <set>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "geometry/mesh_connectivity.h"
#include "grid_mesh.h"

namespace rigcook::clone {
namespace {

struct Mesh {
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
};

// An n by n grid of unit cells on z = 0.
Mesh Grid(int n) {
  Mesh mesh;
  GridMesh(n, 1.0, &mesh.V, &mesh.F);
  return mesh;
}

// A closed octahedron with each face split in four, pushed onto the unit sphere.
Mesh Sphere() {
  Mesh mesh;
  std::vector<Eigen::Vector3d> V = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  std::vector<Eigen::Vector3i> F = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  std::vector<Eigen::Vector3i> split;
  std::map<std::pair<int, int>, int> middle;
  auto mid = [&](int a, int b) {
    const auto key = std::minmax(a, b);
    const auto found = middle.find(key);
    if (found != middle.end()) return found->second;
    V.push_back((V[a] + V[b]).normalized());
    return middle[key] = static_cast<int>(V.size()) - 1;
  };
  for (const auto& f : F) {
    const int ab = mid(f[0], f[1]), bc = mid(f[1], f[2]), ca = mid(f[2], f[0]);
    split.push_back({f[0], ab, ca});
    split.push_back({ab, f[1], bc});
    split.push_back({ca, bc, f[2]});
    split.push_back({ab, bc, ca});
  }
  mesh.V.resize(static_cast<Eigen::Index>(V.size()), 3);
  for (size_t v = 0; v < V.size(); ++v) mesh.V.row(static_cast<Eigen::Index>(v)) = V[v];
  mesh.F.resize(static_cast<Eigen::Index>(split.size()), 3);
  for (size_t f = 0; f < split.size(); ++f) mesh.F.row(static_cast<Eigen::Index>(f)) = split[f];
  return mesh;
}

Eigen::Vector3d Normal(const Mesh& mesh, int f) {
  const Eigen::Vector3d a = mesh.V.row(mesh.F(f, 0)), b = mesh.V.row(mesh.F(f, 1)), c = mesh.V.row(mesh.F(f, 2));
  return (b - a).cross(c - a);
}

double Area(const Mesh& mesh) {
  double area = 0;
  for (int f = 0; f < mesh.F.rows(); ++f) area += 0.5 * Normal(mesh, f).norm();
  return area;
}

// Every edge has one face on each side (closed) or at most one (open), and no
// directed edge is used twice (consistent orientation).
void ExpectManifold(const Mesh& mesh, bool closed) {
  const MeshConnectivity connectivity(static_cast<int>(mesh.V.rows()), mesh.F);
  EXPECT_EQ(connectivity.non_manifold_edge_count(), 0);
  std::set<std::pair<int, int>> directed;
  for (int f = 0; f < mesh.F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) {
      EXPECT_TRUE(directed.insert({mesh.F(f, k), mesh.F(f, (k + 1) % 3)}).second) << "face " << f;
    }
  }
  if (closed) {
    for (int e = 0; e < connectivity.edge_count(); ++e) EXPECT_FALSE(connectivity.is_boundary_edge(e));
    EXPECT_EQ(mesh.V.rows() - connectivity.edge_count() + mesh.F.rows(), 2);
  }
}

double SmallestAngleAt(const Mesh& mesh, int v) {
  double smallest = M_PI;
  for (int f = 0; f < mesh.F.rows(); ++f) {
    bool touches = false;
    for (int k = 0; k < 3; ++k) touches |= mesh.F(f, k) == v;
    if (!touches) continue;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d at = mesh.V.row(mesh.F(f, k));
      const Eigen::Vector3d u = Eigen::Vector3d(mesh.V.row(mesh.F(f, (k + 1) % 3))) - at;
      const Eigen::Vector3d w = Eigen::Vector3d(mesh.V.row(mesh.F(f, (k + 2) % 3))) - at;
      smallest = std::min(smallest, std::atan2(u.cross(w).norm(), u.dot(w)));
    }
  }
  return smallest;
}

TEST(InsertSurfacePoints, PointsBecomeVerticesExactlyAndTheSurfaceIsKept) {
  Mesh mesh = Grid(8);
  const double area = Area(mesh);
  std::mt19937 random(11);
  std::uniform_real_distribution<double> coordinate(0.3, 7.7);
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 40; ++i) points.emplace_back(coordinate(random), coordinate(random), 0.01);  // a hair above
  std::vector<char> kind(static_cast<size_t>(mesh.F.rows()), 0);
  const Eigen::Index vertices_before = mesh.V.rows();
  const SurfaceInsertionResult result = InsertSurfacePoints(points, &mesh.V, &mesh.F, &kind);
  ASSERT_EQ(result.vertices.size(), points.size());
  EXPECT_EQ(kind.size(), static_cast<size_t>(mesh.F.rows()));
  EXPECT_EQ(mesh.V.rows(), vertices_before + static_cast<Eigen::Index>(result.inserted.size()));
  for (size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3d on_plane(points[i].x(), points[i].y(), 0);
    // Within the corner and edge tolerances (1% of a face's mean edge) of the projected point.
    EXPECT_LE((Eigen::Vector3d(mesh.V.row(result.vertices[i])) - on_plane).norm(), 0.01 * 1.2) << i;
  }
  for (const InsertedVertex& inserted : result.inserted) {
    // The record rebuilds the vertex from the corners it was placed between.
    Eigen::Vector3d rebuilt = Eigen::Vector3d::Zero();
    for (int k = 0; k < 3; ++k) rebuilt += inserted.barycentric[k] * Eigen::Vector3d(mesh.V.row(inserted.corners[k]));
    EXPECT_LE((rebuilt - Eigen::Vector3d(mesh.V.row(inserted.vertex))).norm(), 1e-12);
  }
  EXPECT_NEAR(Area(mesh), area, 1e-9);
  for (int f = 0; f < mesh.F.rows(); ++f) EXPECT_GT(Normal(mesh, f).z(), 0) << "face " << f << " flipped or degenerate";
  ExpectManifold(mesh, false);
}

TEST(InsertSurfacePoints, ReusesCornersAndSplitsEdges) {
  Mesh mesh = Grid(2);
  std::vector<char> kind(static_cast<size_t>(mesh.F.rows()), 0);
  // A hair from vertex (1, 1), which is vertex 4; then exactly on the edge (0,0)-(1,0).
  const std::vector<Eigen::Vector3d> points = {{1.001, 1.0, 0.0}, {0.4, 0.0, 0.0}};
  const SurfaceInsertionResult result = InsertSurfacePoints(points, &mesh.V, &mesh.F, &kind);
  EXPECT_EQ(result.vertices[0], 4);
  ASSERT_EQ(result.inserted.size(), 1u);
  EXPECT_EQ(mesh.V.rows(), 10);
  EXPECT_EQ(mesh.F.rows(), 9);  // a boundary edge: its one face split in two
  EXPECT_LE((Eigen::Vector3d(mesh.V.row(result.vertices[1])) - points[1]).norm(), 1e-12);
  EXPECT_DOUBLE_EQ(result.inserted[0].barycentric[2], 0.0);
  ExpectManifold(mesh, false);
}

TEST(InsertSurfacePoints, FlipsAwayTheSliverOfAPointNearAnEdge) {
  Mesh mesh = Grid(4);
  std::vector<char> kind(static_cast<size_t>(mesh.F.rows()), 0);
  // Inside the face (1,1), (2,1), (2,2) of cell (1, 1), 0.085 from its diagonal
  // (1,1)-(2,2): past the edge tolerance, so the face is split.
  const Eigen::Vector3d point(1.5, 1.38, 0.0);
  const SurfaceInsertionResult result = InsertSurfacePoints({point}, &mesh.V, &mesh.F, &kind);
  ASSERT_EQ(result.inserted.size(), 1u);
  EXPECT_LE((Eigen::Vector3d(mesh.V.row(result.vertices[0])) - point).norm(), 1e-12);
  // Without a flip the sliver along the diagonal has angles of about 7 degrees.
  EXPECT_GT(SmallestAngleAt(mesh, result.vertices[0]), 20.0 * M_PI / 180.0);
  ExpectManifold(mesh, false);
}

TEST(InsertSurfacePoints, KeepsAClosedSurfaceClosedAndSkipsFillFaces) {
  Mesh mesh = Sphere();
  std::vector<char> kind(static_cast<size_t>(mesh.F.rows()), 0);
  // Faces around the +z pole are "fill": a point above the pole must land elsewhere.
  for (int f = 0; f < mesh.F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) {
      if (mesh.F(f, k) == 4) kind[f] = 1;
    }
  }
  const int fill_before = static_cast<int>(std::count(kind.begin(), kind.end(), 1));
  std::vector<Eigen::Vector3d> points = {{0, 0, 1.2}, {0.3, 0.2, -0.9}, {-0.5, 0.5, 0.1}, {0.9, -0.1, 0.1}};
  const SurfaceInsertionResult result = InsertSurfacePoints(points, &mesh.V, &mesh.F, &kind);
  ExpectManifold(mesh, true);
  EXPECT_NE(result.vertices[0], 4);
  EXPECT_LT(Eigen::Vector3d(mesh.V.row(result.vertices[0])).z(), 1.0);
  // Fill faces are never projected onto or flipped; one is cut only where an
  // edge it shares with a real face is split, so each still has the pole.
  EXPECT_GE(static_cast<int>(std::count(kind.begin(), kind.end(), 1)), fill_before);
  for (int f = 0; f < mesh.F.rows(); ++f) {
    if (kind[f] != 1) continue;
    bool at_pole = false;
    for (int k = 0; k < 3; ++k) at_pole |= mesh.F(f, k) == 4;
    EXPECT_TRUE(at_pole) << "fill face " << f;
  }
  for (int f = 0; f < mesh.F.rows(); ++f) {
    const Eigen::Vector3d centre = (mesh.V.row(mesh.F(f, 0)) + mesh.V.row(mesh.F(f, 1)) + mesh.V.row(mesh.F(f, 2))).transpose() / 3;
    EXPECT_GT(Normal(mesh, f).dot(centre), 0) << "face " << f << " turned inward";
  }
}

}  // namespace
}  // namespace rigcook::clone
