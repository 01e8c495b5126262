#include "surface_topology.h"

#include <algorithm>
#include <map>

namespace rigcook::clone {

std::vector<int> FaceComponents(const MeshConnectivity& connectivity, const Eigen::MatrixXi& F,
                                int* component_count) {
  // Union-find over faces joined by an edge; non-manifold fans join all their faces.
  std::vector<int> parent(F.rows());
  for (int f = 0; f < F.rows(); ++f) parent[f] = f;
  auto find = [&](int f) {
    while (parent[f] != f) f = parent[f] = parent[parent[f]];
    return f;
  };
  for (int e = 0; e < connectivity.edge_count(); ++e) {
    const auto& faces = connectivity.edge_faces(e);
    if (faces[1] < 0) continue;
    const int a = find(faces[0]), b = find(faces[1]);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
  // Faces of a non-manifold edge beyond the first two: join them through shared vertices.
  std::vector<int> first_face_of_vertex(connectivity.vertex_count(), -1);
  if (connectivity.non_manifold_edge_count() > 0) {
    for (int f = 0; f < F.rows(); ++f) {
      for (int k = 0; k < 3; ++k) {
        const int v = F(f, k);
        const int e = connectivity.EdgeBetween(v, F(f, (k + 1) % 3));
        const auto& faces = connectivity.edge_faces(e);
        if (faces[0] == f || faces[1] == f) continue;
        const int a = find(faces[0]), b = find(f);
        if (a != b) parent[std::max(a, b)] = std::min(a, b);
      }
    }
  }
  std::vector<int> label(F.rows(), -1);
  std::vector<int> label_of_root(F.rows(), -1);
  int count = 0;
  for (int f = 0; f < F.rows(); ++f) {
    const int root = find(f);
    if (label_of_root[root] < 0) label_of_root[root] = count++;
    label[f] = label_of_root[root];
  }
  if (component_count) *component_count = count;
  return label;
}

std::vector<std::vector<int>> BoundaryLoops(const MeshConnectivity& connectivity,
                                            const Eigen::MatrixXi& F, bool* pinched) {
  // Directed boundary half-edges a -> b as the owning face winds them.
  std::multimap<int, int> next;
  for (int e = 0; e < connectivity.edge_count(); ++e) {
    if (!connectivity.is_boundary_edge(e)) continue;
    const int f = connectivity.edge_faces(e)[0];
    const auto& ends = connectivity.edge_vertices(e);
    for (int k = 0; k < 3; ++k) {
      const int a = F(f, k), b = F(f, (k + 1) % 3);
      if ((a == ends[0] && b == ends[1]) || (a == ends[1] && b == ends[0])) {
        next.emplace(a, b);
        break;
      }
    }
  }
  bool any_pinch = false;
  for (auto it = next.begin(); it != next.end();) {
    const auto range = next.equal_range(it->first);
    if (std::distance(range.first, range.second) > 1) any_pinch = true;
    it = range.second;
  }
  std::vector<std::vector<int>> loops;
  while (!next.empty()) {
    std::vector<int> loop;
    auto it = next.begin();
    const int start = it->first;
    int current = start;
    while (true) {
      auto found = next.find(current);
      if (found == next.end()) break;
      loop.push_back(current);
      const int to = found->second;
      next.erase(found);
      current = to;
      if (current == start) break;
    }
    loops.push_back(std::move(loop));
  }
  if (pinched) *pinched = any_pinch;
  return loops;
}

int EulerCharacteristic(const MeshConnectivity& connectivity, const Eigen::MatrixXi& F) {
  std::vector<char> used(connectivity.vertex_count(), 0);
  for (int f = 0; f < F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) used[F(f, k)] = 1;
  }
  const int vertices = static_cast<int>(std::count(used.begin(), used.end(), 1));
  return vertices - connectivity.edge_count() + static_cast<int>(F.rows());
}

}  // namespace rigcook::clone
