#include "cut_along_loops.h"

#include <algorithm>
#include <map>

#include "surface_topology.h"

namespace rigcook::clone {

StatusOr<std::vector<Patch>> CutAlongLoops(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                                           const MeshConnectivity& connectivity,
                                           const std::vector<std::vector<int>>& loops,
                                           const std::vector<int>& markers) {
  std::vector<char> cut(connectivity.edge_count(), 0);
  for (size_t l = 0; l < loops.size(); ++l) {
    const std::vector<int>& loop = loops[l];
    for (size_t i = 0; i < loop.size(); ++i) {
      const int edge = connectivity.EdgeBetween(loop[i], loop[(i + 1) % loop.size()]);
      if (edge < 0) {
        return Internal("cut loop " + std::to_string(l) + ": step " + std::to_string(i) +
                        " is not a mesh edge");
      }
      cut[edge] = 1;
    }
  }
  // Flood fill faces across uncut manifold edges.
  std::vector<int> label(F.rows(), -1);
  int patch_count = 0;
  std::vector<int> stack;
  for (int seed = 0; seed < F.rows(); ++seed) {
    if (label[seed] >= 0) continue;
    label[seed] = patch_count;
    stack.assign(1, seed);
    while (!stack.empty()) {
      const int f = stack.back();
      stack.pop_back();
      for (int k = 0; k < 3; ++k) {
        const int edge = connectivity.EdgeBetween(F(f, k), F(f, (k + 1) % 3));
        if (cut[edge]) continue;
        for (int neighbour : connectivity.edge_faces(edge)) {
          if (neighbour >= 0 && label[neighbour] < 0) {
            label[neighbour] = patch_count;
            stack.push_back(neighbour);
          }
        }
      }
    }
    ++patch_count;
  }
  std::map<int, int> marker_of_vertex;
  for (size_t m = 0; m < markers.size(); ++m) marker_of_vertex.emplace(markers[m], static_cast<int>(m));

  std::vector<Patch> patches(patch_count);
  std::vector<int> local(V.rows(), -1);
  for (int p = 0; p < patch_count; ++p) {
    Patch& patch = patches[p];
    for (int f = 0; f < F.rows(); ++f) {
      if (label[f] == p) patch.mesh_face.push_back(f);
    }
    patch.F.resize(static_cast<Eigen::Index>(patch.mesh_face.size()), 3);
    for (size_t i = 0; i < patch.mesh_face.size(); ++i) {
      for (int k = 0; k < 3; ++k) {
        const int v = F(patch.mesh_face[i], k);
        if (local[v] < 0) {
          local[v] = static_cast<int>(patch.mesh_vertex.size());
          patch.mesh_vertex.push_back(v);
        }
        patch.F(static_cast<Eigen::Index>(i), k) = local[v];
      }
    }
    patch.V.resize(static_cast<Eigen::Index>(patch.mesh_vertex.size()), 3);
    for (size_t i = 0; i < patch.mesh_vertex.size(); ++i) {
      patch.V.row(static_cast<Eigen::Index>(i)) = V.row(patch.mesh_vertex[i]);
    }
    for (int v : patch.mesh_vertex) local[v] = -1;

    const MeshConnectivity patch_connectivity(static_cast<int>(patch.V.rows()), patch.F);
    bool pinched = false;
    const std::vector<std::vector<int>> boundaries = BoundaryLoops(patch_connectivity, patch.F, &pinched);
    const int euler = EulerCharacteristic(patch_connectivity, patch.F);
    const std::string object = "patch " + std::to_string(p) + " (" + std::to_string(patch.F.rows()) + " triangles)";
    if (patch_connectivity.non_manifold_edge_count() > 0) {
      return InvalidInput("", object, "has non-manifold edges; it cannot be flattened");
    }
    if (boundaries.size() != 1 || pinched || euler != 1) {
      return InvalidInput("", object,
                          "is not a topological disk: " + std::to_string(boundaries.size()) +
                              " boundary loop(s), Euler characteristic " + std::to_string(euler) +
                              (pinched ? ", a pinched boundary" : "") +
                              " (a disk has 1 and 1); add cut loops or landmarks so that every "
                              "patch is a disk");
    }
    const std::vector<int>& loop = boundaries.front();
    patch.boundary.resize(static_cast<Eigen::Index>(loop.size()));
    for (size_t i = 0; i < loop.size(); ++i) patch.boundary[static_cast<Eigen::Index>(i)] = loop[i];
    for (size_t i = 0; i < loop.size(); ++i) {
      const auto marker = marker_of_vertex.find(patch.mesh_vertex[loop[i]]);
      if (marker == marker_of_vertex.end()) continue;
      patch.boundary_markers.push_back(marker->second);
      patch.boundary_marker_slots.push_back(static_cast<int>(i));
    }
  }
  return patches;
}

}  // namespace rigcook::clone
