// Edge and vertex adjacency of a triangle mesh, in flat arrays.
//
// Built once from F (F by 3, V vertices) in O(F log F): every undirected edge
// gets an id and up to two incident faces; an edge used by more than two faces
// is non-manifold and counted. Neighbours of a vertex are stored sorted, with
// the id of the connecting edge, so EdgeBetween() is a binary search.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace rigcook::clone {

class MeshConnectivity {
 public:
  MeshConnectivity(int vertex_count, const Eigen::MatrixXi& F);

  int vertex_count() const { return vertex_count_; }
  int edge_count() const { return static_cast<int>(edges_.size()); }

  // The vertices joined to v, ascending, and the edge to each.
  const int* neighbours_begin(int v) const { return neighbour_.data() + neighbour_start_[v]; }
  const int* neighbours_end(int v) const { return neighbour_.data() + neighbour_start_[v + 1]; }
  int neighbour_edge(int v, int slot) const { return neighbour_edge_[neighbour_start_[v] + slot]; }

  // Edge id joining a and b, or -1.
  int EdgeBetween(int a, int b) const;
  const std::array<int, 2>& edge_vertices(int edge) const { return edges_[edge]; }
  // Incident faces of an edge: [0] always valid, [1] -1 on a boundary edge.
  const std::array<int, 2>& edge_faces(int edge) const { return edge_faces_[edge]; }
  int non_manifold_edge_count() const { return non_manifold_edges_; }
  bool is_boundary_edge(int edge) const { return edge_faces_[edge][1] < 0; }

 private:
  int vertex_count_;
  std::vector<std::array<int, 2>> edges_;       // a < b
  std::vector<std::array<int, 2>> edge_faces_;
  std::vector<int> neighbour_start_;            // V + 1
  std::vector<int> neighbour_;
  std::vector<int> neighbour_edge_;
  int non_manifold_edges_ = 0;
};

}  // namespace rigcook::clone
