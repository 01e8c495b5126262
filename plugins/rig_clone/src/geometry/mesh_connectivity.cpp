#include "mesh_connectivity.h"

#include <algorithm>

namespace rigcook::clone {

MeshConnectivity::MeshConnectivity(int vertex_count, const Eigen::MatrixXi& F)
    : vertex_count_(vertex_count) {
  // Half-edges bucketed by their lower vertex (a counting sort), then each
  // small bucket sorted by (higher vertex, face): O(F) for meshes of bounded degree.
  struct HalfEdge {
    int high, face;
  };
  std::vector<int> bucket_start(static_cast<size_t>(vertex_count) + 1, 0);
  for (int f = 0; f < F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const int a = F(f, k), b = F(f, (k + 1) % 3);
      if (a != b) ++bucket_start[std::min(a, b) + 1];
    }
  }
  for (int v = 0; v < vertex_count; ++v) bucket_start[v + 1] += bucket_start[v];
  std::vector<HalfEdge> half_edges(static_cast<size_t>(bucket_start.back()));
  std::vector<int> fill_at(bucket_start.begin(), bucket_start.end() - 1);
  for (int f = 0; f < F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const int a = F(f, k), b = F(f, (k + 1) % 3);
      if (a != b) half_edges[fill_at[std::min(a, b)]++] = {std::max(a, b), f};
    }
  }
  edges_.reserve(half_edges.size() / 2 + 1);
  edge_faces_.reserve(half_edges.size() / 2 + 1);
  for (int low = 0; low < vertex_count; ++low) {
    const auto begin = half_edges.begin() + bucket_start[low];
    const auto end = half_edges.begin() + bucket_start[low + 1];
    std::sort(begin, end, [](const HalfEdge& x, const HalfEdge& y) {
      return x.high != y.high ? x.high < y.high : x.face < y.face;
    });
    for (auto i = begin; i != end;) {
      auto j = i;
      while (j != end && j->high == i->high) ++j;
      edges_.push_back({low, i->high});
      edge_faces_.push_back({i->face, j - i > 1 ? (i + 1)->face : -1});
      if (j - i > 2) ++non_manifold_edges_;
      i = j;
    }
  }
  std::vector<int> degree(vertex_count + 1, 0);
  for (const auto& edge : edges_) {
    ++degree[edge[0]];
    ++degree[edge[1]];
  }
  neighbour_start_.assign(vertex_count + 1, 0);
  for (int v = 0; v < vertex_count; ++v) neighbour_start_[v + 1] = neighbour_start_[v] + degree[v];
  neighbour_.resize(neighbour_start_.back());
  neighbour_edge_.resize(neighbour_start_.back());
  std::vector<int> fill(neighbour_start_.begin(), neighbour_start_.end() - 1);
  // Edges are sorted by (low, high), so each vertex's neighbours arrive ascending
  // for the "high" side; sort each list afterwards to cover both sides.
  for (int e = 0; e < static_cast<int>(edges_.size()); ++e) {
    const int a = edges_[e][0], b = edges_[e][1];
    neighbour_[fill[a]] = b;
    neighbour_edge_[fill[a]++] = e;
    neighbour_[fill[b]] = a;
    neighbour_edge_[fill[b]++] = e;
  }
  std::vector<std::pair<int, int>> scratch;
  for (int v = 0; v < vertex_count; ++v) {
    scratch.clear();
    for (int i = neighbour_start_[v]; i < neighbour_start_[v + 1]; ++i) {
      scratch.push_back({neighbour_[i], neighbour_edge_[i]});
    }
    std::sort(scratch.begin(), scratch.end());
    for (size_t i = 0; i < scratch.size(); ++i) {
      neighbour_[neighbour_start_[v] + i] = scratch[i].first;
      neighbour_edge_[neighbour_start_[v] + i] = scratch[i].second;
    }
  }
}

int MeshConnectivity::EdgeBetween(int a, int b) const {
  if (a < 0 || a >= vertex_count_) return -1;
  const int* begin = neighbours_begin(a);
  const int* end = neighbours_end(a);
  const int* found = std::lower_bound(begin, end, b);
  if (found == end || *found != b) return -1;
  return neighbour_edge(a, static_cast<int>(found - begin));
}

}  // namespace rigcook::clone
