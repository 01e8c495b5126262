// Stitching separate parts along open boundaries that lie against each other.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <utility>
#include <vector>

#include "geometry/mesh_connectivity.h"
#include "geometry/stitch_boundaries.h"
#include "geometry/surface_topology.h"

namespace rigcook::clone {
namespace {

// Appends an open tube of radius `radius` around the z axis from z0 to z1,
// `segments` around and `rows` along, faces wound outwards. `twist` turns it.
void AppendTube(double radius, double z0, double z1, int segments, int rows, double twist,
                std::vector<Eigen::Vector3d>* V, std::vector<Eigen::Vector3i>* F) {
  const int base = static_cast<int>(V->size());
  for (int r = 0; r <= rows; ++r) {
    for (int s = 0; s < segments; ++s) {
      const double phi = twist + 2 * M_PI * s / segments;
      V->emplace_back(radius * std::cos(phi), radius * std::sin(phi), z0 + (z1 - z0) * r / rows);
    }
  }
  for (int r = 0; r < rows; ++r) {
    for (int s = 0; s < segments; ++s) {
      const int a = base + r * segments + s, b = base + r * segments + (s + 1) % segments;
      const int c = a + segments, d = b + segments;
      F->emplace_back(a, b, d);
      F->emplace_back(a, d, c);
    }
  }
}

struct Mesh {
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  std::vector<int> part;
};

Mesh Build(const std::vector<Eigen::Vector3d>& positions, const std::vector<Eigen::Vector3i>& faces) {
  Mesh mesh;
  mesh.V.resize(static_cast<Eigen::Index>(positions.size()), 3);
  for (size_t v = 0; v < positions.size(); ++v) mesh.V.row(static_cast<Eigen::Index>(v)) = positions[v];
  mesh.F.resize(static_cast<Eigen::Index>(faces.size()), 3);
  for (size_t f = 0; f < faces.size(); ++f) mesh.F.row(static_cast<Eigen::Index>(f)) = faces[f];
  const MeshConnectivity connectivity(static_cast<int>(mesh.V.rows()), mesh.F);
  int parts = 0;
  mesh.part = FaceComponents(connectivity, mesh.F, &parts);
  return mesh;
}

// Every edge of F used by at most two faces, in opposite directions when two.
bool ConsistentlyOriented(const Eigen::MatrixXi& F) {
  std::map<std::pair<int, int>, int> directed;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) {
      if (++directed[{F(f, k), F(f, (k + 1) % 3)}] > 1) return false;
    }
  }
  return true;
}

TEST(StitchBoundaries, ZipsTwoTubesWithDifferentResolutions) {
  std::vector<Eigen::Vector3d> V;
  std::vector<Eigen::Vector3i> F;
  AppendTube(1.0, 0.0, 1.0, 16, 4, 0.0, &V, &F);
  // The upper tube starts 2 mm above and 1 mm inside, with other vertices.
  AppendTube(0.999, 1.002, 2.0, 23, 5, 0.3, &V, &F);
  const Mesh mesh = Build(V, F);
  const StitchResult result = StitchOpenBoundaries(mesh.V, mesh.F, mesh.part, 0.01 * 2.8);
  ASSERT_EQ(result.seams.size(), 1u);
  EXPECT_EQ(result.seams[0].loop_vertices, 16 + 23);
  EXPECT_LT(result.seams[0].gap, 0.022) << "the 16-gon's chords sag 0.019 below its circle";
  EXPECT_EQ(result.bridge_faces.rows(), 16 + 23);
  Eigen::MatrixXi all(mesh.F.rows() + result.bridge_faces.rows(), 3);
  all << mesh.F, result.bridge_faces;
  EXPECT_TRUE(ConsistentlyOriented(all));
  const MeshConnectivity connectivity(static_cast<int>(mesh.V.rows()), all);
  EXPECT_EQ(connectivity.non_manifold_edge_count(), 0);
  int parts = 0;
  FaceComponents(connectivity, all, &parts);
  EXPECT_EQ(parts, 1);
  bool pinched = true;
  EXPECT_EQ(BoundaryLoops(connectivity, all, &pinched).size(), 2u) << "the two far ends stay open";
  EXPECT_FALSE(pinched);
  // Every bridge face is a real triangle joining the two loops.
  for (Eigen::Index f = 0; f < result.bridge_faces.rows(); ++f) {
    int lower = 0;
    for (int k = 0; k < 3; ++k) lower += mesh.V(result.bridge_faces(f, k), 2) < 1.001 ? 1 : 0;
    EXPECT_TRUE(lower == 1 || lower == 2) << "face " << f;
  }
}

TEST(StitchBoundaries, LeavesDistantOrMismatchedBoundariesAlone) {
  {  // A gap wider than the tolerance.
    std::vector<Eigen::Vector3d> V;
    std::vector<Eigen::Vector3i> F;
    AppendTube(1.0, 0.0, 1.0, 16, 2, 0.0, &V, &F);
    AppendTube(1.0, 1.1, 2.0, 16, 2, 0.0, &V, &F);
    const Mesh mesh = Build(V, F);
    EXPECT_TRUE(StitchOpenBoundaries(mesh.V, mesh.F, mesh.part, 0.05).seams.empty());
  }
  {  // A small tube standing on the rim of a large one: radii differ.
    std::vector<Eigen::Vector3d> V;
    std::vector<Eigen::Vector3i> F;
    AppendTube(1.0, 0.0, 1.0, 32, 2, 0.0, &V, &F);
    AppendTube(0.004, 1.0, 1.5, 8, 2, 0.0, &V, &F);
    const Mesh mesh = Build(V, F);
    EXPECT_TRUE(StitchOpenBoundaries(mesh.V, mesh.F, mesh.part, 0.05).seams.empty());
  }
  {  // Two ends of one part (a bent tube would close into a handle): never stitched.
    std::vector<Eigen::Vector3d> V;
    std::vector<Eigen::Vector3i> F;
    AppendTube(1.0, 0.0, 0.001, 16, 1, 0.0, &V, &F);
    const Mesh mesh = Build(V, F);
    EXPECT_TRUE(StitchOpenBoundaries(mesh.V, mesh.F, mesh.part, 0.05).seams.empty());
  }
  {  // The upper part wound inside out: the loops run the same way.
    std::vector<Eigen::Vector3d> V;
    std::vector<Eigen::Vector3i> F;
    AppendTube(1.0, 0.0, 1.0, 16, 2, 0.0, &V, &F);
    const size_t first = F.size();
    AppendTube(1.0, 1.001, 2.0, 16, 2, 0.1, &V, &F);
    for (size_t f = first; f < F.size(); ++f) std::swap(F[f][1], F[f][2]);
    const Mesh mesh = Build(V, F);
    EXPECT_TRUE(StitchOpenBoundaries(mesh.V, mesh.F, mesh.part, 0.05).seams.empty());
  }
}

}  // namespace
}  // namespace rigcook::clone
