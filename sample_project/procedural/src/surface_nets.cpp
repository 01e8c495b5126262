// surface_nets.cpp: surface nets on a uniform lattice, Newton projection onto
// the exact surface, and quad splitting (surface_nets.h).
#include "surface_nets.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace rigcook::procedural::internal {

using Eigen::Vector3d;

size_t SampleGrid::SampleCount() const {
  return static_cast<size_t>(sample_counts[0]) * static_cast<size_t>(sample_counts[1]) *
         static_cast<size_t>(sample_counts[2]);
}

size_t SampleGrid::SampleIndex(int i, int j, int k) const {
  return static_cast<size_t>(i) +
         static_cast<size_t>(sample_counts[0]) *
             (static_cast<size_t>(j) +
              static_cast<size_t>(sample_counts[1]) * static_cast<size_t>(k));
}

Vector3d SampleGrid::SamplePosition(int i, int j, int k) const {
  return origin_m + cell_size_m * Vector3d(i, j, k);
}

SampleGrid GridCovering(const Vector3d& box_min_m, const Vector3d& box_max_m, double cell_size_m,
                        const Vector3d& grid_offset_m, int margin_cells) {
  SampleGrid grid;
  grid.cell_size_m = cell_size_m;
  for (int axis = 0; axis < 3; ++axis) {
    const double first =
        std::floor((box_min_m[axis] - grid_offset_m[axis]) / cell_size_m) - margin_cells;
    const double last =
        std::ceil((box_max_m[axis] - grid_offset_m[axis]) / cell_size_m) + margin_cells;
    grid.origin_m[axis] = grid_offset_m[axis] + first * cell_size_m;
    grid.sample_counts[axis] = static_cast<int>(last - first) + 1;
  }
  return grid;
}

std::vector<double> SampleField(const SampleGrid& grid,
                                const std::function<double(const Vector3d&)>& field,
                                const BoxLowerBound& lower_bound) {
  constexpr int kBlock = 8;
  const double cull_above_m = 2 * grid.cell_size_m;
  std::vector<double> values(grid.SampleCount());
  const std::array<int, 3>& counts = grid.sample_counts;
  for (int k0 = 0; k0 < counts[2]; k0 += kBlock) {
    for (int j0 = 0; j0 < counts[1]; j0 += kBlock) {
      for (int i0 = 0; i0 < counts[0]; i0 += kBlock) {
        const int i1 = std::min(i0 + kBlock, counts[0]), j1 = std::min(j0 + kBlock, counts[1]),
                  k1 = std::min(k0 + kBlock, counts[2]);
        const double bound = lower_bound ? lower_bound(grid.SamplePosition(i0, j0, k0),
                                                       grid.SamplePosition(i1 - 1, j1 - 1, k1 - 1))
                                         : 0.0;
        for (int k = k0; k < k1; ++k) {
          for (int j = j0; j < j1; ++j) {
            for (int i = i0; i < i1; ++i) {
              values[grid.SampleIndex(i, j, k)] =
                  bound > cull_above_m ? bound : field(grid.SamplePosition(i, j, k));
            }
          }
        }
      }
    }
  }
  return values;
}

namespace {

// Corner c of a cell is at offset (c & 1, (c >> 1) & 1, (c >> 2) & 1). The 12
// edges as corner pairs: 4 along x, 4 along y, 4 along z.
constexpr std::array<std::array<int, 2>, 12> kCellEdges = {{{0, 1},
                                                            {2, 3},
                                                            {4, 5},
                                                            {6, 7},
                                                            {0, 2},
                                                            {1, 3},
                                                            {4, 6},
                                                            {5, 7},
                                                            {0, 4},
                                                            {1, 5},
                                                            {2, 6},
                                                            {3, 7}}};

// The 6 faces as corners in a canonical order: (0,0), (1,0), (1,1), (0,1) in the
// face's two axes taken in increasing order, so two cells sharing a face list
// the same lattice samples in the same order.
constexpr std::array<std::array<int, 4>, 6> kCellFaces = {
    {{0, 2, 6, 4}, {1, 3, 7, 5}, {0, 1, 5, 4}, {2, 3, 7, 6}, {0, 1, 3, 2}, {4, 5, 7, 6}}};

int EdgeBetween(int corner_a, int corner_b) {
  for (int edge = 0; edge < 12; ++edge) {
    if ((kCellEdges[edge][0] == corner_a && kCellEdges[edge][1] == corner_b) ||
        (kCellEdges[edge][0] == corner_b && kCellEdges[edge][1] == corner_a)) {
      return edge;
    }
  }
  return -1;
}

int FindRoot(std::array<int, 12>& parent, int edge) {
  while (parent[edge] != edge) edge = parent[edge] = parent[parent[edge]];
  return edge;
}

// The surface inside one cell as patches: sign-changing edges joined along each
// face's contour segments. A face with four crossings is resolved by the
// asymptotic decider on its canonical values (the bilinear saddle's sign), the
// same in both cells sharing it. Each patch is a closed polygon of crossings and
// gets one vertex, at the mean of its crossings. Fills edge_vertex (-1 for edges
// without a crossing) and appends the vertices.
void CellPatches(const SampleGrid& grid, const std::vector<double>& values, int i, int j, int k,
                 std::array<int, 12>& edge_vertex, std::vector<Vector3d>& vertices) {
  std::array<double, 8> corner;
  for (int c = 0; c < 8; ++c) {
    corner[c] = values[grid.SampleIndex(i + (c & 1), j + ((c >> 1) & 1), k + ((c >> 2) & 1))];
  }
  const auto inside = [&corner](int c) { return corner[c] < 0; };
  std::array<int, 12> parent;
  std::iota(parent.begin(), parent.end(), 0);
  const auto join = [&parent](int a, int b) { parent[FindRoot(parent, a)] = FindRoot(parent, b); };
  for (const std::array<int, 4>& face : kCellFaces) {
    std::array<int, 4> crossing_edges;  // edge f[n] - f[n + 1], or -1
    int crossings = 0;
    for (int n = 0; n < 4; ++n) {
      const int a = face[n], b = face[(n + 1) % 4];
      crossing_edges[n] = inside(a) != inside(b) ? EdgeBetween(a, b) : -1;
      crossings += crossing_edges[n] >= 0;
    }
    if (crossings == 2) {
      int first = -1;
      for (int n = 0; n < 4; ++n) {
        if (crossing_edges[n] < 0) continue;
        if (first < 0)
          first = crossing_edges[n];
        else
          join(first, crossing_edges[n]);
      }
    } else if (crossings == 4) {
      const double v0 = corner[face[0]], v1 = corner[face[1]], v2 = corner[face[2]],
                   v3 = corner[face[3]];
      const double saddle = (v0 * v2 - v1 * v3) / (v0 + v2 - v1 - v3);
      // Segments cut off the corners of the sign the saddle does not share.
      const bool cut_inside_corners = !(saddle < 0);
      for (int n = 0; n < 4; ++n) {
        if (inside(face[n]) == cut_inside_corners) {
          join(crossing_edges[(n + 3) % 4], crossing_edges[n]);  // the two edges at corner n
        }
      }
    }
  }
  std::array<Vector3d, 12> sums;
  std::array<int, 12> counts{};
  edge_vertex.fill(-1);
  for (int edge = 0; edge < 12; ++edge) {
    const int a = kCellEdges[edge][0], b = kCellEdges[edge][1];
    if (inside(a) == inside(b)) continue;
    const int root = FindRoot(parent, edge);
    const double t = corner[a] / (corner[a] - corner[b]);
    const Vector3d corner_a(a & 1, (a >> 1) & 1, (a >> 2) & 1);
    const Vector3d corner_b(b & 1, (b >> 1) & 1, (b >> 2) & 1);
    const Vector3d crossing = corner_a + t * (corner_b - corner_a);
    sums[root] = counts[root] == 0 ? crossing : Vector3d(sums[root] + crossing);
    ++counts[root];
  }
  const Vector3d cell_origin = grid.SamplePosition(i, j, k);
  std::array<int, 12> patch_vertex;
  patch_vertex.fill(-1);
  for (int edge = 0; edge < 12; ++edge) {  // patches in order of their first edge
    if (counts[FindRoot(parent, edge)] == 0) continue;
    const int root = FindRoot(parent, edge);
    if (patch_vertex[root] < 0) {
      patch_vertex[root] = static_cast<int>(vertices.size());
      vertices.push_back(cell_origin + grid.cell_size_m * (sums[root] / counts[root]));
    }
    edge_vertex[edge] = patch_vertex[root];
  }
}

}  // namespace

void ExtractSurfaceNets(const SampleGrid& grid, const std::vector<double>& values,
                        std::vector<Vector3d>& vertices, std::vector<std::array<int, 4>>& quads) {
  const std::array<int, 3> cells = {grid.sample_counts[0] - 1, grid.sample_counts[1] - 1,
                                    grid.sample_counts[2] - 1};
  const auto cell_index = [&cells](int i, int j, int k) {
    return static_cast<size_t>(i) +
           static_cast<size_t>(cells[0]) *
               (static_cast<size_t>(j) + static_cast<size_t>(cells[1]) * static_cast<size_t>(k));
  };
  // Per cell with a crossing, the vertex of each of its 12 edges.
  std::vector<int> cell_patches(static_cast<size_t>(cells[0]) * cells[1] * cells[2], -1);
  std::vector<std::array<int, 12>> patch_table;
  vertices.clear();
  quads.clear();
  for (int k = 0; k < cells[2]; ++k) {
    for (int j = 0; j < cells[1]; ++j) {
      for (int i = 0; i < cells[0]; ++i) {
        bool any_inside = false, any_outside = false;
        for (int c = 0; c < 8; ++c) {
          const bool in =
              values[grid.SampleIndex(i + (c & 1), j + ((c >> 1) & 1), k + ((c >> 2) & 1))] < 0;
          any_inside |= in;
          any_outside |= !in;
        }
        if (!any_inside || !any_outside) continue;
        cell_patches[cell_index(i, j, k)] = static_cast<int>(patch_table.size());
        patch_table.emplace_back();
        CellPatches(grid, values, i, j, k, patch_table.back(), vertices);
      }
    }
  }
  // The edge from sample s along axis a is shared by the four cells s - e_b - e_c,
  // s - e_c, s, s - e_b, with (a, b, c) a cyclic order of the axes; in that order
  // they run counter-clockwise seen from +a, which is outward when s is inside.
  // In each cell the quad takes the vertex of the patch through that edge.
  for (int k = 1; k + 1 < grid.sample_counts[2]; ++k) {
    for (int j = 1; j + 1 < grid.sample_counts[1]; ++j) {
      for (int i = 1; i + 1 < grid.sample_counts[0]; ++i) {
        const bool inside = values[grid.SampleIndex(i, j, k)] < 0;
        for (int axis = 0; axis < 3; ++axis) {
          std::array<int, 3> next = {i, j, k};
          ++next[axis];
          if ((values[grid.SampleIndex(next[0], next[1], next[2])] < 0) == inside) continue;
          const int b = (axis + 1) % 3, c = (axis + 2) % 3;
          std::array<int, 4> quad;
          const std::array<std::array<int, 2>, 4> steps = {{{1, 1}, {0, 1}, {0, 0}, {1, 0}}};
          for (int corner = 0; corner < 4; ++corner) {
            std::array<int, 3> cell = {i, j, k};
            cell[b] -= steps[corner][0];
            cell[c] -= steps[corner][1];
            // The edge's start corner within this cell, and the cell edge.
            const int start = (steps[corner][0] << b) | (steps[corner][1] << c);
            const int edge = EdgeBetween(start, start | (1 << axis));
            quad[corner] = patch_table[static_cast<size_t>(
                cell_patches[cell_index(cell[0], cell[1], cell[2])])][static_cast<size_t>(edge)];
          }
          if (!inside) std::reverse(quad.begin(), quad.end());
          quads.push_back(quad);
        }
      }
    }
  }
}

void ProjectOntoSurface(const std::function<FieldSample(const Vector3d&)>& field, double max_step_m,
                        std::vector<Vector3d>& vertices) {
  for (Vector3d& vertex : vertices) {
    for (int iteration = 0; iteration < 12; ++iteration) {
      const FieldSample sample = field(vertex);
      if (std::abs(sample.value_m) < 1e-12) break;
      const double squared_norm = sample.gradient.squaredNorm();
      if (!(squared_norm > 1e-20)) break;
      Vector3d step = -(sample.value_m / squared_norm) * sample.gradient;
      const double length = step.norm();
      if (length > max_step_m) step *= max_step_m / length;
      vertex += step;
    }
  }
}

Eigen::MatrixXi TriangulateQuads(const std::vector<Vector3d>& vertices,
                                 const std::vector<std::array<int, 4>>& quads) {
  Eigen::MatrixXi triangles(static_cast<Eigen::Index>(2 * quads.size()), 3);
  Eigen::Index row = 0;
  for (const std::array<int, 4>& q : quads) {
    const double diagonal_02 = (vertices[q[0]] - vertices[q[2]]).squaredNorm();
    const double diagonal_13 = (vertices[q[1]] - vertices[q[3]]).squaredNorm();
    if (diagonal_02 <= diagonal_13) {
      triangles.row(row++) << q[0], q[1], q[2];
      triangles.row(row++) << q[0], q[2], q[3];
    } else {
      triangles.row(row++) << q[0], q[1], q[3];
      triangles.row(row++) << q[1], q[2], q[3];
    }
  }
  return triangles;
}

}  // namespace rigcook::procedural::internal
