#include "geometry/simplify_surface.h"

#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

#include <meshoptimizer.h>

namespace rigcook::clone {

SimplifiedSurface SimplifySurface(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, Eigen::Index target_vertices) {
  const size_t vertex_count = static_cast<size_t>(V.rows());
  std::vector<float> positions(3 * vertex_count);
  for (size_t v = 0; v < vertex_count; ++v) {
    for (int k = 0; k < 3; ++k) positions[3 * v + static_cast<size_t>(k)] = static_cast<float>(V(static_cast<Eigen::Index>(v), k));
  }
  std::vector<uint32_t> indices(3 * static_cast<size_t>(F.rows()));
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) indices[3 * static_cast<size_t>(f) + static_cast<size_t>(k)] = static_cast<uint32_t>(F(f, k));
  }
  SimplifiedSurface result;
  // A closed mesh has about twice as many faces as vertices.
  const size_t target_indices = 6 * static_cast<size_t>(target_vertices);
  if (target_vertices > 0 && indices.size() > target_indices) {
    std::vector<uint32_t> kept(indices.size());
    float error = 0;
    kept.resize(meshopt_simplify(kept.data(), indices.data(), indices.size(), positions.data(), vertex_count,
                                 3 * sizeof(float), target_indices, 1.0f, 0, &error));
    result.relative_error = error;
    // A collapse can fold a thin sheet onto itself, leaving two triangles
    // back to back on the same three vertices (and their edges shared by four
    // faces): every triangle whose vertex set repeats is dropped.
    std::vector<std::array<uint32_t, 4>> sorted;  // sorted corners, then the triangle
    sorted.reserve(kept.size() / 3);
    for (size_t t = 0; t < kept.size() / 3; ++t) {
      std::array<uint32_t, 3> corners = {kept[3 * t], kept[3 * t + 1], kept[3 * t + 2]};
      std::sort(corners.begin(), corners.end());
      sorted.push_back({corners[0], corners[1], corners[2], static_cast<uint32_t>(t)});
    }
    std::sort(sorted.begin(), sorted.end());
    std::vector<char> drop(sorted.size(), 0);
    for (size_t i = 0; i + 1 < sorted.size(); ++i) {
      if (std::equal(sorted[i].begin(), sorted[i].begin() + 3, sorted[i + 1].begin())) {
        drop[sorted[i][3]] = drop[sorted[i + 1][3]] = 1;
      }
    }
    indices.clear();
    for (size_t t = 0; t < drop.size(); ++t) {
      if (!drop[t]) indices.insert(indices.end(), kept.begin() + static_cast<std::ptrdiff_t>(3 * t), kept.begin() + static_cast<std::ptrdiff_t>(3 * t + 3));
    }
  }
  // The vertices still used, renumbered in their original order.
  std::vector<int> renumbered(vertex_count, -1);
  for (uint32_t index : indices) renumbered[index] = 0;
  Eigen::Index used = 0;
  for (size_t v = 0; v < vertex_count; ++v) {
    if (renumbered[v] >= 0) renumbered[v] = static_cast<int>(used++);
  }
  result.V.resize(used, 3);
  for (size_t v = 0; v < vertex_count; ++v) {
    if (renumbered[v] >= 0) result.V.row(renumbered[v]) = V.row(static_cast<Eigen::Index>(v));
  }
  result.F.resize(static_cast<Eigen::Index>(indices.size() / 3), 3);
  for (size_t i = 0; i < indices.size(); ++i) {
    result.F(static_cast<Eigen::Index>(i / 3), static_cast<Eigen::Index>(i % 3)) = renumbered[indices[i]];
  }
  return result;
}

}  // namespace rigcook::clone
