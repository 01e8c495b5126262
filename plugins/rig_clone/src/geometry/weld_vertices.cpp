#include "weld_vertices.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numeric>

namespace rigcook::clone {
namespace {

int Find(std::vector<int>& parent, int v) {
  while (parent[v] != v) {
    parent[v] = parent[parent[v]];
    v = parent[v];
  }
  return v;
}

uint64_t CellKey(int64_t x, int64_t y, int64_t z) {
  // 21 bits per axis is plenty for a tolerance-sized grid over a character.
  const uint64_t mask = (uint64_t{1} << 21) - 1;
  return (static_cast<uint64_t>(x) & mask) | (static_cast<uint64_t>(y) & mask) << 21 |
         (static_cast<uint64_t>(z) & mask) << 42;
}

}  // namespace

WeldedSurface WeldVertices(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, double tolerance) {
  const int count = static_cast<int>(V.rows());
  std::vector<int> parent(count);
  std::iota(parent.begin(), parent.end(), 0);
  if (tolerance > 0) {
    // Vertices sorted by grid cell, the cells 8 tolerances wide: a vertex only
    // looks into a neighbouring cell when it lies within the tolerance of that
    // side, so most vertices search their own cell alone. No per-cell allocation.
    const double cell = 8 * tolerance;
    auto cell_of = [&](int v, int axis) { return static_cast<int64_t>(std::floor(V(v, axis) / cell)); };
    std::vector<std::pair<uint64_t, int>> sorted(count);
    for (int v = 0; v < count; ++v) sorted[v] = {CellKey(cell_of(v, 0), cell_of(v, 1), cell_of(v, 2)), v};
    std::sort(sorted.begin(), sorted.end());
    const double tolerance_squared = tolerance * tolerance;
    for (int v = 0; v < count; ++v) {
      int64_t base[3], low[3], high[3];
      for (int axis = 0; axis < 3; ++axis) {
        base[axis] = cell_of(v, axis);
        const double offset = V(v, axis) - static_cast<double>(base[axis]) * cell;
        low[axis] = offset < tolerance ? -1 : 0;
        high[axis] = offset > cell - tolerance ? 1 : 0;
      }
      for (int64_t dx = low[0]; dx <= high[0]; ++dx) {
        for (int64_t dy = low[1]; dy <= high[1]; ++dy) {
          for (int64_t dz = low[2]; dz <= high[2]; ++dz) {
            const uint64_t key = CellKey(base[0] + dx, base[1] + dy, base[2] + dz);
            auto it = std::lower_bound(sorted.begin(), sorted.end(), std::make_pair(key, -1));
            for (; it != sorted.end() && it->first == key; ++it) {
              const int other = it->second;
              if (other <= v || (V.row(v) - V.row(other)).squaredNorm() > tolerance_squared) continue;
              const int a = Find(parent, v), b = Find(parent, other);
              if (a != b) parent[std::max(a, b)] = std::min(a, b);
            }
          }
        }
      }
    }
  }
  WeldedSurface result;
  result.welded_of_input.assign(count, -1);
  std::vector<int> welded_of_root(count, -1);
  int welded = 0;
  for (int v = 0; v < count; ++v) {
    const int root = Find(parent, v);
    if (welded_of_root[root] < 0) welded_of_root[root] = welded++;
    result.welded_of_input[v] = welded_of_root[root];
  }
  result.V.resize(welded, 3);
  for (int v = count - 1; v >= 0; --v) result.V.row(result.welded_of_input[v]) = V.row(v);

  // Faces with their sorted corners as keys; repeats are found by sorting.
  std::vector<std::pair<std::array<int, 3>, int>> keyed;
  keyed.reserve(static_cast<size_t>(F.rows()));
  for (int f = 0; f < F.rows(); ++f) {
    std::array<int, 3> key = {result.welded_of_input[F(f, 0)], result.welded_of_input[F(f, 1)],
                              result.welded_of_input[F(f, 2)]};
    if (key[0] == key[1] || key[1] == key[2] || key[0] == key[2]) {
      ++result.collapsed_triangles;
      continue;
    }
    std::sort(key.begin(), key.end());
    keyed.push_back({key, f});
  }
  std::sort(keyed.begin(), keyed.end());
  std::vector<char> keep(static_cast<size_t>(F.rows()), 0);
  for (size_t i = 0; i < keyed.size(); ++i) {
    if (i > 0 && keyed[i].first == keyed[i - 1].first) {
      ++result.duplicate_triangles;  // the first (lowest index) copy is kept
      continue;
    }
    keep[keyed[i].second] = 1;
  }
  std::vector<std::array<int, 3>> faces;
  for (int f = 0; f < F.rows(); ++f) {
    if (!keep[f]) continue;
    faces.push_back({result.welded_of_input[F(f, 0)], result.welded_of_input[F(f, 1)], result.welded_of_input[F(f, 2)]});
    result.input_face.push_back(f);
  }
  result.F.resize(static_cast<Eigen::Index>(faces.size()), 3);
  for (size_t f = 0; f < faces.size(); ++f) {
    for (int k = 0; k < 3; ++k) result.F(static_cast<Eigen::Index>(f), k) = faces[f][k];
  }
  return result;
}

}  // namespace rigcook::clone
