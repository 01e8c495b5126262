#include "weld_vertices.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <set>
#include <unordered_map>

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
    const double cell = tolerance;
    std::unordered_map<uint64_t, std::vector<int>> grid;
    grid.reserve(static_cast<size_t>(count));
    auto cell_of = [&](int v, int axis) { return static_cast<int64_t>(std::floor(V(v, axis) / cell)); };
    for (int v = 0; v < count; ++v) grid[CellKey(cell_of(v, 0), cell_of(v, 1), cell_of(v, 2))].push_back(v);
    const double tolerance_squared = tolerance * tolerance;
    for (int v = 0; v < count; ++v) {
      const int64_t cx = cell_of(v, 0), cy = cell_of(v, 1), cz = cell_of(v, 2);
      for (int64_t dx = -1; dx <= 1; ++dx) {
        for (int64_t dy = -1; dy <= 1; ++dy) {
          for (int64_t dz = -1; dz <= 1; ++dz) {
            const auto it = grid.find(CellKey(cx + dx, cy + dy, cz + dz));
            if (it == grid.end()) continue;
            for (int other : it->second) {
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

  std::vector<std::array<int, 3>> faces;
  std::set<std::array<int, 3>> seen;
  for (int f = 0; f < F.rows(); ++f) {
    const std::array<int, 3> face = {result.welded_of_input[F(f, 0)], result.welded_of_input[F(f, 1)],
                                     result.welded_of_input[F(f, 2)]};
    if (face[0] == face[1] || face[1] == face[2] || face[0] == face[2]) {
      ++result.collapsed_triangles;
      continue;
    }
    std::array<int, 3> key = face;
    std::sort(key.begin(), key.end());
    if (!seen.insert(key).second) {
      ++result.duplicate_triangles;
      continue;
    }
    faces.push_back(face);
    result.input_face.push_back(f);
  }
  result.F.resize(static_cast<Eigen::Index>(faces.size()), 3);
  for (size_t f = 0; f < faces.size(); ++f) {
    for (int k = 0; k < 3; ++k) result.F(static_cast<Eigen::Index>(f), k) = faces[f][k];
  }
  return result;
}

}  // namespace rigcook::clone
