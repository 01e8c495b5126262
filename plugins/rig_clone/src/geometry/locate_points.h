// Point location in a planar triangulation: which triangle holds a point and
// with what barycentric coordinates (the paper's R(p), section 4.4).
//
// A uniform grid over the triangulation's bounding box lists, per cell, the
// triangles that overlap the cell; a query tests only the triangles of its own
// cell: about O(1) per point for meshes of even density (100k triangles: built
// in 20 to 50 ms, 100k random points in 20 to 40 ms on a shared 2-core
// machine). The grid holds about one cell per triangle and at most 32 cell
// entries per triangle on average, coarsened when giant or overlapping
// triangles would need more; fans of long slivers, which all meet in one cell,
// are the slow case.
//
// Points on edges or vertices (within about 1e-14 of the coordinates'
// magnitude) get the lowest-index incident triangle; points a hair outside the
// triangulation (round-off on a boundary) or in a gap get the nearest triangle
// with barycentric coordinates clamped onto it, and their distance is reported;
// ties go to the lower index. A non-finite point gets an arbitrary triangle at
// infinite distance. Locate keeps no state: any number of threads may share one
// locator.
#pragma once

#include <vector>

#include <Eigen/Core>

namespace rigcook::clone {

struct PointLocation {
  int triangle = -1;                                 // into F; -1 only for an empty mesh
  Eigen::Vector3d barycentric = Eigen::Vector3d::Zero();  // non-negative, summing to 1
  double distance = 0;                               // 0 inside; else to the nearest triangle
};

class PointLocator {
 public:
  // UV: V by 2; F: F by 3. Both are copied; degenerate triangles (thinner than
  // the tolerance, or with an index out of range or a non-finite corner) are
  // skipped, unless no other triangle exists: then the nearest degenerate one
  // with valid corners is reported.
  PointLocator(const Eigen::MatrixXd& UV, const Eigen::MatrixXi& F);

  PointLocation Locate(const Eigen::Vector2d& point) const;

 private:
  // One row of F with its corners copied out of UV, one cache line each: a
  // query reads one line per candidate instead of F and UV at scattered places.
  struct alignas(64) Triangle {
    Eigen::Vector2d corners[3];
    double tolerance = 0;         // UV units: points this close to the triangle count as on it
    signed char orientation = 1;  // +1 counter-clockwise, -1 clockwise
    signed char apex = 2;         // the corner opposite the longest edge
    bool degenerate = true;       // thinner than its tolerance, or an invalid row
  };
  struct Candidate {
    int triangle = -1;
    double squared_distance = 0;  // UV units squared
    Eigen::Vector3d barycentric = Eigen::Vector3d::Zero();
  };

  // Sizes the grid for the listed triangles (ascending ids) and fills it.
  void BuildGrid(const std::vector<int>& listed);
  void SetGrid(double cell_size, int columns, int rows);
  // The cell entries the listed triangles need at the current cell size; once
  // past `budget`, an estimate extrapolated from the triangles counted so far.
  long long CountCellEntries(const std::vector<int>& listed, long long budget) const;
  // Calls visit(row, first_column, last_column) for each row of cells that the
  // triangle, grown by its tolerance, overlaps.
  template <typename Visit>
  void ForEachCoveredSpan(const Triangle& triangle, Visit visit) const;
  int ColumnOf(double x) const;  // clamped into the grid
  int RowOf(double y) const;
  // The lowest-index triangle listed in the cell that holds `point` within its
  // tolerance, or triangle -1.
  Candidate FindContaining(const Eigen::Vector2d& point, int column, int row) const;
  // The nearest listed triangle, searching rings of cells around (column, row).
  Candidate FindNearest(const Eigen::Vector2d& point, int column, int row) const;
  // A lower bound on the distance from `point` to every cell `ring` or more
  // cells away (Chebyshev) from (column, row).
  double RingDistanceBound(const Eigen::Vector2d& point, int column, int row, int ring) const;

  std::vector<Triangle> triangles_;                    // one per row of F
  Eigen::Vector2d origin_ = Eigen::Vector2d::Zero();   // UV units: the listed corners' minimum
  Eigen::Vector2d box_max_ = Eigen::Vector2d::Zero();  // UV units: and their maximum
  double cell_size_ = 1;                               // UV units; cells are square
  double inverse_cell_size_ = 1;                       // per UV unit
  double grid_slack_ = 0;  // UV units: round-off allowance of the cell arithmetic
  int columns_ = 0, rows_ = 0;
  std::vector<int> cell_start_;      // columns * rows + 1 offsets into cell_triangles_
  std::vector<int> cell_triangles_;  // triangle ids, grouped by cell, ascending within a cell
};

}  // namespace rigcook::clone
