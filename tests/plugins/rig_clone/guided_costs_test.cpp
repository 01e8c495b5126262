// Tests of GuidedEdgeCosts: a shortest path under them follows a guide curve
// traced elsewhere, where plain edge lengths would cut straight across.
#include <gtest/gtest.h>

#include <cmath>
#include <utility>
#include <vector>

#include "geometry/mesh_connectivity.h"
#include "geometry/shortest_paths.h"
#include "grid_mesh.h"

namespace rigcook::clone {
namespace {

constexpr int kCells = 40;

// The arc y = 0.5 + 0.3 sin(pi x) from (0, 0.5) to (1, 0.5), a hair above the plane.
Eigen::Vector3d Arc(double x) { return {x, 0.5 + 0.3 * std::sin(M_PI * x), 0.004}; }

double DistanceToArc(const Eigen::Vector3d& p) {
  double best = 1e9;
  for (int i = 0; i <= 2000; ++i) best = std::min(best, (Eigen::Vector3d(Arc(i / 2000.0).x(), Arc(i / 2000.0).y(), 0) - p).norm());
  return best;
}

TEST(GuidedEdgeCosts, ShortestPathFollowsTheGuide) {
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  GridMesh(kCells, 1.0 / kCells, &V, &F);  // on [0, 1]^2
  const MeshConnectivity connectivity(static_cast<int>(V.rows()), F);
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> guide;
  for (int i = 0; i < 57; ++i) guide.emplace_back(Arc(i / 57.0), Arc((i + 1) / 57.0));  // its own, coarser polyline
  const int source = (kCells / 2) * (kCells + 1), target = source + kCells;  // (0, 0.5) and (1, 0.5)
  const std::vector<char> blocked(static_cast<size_t>(V.rows()), 0);
  const double cell = 1.0 / kCells;

  const std::vector<double> guided = GuidedEdgeCosts(connectivity, V, guide, cell, 0.001);
  const StatusOr<std::vector<int>> path = ShortestEdgePath(connectivity, guided, source, target, blocked);
  ASSERT_TRUE(path.ok()) << path.status().message();
  double worst = 0;
  for (int v : *path) worst = std::max(worst, DistanceToArc(V.row(v).transpose()));
  EXPECT_LT(worst, cell);  // within one cell of the curve all along

  std::vector<double> lengths(static_cast<size_t>(connectivity.edge_count()));
  for (int e = 0; e < connectivity.edge_count(); ++e) {
    const auto& ends = connectivity.edge_vertices(e);
    lengths[e] = (V.row(ends[0]) - V.row(ends[1])).norm();
  }
  const StatusOr<std::vector<int>> straight = ShortestEdgePath(connectivity, lengths, source, target, blocked);
  ASSERT_TRUE(straight.ok());
  double straight_worst = 0;
  for (int v : *straight) straight_worst = std::max(straight_worst, DistanceToArc(V.row(v).transpose()));
  EXPECT_GT(straight_worst, 0.2);  // the control: without the guide the path cuts across
}

}  // namespace
}  // namespace rigcook::clone
