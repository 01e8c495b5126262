// Welding, topology, shortest paths and cutting on meshes built in code and
// on CesiumMan.
#include <gtest/gtest.h>

#include <cmath>

#include "character_surface.h"
#include "geometry/cut_along_loops.h"
#include "geometry/mesh_connectivity.h"
#include "geometry/shortest_paths.h"
#include "geometry/surface_topology.h"
#include "geometry/weld_vertices.h"
#include "rigcook/pipeline.h"
#include "support/recording_host.h"
#include "support/test_support.h"

namespace rigcook::clone {
namespace {

// A UV sphere whose seam column and poles are stored several times, as an
// exporter with UV seams would: welding must make it one closed surface.
void UvSphere(int rings, int segments, Eigen::MatrixXd* V, Eigen::MatrixXi* F) {
  const int columns = segments + 1;  // the seam column is duplicated
  V->resize((rings + 1) * columns, 3);
  for (int r = 0; r <= rings; ++r) {
    const double theta = M_PI * r / rings;
    for (int s = 0; s < columns; ++s) {
      const double phi = 2 * M_PI * (s % segments) / segments;
      V->row(r * columns + s) << std::sin(theta) * std::cos(phi), std::cos(theta),
          std::sin(theta) * std::sin(phi);
    }
  }
  std::vector<Eigen::Vector3i> faces;
  for (int r = 0; r < rings; ++r) {
    for (int s = 0; s < segments; ++s) {
      const int a = r * columns + s, b = a + 1, c = a + columns, d = c + 1;
      // Counter-clockwise seen from outside.
      faces.push_back({a, b, d});
      faces.push_back({a, d, c});
    }
  }
  F->resize(static_cast<Eigen::Index>(faces.size()), 3);
  for (size_t i = 0; i < faces.size(); ++i) F->row(static_cast<Eigen::Index>(i)) = faces[i].transpose();
}

int NearestVertex(const Eigen::MatrixXd& V, const Eigen::Vector3d& p) {
  int best = 0;
  for (int v = 1; v < V.rows(); ++v) {
    if ((V.row(v).transpose() - p).squaredNorm() < (V.row(best).transpose() - p).squaredNorm()) best = v;
  }
  return best;
}

TEST(WeldVertices, TurnsASeamedSphereIntoOneClosedSurface) {
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  UvSphere(12, 16, &V, &F);
  const WeldedSurface welded = WeldVertices(V, F, 1e-9);
  // 11 interior rings of 16 plus two poles.
  EXPECT_EQ(welded.V.rows(), 11 * 16 + 2);
  EXPECT_EQ(welded.collapsed_triangles, 2 * 16);  // the pole triangles
  EXPECT_EQ(welded.duplicate_triangles, 0);
  const MeshConnectivity connectivity(static_cast<int>(welded.V.rows()), welded.F);
  bool pinched = true;
  EXPECT_TRUE(BoundaryLoops(connectivity, welded.F, &pinched).empty());
  EXPECT_EQ(EulerCharacteristic(connectivity, welded.F), 2);
  EXPECT_EQ(connectivity.non_manifold_edge_count(), 0);
  int parts = 0;
  FaceComponents(connectivity, welded.F, &parts);
  EXPECT_EQ(parts, 1);
}

TEST(WeldVertices, DropsRepeatedTriangles) {
  Eigen::MatrixXd V(4, 3);
  V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 0, 0;
  Eigen::MatrixXi F(3, 3);
  F << 0, 1, 2, 0, 3, 2, 2, 1, 0;  // vertex 3 welds onto 1; the other two repeat the first
  const WeldedSurface welded = WeldVertices(V, F, 1e-6);
  EXPECT_EQ(welded.F.rows(), 1);
  EXPECT_EQ(welded.duplicate_triangles, 2);
}

TEST(SurfaceTopology, FindsBoundaryLoopsInFaceOrder) {
  // A square of two triangles: one boundary loop, counter-clockwise.
  Eigen::MatrixXi F(2, 3);
  F << 0, 1, 2, 0, 2, 3;
  const MeshConnectivity connectivity(4, F);
  bool pinched = true;
  const auto loops = BoundaryLoops(connectivity, F, &pinched);
  ASSERT_EQ(loops.size(), 1u);
  EXPECT_FALSE(pinched);
  EXPECT_EQ(loops[0].size(), 4u);
  const auto start = std::find(loops[0].begin(), loops[0].end(), 0) - loops[0].begin();
  EXPECT_EQ(loops[0][(start + 1) % 4], 1);
  EXPECT_EQ(EulerCharacteristic(connectivity, F), 1);
}

TEST(CutAlongLoops, SplitsASphereIntoTwoDisksWithAnchorsInOppositeOrder) {
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  UvSphere(24, 32, &V, &F);
  const WeldedSurface sphere = WeldVertices(V, F, 1e-9);
  const MeshConnectivity connectivity(static_cast<int>(sphere.V.rows()), sphere.F);
  // Six anchors around a tilted great circle.
  std::vector<int> anchors;
  std::vector<std::string> names;
  for (int k = 0; k < 6; ++k) {
    const double angle = 2 * M_PI * k / 6;
    anchors.push_back(NearestVertex(sphere.V, Eigen::Vector3d(std::cos(angle), 0.3 * std::sin(angle), std::sin(angle)).normalized()));
    names.push_back("a" + std::to_string(k));
  }
  const std::vector<double> costs = SilhouetteEdgeCosts(connectivity, sphere.V, sphere.F, SilhouettePlane{}, 1.0);
  std::vector<int> loop, slots;
  const std::vector<char> unused(sphere.V.rows(), 0);
  ASSERT_TRUE(TraceLoop(connectivity, costs, anchors, names, unused, &loop, &slots).ok());
  ASSERT_EQ(slots.size(), 6u);
  // The loop is simple: no vertex twice.
  std::vector<int> sorted = loop;
  std::sort(sorted.begin(), sorted.end());
  EXPECT_EQ(std::adjacent_find(sorted.begin(), sorted.end()), sorted.end());

  StatusOr<std::vector<Patch>> patches = CutAlongLoops(sphere.V, sphere.F, connectivity, {loop}, anchors);
  ASSERT_TRUE(patches.ok()) << patches.status().message();
  ASSERT_EQ(patches->size(), 2u);
  EXPECT_EQ((*patches)[0].F.rows() + (*patches)[1].F.rows(), sphere.F.rows());
  for (const Patch& patch : *patches) {
    EXPECT_EQ(static_cast<size_t>(patch.boundary.size()), loop.size());
    ASSERT_EQ(patch.boundary_markers.size(), 6u);
  }
  // One side meets the anchors as 0,1,2,...; the other as 0,5,4,...
  auto rotated = [](std::vector<int> markers) {
    std::rotate(markers.begin(), std::find(markers.begin(), markers.end(), 0), markers.end());
    return markers;
  };
  const std::vector<int> first = rotated((*patches)[0].boundary_markers);
  const std::vector<int> second = rotated((*patches)[1].boundary_markers);
  const std::vector<int> forward = {0, 1, 2, 3, 4, 5}, backward = {0, 5, 4, 3, 2, 1};
  EXPECT_TRUE((first == forward && second == backward) || (first == backward && second == forward));
}

// A torus of `around` by `tube` quads, radii 2 and 1, around the Y axis;
// vertex i * tube + j is the j-th of the i-th ring around the tube.
void Torus(int around, int tube, Eigen::MatrixXd* V, Eigen::MatrixXi* F) {
  V->resize(around * tube, 3);
  for (int i = 0; i < around; ++i) {
    for (int j = 0; j < tube; ++j) {
      const double u = 2 * M_PI * i / around, w = 2 * M_PI * j / tube;
      V->row(i * tube + j) << (2 + std::cos(w)) * std::cos(u), std::sin(w), (2 + std::cos(w)) * std::sin(u);
    }
  }
  F->resize(around * tube * 2, 3);
  int f = 0;
  for (int i = 0; i < around; ++i) {
    for (int j = 0; j < tube; ++j) {
      const int a = i * tube + j, b = ((i + 1) % around) * tube + j, c = i * tube + (j + 1) % tube,
                d = ((i + 1) % around) * tube + (j + 1) % tube;
      F->row(f++) << a, c, d;
      F->row(f++) << a, d, b;
    }
  }
}

TEST(CutAlongLoops, RefusesAPatchThatIsNotADisk) {
  // A loop that only cuts a disk out of a sphere's cap leaves... two disks;
  // a torus cut once stays an annulus: build a torus.
  const int tube = 8;
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  Torus(16, tube, &V, &F);
  const MeshConnectivity connectivity(static_cast<int>(V.rows()), F);
  EXPECT_EQ(EulerCharacteristic(connectivity, F), 0);
  std::vector<int> meridian;
  for (int j = 0; j < tube; ++j) meridian.push_back(j);  // i = 0 ring around the tube
  StatusOr<std::vector<Patch>> patches = CutAlongLoops(V, F, connectivity, {meridian}, {});
  ASSERT_FALSE(patches.ok());
  EXPECT_NE(patches.status().message().find("not a topological disk"), std::string::npos)
      << patches.status().message();
}

// A body with a handle (a limb fused to the trunk where it touched it) cannot
// be cut into disks by the loops; the surface says so before the cut does.
TEST(TargetSurface, WarnsOfHandles) {
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  // A torus: one handle.
  Torus(24, 12, &V, &F);
  testing::RecordingHost torus;
  ASSERT_TRUE(TargetSurface(MeshScene("torus", V, F), torus.host()).ok());
  EXPECT_TRUE(torus.Warned("1 handle (Euler characteristic 0")) << ::testing::PrintToString(torus.lines());
  // A sphere: none.
  UvSphere(12, 16, &V, &F);
  testing::RecordingHost sphere;
  ASSERT_TRUE(TargetSurface(MeshScene("sphere", V, F), sphere.host()).ok());
  EXPECT_FALSE(sphere.Warned("handle")) << ::testing::PrintToString(sphere.lines());
}

TEST(CesiumMan, WeldsToItsDistinctPositions) {
  RIGCOOK_REQUIRE_SHARED_ASSET(path, "khronos/cesium_man.gltf");
  PluginRegistry registry = PluginRegistry::Discover({testing::PluginDirectory()});
  Reporter reporter;
  StatusOr<Scene> scene = ReadScene(registry, path, {}, reporter);
  ASSERT_TRUE(scene.ok());
  const Primitive& primitive = scene->meshes[0].primitives[0];
  Eigen::MatrixXd V(primitive.vertex_count(), 3);
  for (size_t v = 0; v < primitive.vertex_count(); ++v) {
    V.row(static_cast<Eigen::Index>(v)) << primitive.positions[v][0], primitive.positions[v][1], primitive.positions[v][2];
  }
  Eigen::MatrixXi F(primitive.triangle_count(), 3);
  for (size_t t = 0; t < primitive.triangle_count(); ++t) {
    F.row(static_cast<Eigen::Index>(t)) << primitive.indices[3 * t], primitive.indices[3 * t + 1], primitive.indices[3 * t + 2];
  }
  const WeldedSurface welded = WeldVertices(V, F, 1e-7);
  EXPECT_EQ(welded.V.rows(), 2338);  // the asset's README: 2338 distinct positions
  const MeshConnectivity connectivity(static_cast<int>(welded.V.rows()), welded.F);
  int parts = 0;
  FaceComponents(connectivity, welded.F, &parts);
  bool pinched = false;
  const auto loops = BoundaryLoops(connectivity, welded.F, &pinched);
  std::printf("CesiumMan welded: %d vertices, %d faces, %d parts, %zu boundary loops, %d non-manifold edges, euler %d, %d collapsed, %d duplicate\n",
              static_cast<int>(welded.V.rows()), static_cast<int>(welded.F.rows()), parts, loops.size(),
              connectivity.non_manifold_edge_count(), EulerCharacteristic(connectivity, welded.F),
              welded.collapsed_triangles, welded.duplicate_triangles);
}

}  // namespace
}  // namespace rigcook::clone
