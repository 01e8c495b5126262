#include "shortest_paths.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <queue>

#include <Eigen/Geometry>

#include "closest_point.h"
#include "geometry/parallel_for.h"
#include "geometry/point_tree.h"

namespace rigcook::clone {
namespace {

// Edges a thread at least for the per-edge costs (each edge's cost is its own).
constexpr int64_t kMinEdgesPerThread = 16384;

}  // namespace

StatusOr<std::vector<int>> ShortestEdgePath(const MeshConnectivity& connectivity,
                                            const std::vector<double>& edge_costs, int source,
                                            int target, const std::vector<char>& blocked) {
  const int count = connectivity.vertex_count();
  std::vector<double> distance(count, std::numeric_limits<double>::infinity());
  std::vector<int> previous(count, -1);
  using Entry = std::pair<double, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> queue;
  distance[source] = 0;
  queue.push({0.0, source});
  while (!queue.empty()) {
    const auto [d, v] = queue.top();
    queue.pop();
    if (d > distance[v]) continue;
    if (v == target) break;
    const int* begin = connectivity.neighbours_begin(v);
    const int degree = static_cast<int>(connectivity.neighbours_end(v) - begin);
    for (int slot = 0; slot < degree; ++slot) {
      const int w = begin[slot];
      if (blocked[w] && w != target) continue;
      const double candidate = d + edge_costs[connectivity.neighbour_edge(v, slot)];
      // Ties break towards the lower predecessor index: deterministic paths.
      if (candidate < distance[w] || (candidate == distance[w] && v < previous[w])) {
        distance[w] = candidate;
        previous[w] = v;
        queue.push({candidate, w});
      }
    }
  }
  if (!std::isfinite(distance[target])) return Status(StatusCode::kNotFound, "no path");
  std::vector<int> path;
  for (int v = target; v != -1; v = previous[v]) path.push_back(v);
  std::reverse(path.begin(), path.end());
  return path;
}

std::vector<double> SilhouetteEdgeCosts(const MeshConnectivity& connectivity,
                                        const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                                        const SilhouettePlane& plane, double floor) {
  const Eigen::Vector3d& view = plane.normal;
  const double view_length = view.norm();
  std::vector<double> costs(connectivity.edge_count());
  auto face_normal = [&](int f) -> Eigen::Vector3d {
    const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
    const Eigen::Vector3d n = (b - a).cross(c - a);
    const double length = n.norm();
    return length > 0 ? Eigen::Vector3d(n / length) : Eigen::Vector3d::Zero();
  };
  ParallelFor(connectivity.edge_count(), kMinEdgesPerThread, [&](int64_t begin, int64_t end) {
    for (int e = static_cast<int>(begin); e < static_cast<int>(end); ++e) {
      const auto& ends = connectivity.edge_vertices(e);
      const double length = (V.row(ends[0]) - V.row(ends[1])).norm();
      double facing = 0;
      if (view_length > 0) {
        const auto& faces = connectivity.edge_faces(e);
        Eigen::Vector3d n = face_normal(faces[0]);
        if (faces[1] >= 0) n += face_normal(faces[1]);
        const double n_length = n.norm();
        if (n_length > 0) facing = std::fabs(n.dot(view)) / (n_length * view_length);
      }
      double off_plane = 0;
      if (view_length > 0 && plane.weight > 0) {
        const Eigen::Vector3d middle = 0.5 * (V.row(ends[0]) + V.row(ends[1])).transpose();
        off_plane = plane.weight * std::fabs((middle - plane.point).dot(view) / view_length) / plane.scale;
      }
      costs[e] = length * (floor + facing + off_plane);
    }
  });
  return costs;
}

Status TraceLoop(const MeshConnectivity& connectivity, const std::vector<double>& edge_costs,
                 const std::vector<int>& anchors, const std::vector<std::string>& anchor_names,
                 const std::vector<char>& already_used, std::vector<int>* loop_vertices,
                 std::vector<int>* anchor_slots) {
  std::vector<char> blocked = already_used;
  for (int anchor : anchors) blocked[anchor] = 1;
  loop_vertices->clear();
  anchor_slots->clear();
  const size_t count = anchors.size();
  for (size_t k = 0; k < count; ++k) {
    const int from = anchors[k];
    const int to = anchors[(k + 1) % count];
    if (from == to) {
      return InvalidInput("", "anchors '" + anchor_names[k] + "' and '" + anchor_names[(k + 1) % count] + "'",
                          "snap to the same vertex; move them apart");
    }
    StatusOr<std::vector<int>> path = ShortestEdgePath(connectivity, edge_costs, from, to, blocked);
    if (!path.ok()) {
      return InvalidInput("", "cut from '" + anchor_names[k] + "' to '" + anchor_names[(k + 1) % count] + "'",
                          "no surface path joins them without crossing or touching the loop traced so far");
    }
    anchor_slots->push_back(static_cast<int>(loop_vertices->size()));
    // The path includes both ends; the next path starts at `to`.
    for (size_t i = 0; i + 1 < path->size(); ++i) {
      loop_vertices->push_back((*path)[i]);
      blocked[(*path)[i]] = 1;
    }
  }
  return Status::Ok();
}

std::vector<double> GuidedEdgeCosts(const MeshConnectivity& connectivity, const Eigen::MatrixXd& V,
                                    const std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>>& guide,
                                    double scale, double floor) {
  std::vector<double> costs(static_cast<size_t>(connectivity.edge_count()));
  // Segments are looked up through their midpoints: a midpoint within reach
  // of the query can be the nearest only if its segment is, so the nearest
  // few midpoints' segments are measured exactly.
  Eigen::MatrixXd middles(static_cast<Eigen::Index>(guide.size()), 3);
  for (size_t i = 0; i < guide.size(); ++i) middles.row(static_cast<Eigen::Index>(i)) = 0.5 * (guide[i].first + guide[i].second).transpose();
  const PointTree tree(middles);
  constexpr size_t kCandidates = 8;
  constexpr double kFarSegments = 4;
  ParallelFor(connectivity.edge_count(), kMinEdgesPerThread, [&](int64_t begin, int64_t end) {
    Eigen::Index found[kCandidates];
    double found_distances[kCandidates];
    for (int e = static_cast<int>(begin); e < static_cast<int>(end); ++e) {
      const auto& ends = connectivity.edge_vertices(e);
      const Eigen::Vector3d a = V.row(ends[0]).transpose(), b = V.row(ends[1]).transpose();
      const Eigen::Vector3d middle = 0.5 * (a + b);
      double nearest = 0;
      if (!tree.empty()) {
        // Far from the guide the nearest midpoint's distance is close enough
        // (within half a segment): such edges are never on the path.
        tree.Nearest(middle.data(), 1, found, found_distances);
        nearest = std::sqrt(found_distances[0]);
        if (nearest > kFarSegments * scale) {
          const double d = nearest / scale;
          costs[static_cast<size_t>(e)] = (a - b).norm() * (floor + d * d);
          continue;
        }
        const size_t count = std::min(kCandidates, guide.size());
        tree.Nearest(middle.data(), count, found, found_distances);
        nearest = std::numeric_limits<double>::max();
        for (size_t k = 0; k < count; ++k) {
          const auto& [p, q] = guide[static_cast<size_t>(found[k])];
          const double t = ClosestSegmentParameter(middle, p, q);
          nearest = std::min(nearest, (p + t * (q - p) - middle).norm());
        }
      }
      const double d = nearest / scale;
      costs[static_cast<size_t>(e)] = (a - b).norm() * (floor + d * d);
    }
  });
  return costs;
}

}  // namespace rigcook::clone
