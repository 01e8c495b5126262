// Fold-over removal by spring relaxation with a mean value fallback; see
// relax_foldovers.h.
//
// A sweep marks the fold-over vertices (the corners of triangles whose signed
// area is not positive), selects the non-fixed vertices closer than r to one of
// them (a uniform grid with cells at least r wide makes that a look at 3 x 3
// cells per vertex), then moves the selected vertices one after another
// (Gauss-Seidel) to their weighted neighbour centroid. A sweep costs O(V + F).
//
// The fallback grows a region of whole rings around the fold-over vertices left
// (0, 1, 3, 7, ... rings deep, doubling so that reaching the whole patch costs
// about twice the last attempt), solves its non-fixed vertices with Floater's
// mean value weights (positive, from the 3-D one-rings) while every other vertex
// holds its position, and keeps the first attempt whose moved triangles are all
// positive. Each attempt is one sparse LU of the region's size. Once the region
// holds every non-fixed vertex, only the fixed boundary is held, and Floater's
// theorem guarantees a valid embedding when that boundary is convex.
//
// A flipped triangle whose three corners are all fixed cannot be repaired by
// moving vertices; both stages ignore it and it stays in remaining_foldovers.
#include "geometry/relax_foldovers.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <numeric>

#include <Eigen/Geometry>
#include <Eigen/OrderingMethods>
#include <Eigen/SparseCore>
#include <Eigen/SparseLU>

#include "geometry/conformal_map.h"

namespace rigcook::clone {
namespace {

// Per-vertex lists in compressed form: vertex v's items are
// items[offsets[v]] .. items[offsets[v + 1] - 1].
struct VertexLists {
  std::vector<int> offsets;
  std::vector<int> items;
};

VertexLists IncidentTriangles(const Eigen::MatrixXi& F, int vertex_count) {
  VertexLists lists;
  lists.offsets.assign(vertex_count + 1, 0);
  for (Eigen::Index t = 0; t < F.rows(); ++t) {
    for (int corner = 0; corner < 3; ++corner) ++lists.offsets[F(t, corner) + 1];
  }
  std::partial_sum(lists.offsets.begin(), lists.offsets.end(), lists.offsets.begin());
  lists.items.resize(lists.offsets.back());
  std::vector<int> next(lists.offsets.begin(), lists.offsets.end() - 1);
  for (Eigen::Index t = 0; t < F.rows(); ++t) {
    for (int corner = 0; corner < 3; ++corner) {
      lists.items[next[F(t, corner)]++] = static_cast<int>(t);
    }
  }
  return lists;
}

// The distinct one-ring neighbours of every vertex, in increasing order.
VertexLists Neighbours(const Eigen::MatrixXi& F, const VertexLists& triangles) {
  const int vertex_count = static_cast<int>(triangles.offsets.size()) - 1;
  VertexLists lists;
  lists.offsets.assign(vertex_count + 1, 0);
  lists.items.reserve(2 * triangles.items.size());
  std::vector<int> ring;
  for (int vertex = 0; vertex < vertex_count; ++vertex) {
    ring.clear();
    for (int k = triangles.offsets[vertex]; k < triangles.offsets[vertex + 1]; ++k) {
      for (int corner = 0; corner < 3; ++corner) {
        const int other = F(triangles.items[k], corner);
        if (other != vertex) ring.push_back(other);
      }
    }
    std::sort(ring.begin(), ring.end());
    ring.erase(std::unique(ring.begin(), ring.end()), ring.end());
    lists.items.insert(lists.items.end(), ring.begin(), ring.end());
    lists.offsets[vertex + 1] = static_cast<int>(lists.items.size());
  }
  return lists;
}

double SignedDoubleArea(const Eigen::MatrixXd& UV, const Eigen::MatrixXi& F, Eigen::Index t) {
  const double ax = UV(F(t, 0), 0), ay = UV(F(t, 0), 1);
  const double bx = UV(F(t, 1), 0) - ax, by = UV(F(t, 1), 1) - ay;
  const double cx = UV(F(t, 2), 0) - ax, cy = UV(F(t, 2), 1) - ay;
  return bx * cy - by * cx;
}

bool Repairable(const Eigen::MatrixXi& F, const std::vector<bool>& fixed, Eigen::Index t) {
  return !fixed[F(t, 0)] || !fixed[F(t, 1)] || !fixed[F(t, 2)];
}

// Flags the corners of the repairable flipped triangles in is_foldover (V
// entries), lists them in foldover_vertices and returns the triangle count.
int MarkFoldoverVertices(const Eigen::MatrixXd& UV, const Eigen::MatrixXi& F,
                         const std::vector<bool>& fixed, std::vector<char>* is_foldover,
                         std::vector<int>* foldover_vertices) {
  for (int vertex : *foldover_vertices) (*is_foldover)[vertex] = 0;
  foldover_vertices->clear();
  int flipped = 0;
  for (Eigen::Index t = 0; t < F.rows(); ++t) {
    if (SignedDoubleArea(UV, F, t) > 0 || !Repairable(F, fixed, t)) continue;
    ++flipped;
    for (int corner = 0; corner < 3; ++corner) {
      const int vertex = F(t, corner);
      if (!(*is_foldover)[vertex]) {
        (*is_foldover)[vertex] = 1;
        foldover_vertices->push_back(vertex);
      }
    }
  }
  return flipped;
}

// Answers "is a fold-over vertex closer than radius to this point" with a
// uniform grid over the domain box whose cells are at least radius wide (and at
// most 256 to a side, to bound memory for tiny radii).
class NearbyFoldovers {
 public:
  NearbyFoldovers(const Eigen::Vector2d& box_min, const Eigen::Vector2d& box_max, double radius)
      : origin_(box_min), radius_(radius) {
    const Eigen::Vector2d extent = box_max - box_min;
    cell_size_ = std::max(radius, extent.maxCoeff() / 256);
    if (!(cell_size_ > 0)) return;  // degenerate domain or zero radius: nothing is near
    columns_ = static_cast<int>(extent.x() / cell_size_) + 1;
    rows_ = static_cast<int>(extent.y() / cell_size_) + 1;
  }

  void Rebuild(const Eigen::MatrixXd& UV, const std::vector<int>& vertices) {
    uv_ = &UV;
    if (columns_ == 0) return;
    cell_start_.assign(static_cast<size_t>(columns_) * rows_ + 1, 0);
    for (int vertex : vertices) ++cell_start_[Cell(UV.row(vertex)) + 1];
    std::partial_sum(cell_start_.begin(), cell_start_.end(), cell_start_.begin());
    cell_vertices_.resize(vertices.size());
    next_.assign(cell_start_.begin(), cell_start_.end() - 1);
    for (int vertex : vertices) cell_vertices_[next_[Cell(UV.row(vertex))]++] = vertex;
  }

  bool AnyCloserThanRadius(const Eigen::RowVector2d& point) const {
    if (columns_ == 0) return false;
    const int column = Column(point.x()), row = Row(point.y());
    const double radius_squared = radius_ * radius_;
    for (int r = std::max(row - 1, 0); r <= std::min(row + 1, rows_ - 1); ++r) {
      for (int c = std::max(column - 1, 0); c <= std::min(column + 1, columns_ - 1); ++c) {
        const int cell = r * columns_ + c;
        for (int k = cell_start_[cell]; k < cell_start_[cell + 1]; ++k) {
          if ((uv_->row(cell_vertices_[k]) - point).squaredNorm() < radius_squared) return true;
        }
      }
    }
    return false;
  }

 private:
  int Column(double u) const {
    return std::clamp(static_cast<int>(std::floor((u - origin_.x()) / cell_size_)), 0,
                      columns_ - 1);
  }
  int Row(double v) const {
    return std::clamp(static_cast<int>(std::floor((v - origin_.y()) / cell_size_)), 0, rows_ - 1);
  }
  int Cell(const Eigen::RowVector2d& point) const {
    return Row(point.y()) * columns_ + Column(point.x());
  }

  Eigen::Vector2d origin_;
  double radius_;
  double cell_size_ = 0;
  int columns_ = 0, rows_ = 0;
  const Eigen::MatrixXd* uv_ = nullptr;
  std::vector<int> cell_start_;     // columns * rows + 1 offsets into cell_vertices_
  std::vector<int> cell_vertices_;  // fold-over vertices grouped by cell
  std::vector<int> next_;           // fill cursor per cell, kept to avoid reallocation
};

// Moves vertex to the centroid of its neighbours weighted by |v_i - v_j|^(c - 1).
void RelaxVertex(int vertex, const VertexLists& neighbours, double exponent, Eigen::MatrixXd* UV) {
  const Eigen::RowVector2d position = UV->row(vertex);
  Eigen::RowVector2d weighted_sum = Eigen::RowVector2d::Zero();
  double weight_sum = 0;
  for (int k = neighbours.offsets[vertex]; k < neighbours.offsets[vertex + 1]; ++k) {
    const Eigen::RowVector2d neighbour = UV->row(neighbours.items[k]);
    const double length = (neighbour - position).norm();
    const double weight = exponent == 2 ? length : std::pow(length, exponent - 1);
    if (!std::isfinite(weight)) continue;  // a coincident neighbour when c < 1
    weighted_sum += weight * neighbour;
    weight_sum += weight;
  }
  if (weight_sum > 0) UV->row(vertex) = weighted_sum / weight_sum;
}

// tan(theta / 2) for the angle theta between a and b, kept within [1e-6, 1e6] so
// that slivers and straight angles still give finite positive weights.
double TanHalfAngle(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const double sine_term = a.cross(b).norm();                 // |a||b| sin(theta)
  const double cosine_term = a.norm() * b.norm() + a.dot(b);  // |a||b| (1 + cos(theta))
  const double tan_half = cosine_term > 0 ? sine_term / cosine_term : 1e6;
  return std::clamp(tan_half, 1e-6, 1e6);
}

// Re-embeds the non-fixed vertices of region with mean value weights, every
// other vertex held at its UV. Keeps the result and returns true when every
// triangle around a moved vertex has positive area; otherwise restores UV.
bool ReembedRegion(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                   const std::vector<bool>& fixed, const VertexLists& triangles,
                   const std::vector<int>& region, double length_floor, Eigen::MatrixXd* UV) {
  std::vector<int> unknown(UV->rows(), -1);
  std::vector<int> moved;
  for (int vertex : region) {
    if (fixed[vertex] || triangles.offsets[vertex] == triangles.offsets[vertex + 1]) continue;
    unknown[vertex] = static_cast<int>(moved.size());
    moved.push_back(vertex);
  }
  if (moved.empty()) return false;

  const int count = static_cast<int>(moved.size());
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(24 * moved.size());  // about 6 triangles, 4 entries each, per row
  Eigen::MatrixXd right_hand_side = Eigen::MatrixXd::Zero(count, 2);
  for (int row = 0; row < count; ++row) {
    const int i = moved[row];
    for (int k = triangles.offsets[i]; k < triangles.offsets[i + 1]; ++k) {
      const int t = triangles.items[k];
      const int corner = F(t, 0) == i ? 0 : F(t, 1) == i ? 1 : 2;
      const int ends[2] = {F(t, (corner + 1) % 3), F(t, (corner + 2) % 3)};
      const Eigen::Vector3d edge_a = V.row(ends[0]) - V.row(i);
      const Eigen::Vector3d edge_b = V.row(ends[1]) - V.row(i);
      const double tan_half = TanHalfAngle(edge_a, edge_b);
      const double lengths[2] = {edge_a.norm(), edge_b.norm()};
      for (int end = 0; end < 2; ++end) {
        const int j = ends[end];
        const double weight = tan_half / std::max(lengths[end], length_floor);
        entries.emplace_back(row, row, weight);
        if (unknown[j] >= 0) {
          entries.emplace_back(row, unknown[j], -weight);
        } else {
          right_hand_side.row(row) += weight * UV->row(j);
        }
      }
    }
  }
  Eigen::SparseMatrix<double> system(count, count);
  system.setFromTriplets(entries.begin(), entries.end());
  // The pattern is symmetric and the diagonal dominates: permute symmetrically
  // by minimum degree and keep the pivots on the diagonal (half the fill of
  // SparseLU's default COLAMD column ordering).
  Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> ordering;
  Eigen::AMDOrdering<int>()(system, ordering);
  const Eigen::SparseMatrix<double> permuted = ordering.transpose() * system * ordering;
  Eigen::SparseLU<Eigen::SparseMatrix<double>, Eigen::NaturalOrdering<int>> lu;
  lu.analyzePattern(permuted);
  lu.factorize(permuted);
  if (lu.info() != Eigen::Success) return false;
  const Eigen::MatrixXd solved = ordering * lu.solve(ordering.transpose() * right_hand_side);
  if (!solved.allFinite()) return false;

  Eigen::MatrixXd previous(count, 2);
  for (int row = 0; row < count; ++row) {
    previous.row(row) = UV->row(moved[row]);
    UV->row(moved[row]) = solved.row(row);
  }
  for (int vertex : moved) {
    for (int k = triangles.offsets[vertex]; k < triangles.offsets[vertex + 1]; ++k) {
      if (SignedDoubleArea(*UV, F, triangles.items[k]) > 0) continue;
      for (int row = 0; row < count; ++row) UV->row(moved[row]) = previous.row(row);
      return false;
    }
  }
  return true;
}

// Grows a region by whole rings of neighbours.
class RingRegion {
 public:
  RingRegion(const std::vector<int>& seeds, int vertex_count)
      : vertices_(seeds), frontier_(seeds), in_region_(vertex_count, 0) {
    for (int vertex : seeds) in_region_[vertex] = 1;
  }
  const std::vector<int>& vertices() const { return vertices_; }
  int depth() const { return depth_; }

  // Adds rings until the region is target_depth rings deep or nothing is left
  // to add; returns false when nothing was added.
  bool GrowTo(int target_depth, const VertexLists& neighbours) {
    const size_t previous_size = vertices_.size();
    for (; depth_ < target_depth && !frontier_.empty(); ++depth_) {
      next_frontier_.clear();
      for (int vertex : frontier_) {
        for (int k = neighbours.offsets[vertex]; k < neighbours.offsets[vertex + 1]; ++k) {
          const int neighbour = neighbours.items[k];
          if (in_region_[neighbour]) continue;
          in_region_[neighbour] = 1;
          next_frontier_.push_back(neighbour);
          vertices_.push_back(neighbour);
        }
      }
      frontier_.swap(next_frontier_);
    }
    return vertices_.size() > previous_size;
  }

 private:
  std::vector<int> vertices_;
  std::vector<int> frontier_, next_frontier_;
  std::vector<char> in_region_;
  int depth_ = 0;
};

// The fallback: regions 0, 1, 3, 7, ... rings around the seeds until one
// re-embeds without fold-overs or the seeds' whole component has been tried. A
// region holding more than half the vertices costs about as much as the whole
// component, where success is guaranteed for a convex boundary, so it jumps
// there.
void ReembedAroundFoldovers(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                            const std::vector<bool>& fixed, const VertexLists& triangles,
                            const VertexLists& neighbours, const std::vector<int>& seeds,
                            Eigen::MatrixXd* UV) {
  const double length_floor =
      std::max(1e-12 * (V.colwise().maxCoeff() - V.colwise().minCoeff()).norm(), 1e-30);
  const size_t vertex_count = static_cast<size_t>(UV->rows());
  RingRegion region(seeds, static_cast<int>(vertex_count));
  while (true) {
    if (2 * region.vertices().size() > vertex_count) {
      region.GrowTo(std::numeric_limits<int>::max(), neighbours);
    }
    if (ReembedRegion(V, F, fixed, triangles, region.vertices(), length_floor, UV)) return;
    if (!region.GrowTo(2 * region.depth() + 1, neighbours)) return;  // the whole component failed
  }
}

Eigen::AlignedBox2d DomainBox(const Eigen::MatrixXd& UV) {
  Eigen::AlignedBox2d box;
  for (Eigen::Index vertex = 0; vertex < UV.rows(); ++vertex) {
    box.extend(UV.row(vertex).transpose());
  }
  return box;
}

}  // namespace

RelaxationResult RelaxFoldovers(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                                const std::vector<bool>& fixed, const RelaxationOptions& options,
                                Eigen::MatrixXd* UV) {
  assert(UV != nullptr && UV->cols() == 2 && V.rows() == UV->rows());
  assert(fixed.size() == static_cast<size_t>(UV->rows()));
  const int vertex_count = static_cast<int>(UV->rows());
  const Eigen::MatrixXd original = *UV;
  const VertexLists triangles = IncidentTriangles(F, vertex_count);
  const VertexLists neighbours = Neighbours(F, triangles);

  RelaxationResult result;
  result.initial_foldovers = CountFoldovers(*UV, F);
  std::vector<char> is_foldover(vertex_count, 0);
  std::vector<int> foldover_vertices;
  int repairable = MarkFoldoverVertices(*UV, F, fixed, &is_foldover, &foldover_vertices);

  const Eigen::AlignedBox2d box = DomainBox(*UV);
  const double radius = options.effect_radius * box.diagonal().norm();
  NearbyFoldovers nearby(box.min(), box.max(), radius);
  std::vector<int> selected;
  while (repairable > 0 && result.sweeps < options.max_sweeps) {
    nearby.Rebuild(*UV, foldover_vertices);
    selected.clear();
    for (int vertex = 0; vertex < vertex_count; ++vertex) {
      if (fixed[vertex]) continue;
      if (is_foldover[vertex] || nearby.AnyCloserThanRadius(UV->row(vertex))) {
        selected.push_back(vertex);
      }
    }
    for (int vertex : selected) RelaxVertex(vertex, neighbours, options.spring_exponent, UV);
    ++result.sweeps;
    repairable = MarkFoldoverVertices(*UV, F, fixed, &is_foldover, &foldover_vertices);
  }

  if (repairable > 0) {
    result.used_fallback = true;
    ReembedAroundFoldovers(V, F, fixed, triangles, neighbours, foldover_vertices, UV);
  }
  result.remaining_foldovers = CountFoldovers(*UV, F);
  for (int vertex = 0; vertex < vertex_count; ++vertex) {
    if ((UV->row(vertex).array() != original.row(vertex).array()).any()) {
      ++result.relaxed_vertices;
    }
  }
  return result;
}

}  // namespace rigcook::clone
