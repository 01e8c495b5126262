#include "geometry/locate_points.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <limits>

namespace rigcook::clone {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// Points within this fraction of a triangle's largest coordinate magnitude count
// as on the triangle: about 45 units in the last place, well above the round-off
// of one orientation test and well below any offset a caller means.
constexpr double kRelativeTolerance = 1e-14;
// The two ways of placing cell boundaries (origin + column * cell size, and the
// truncated product with the inverse size) disagree by a few units in the last
// place; cells are padded by this fraction of the grid's coordinate magnitude
// so that no triangle is missed.
constexpr double kRelativeGridSlack = 1e-12;
// Grid budgets, per listed triangle: cells (about one at the start) and entries
// (an even mesh needs about four; 32 leave room for slivers and fans).
constexpr double kMaxCellsPerTriangle = 4;
constexpr double kMaxEntriesPerTriangle = 32;
constexpr double kMinCellBudget = 64;
constexpr double kMinEntryBudget = 1024;
// The least growth of the cell size per coarsening step.
constexpr double kCoarsening = 1.25;

// Twice the signed area of (a, b, p): positive when p is left of a -> b.
double Orientation(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& p) {
  const Eigen::Vector2d edge = b - a;
  const Eigen::Vector2d offset = p - a;
  return edge.x() * offset.y() - edge.y() * offset.x();
}

// The cell holding `offset` (from the grid's origin), clamped into [0, count).
// Both registration and queries use it, so its rounding is consistent; it is
// monotone in the offset, so a triangle's cells bracket its points' cells.
int CellCoordinate(double offset, double inverse_cell_size, int count) {
  const double cell = offset * inverse_cell_size;
  if (!(cell >= 0)) return 0;  // also NaN
  if (cell >= count) return count - 1;
  return static_cast<int>(cell);  // truncation is the floor here
}

// The squared distance from p to the boundary of the triangle, with the closest
// point's barycentric coordinates. Also right for degenerate triangles.
double SquaredDistanceToEdges(const Eigen::Vector2d* corners, const Eigen::Vector2d& p,
                              Eigen::Vector3d* barycentric) {
  double best = kInfinity;
  for (int k = 0; k < 3; ++k) {
    const int next = (k + 1) % 3;
    const Eigen::Vector2d edge = corners[next] - corners[k];
    const double squared_length = edge.squaredNorm();
    double t = 0;
    if (squared_length > 0) {
      t = std::clamp((p - corners[k]).dot(edge) / squared_length, 0.0, 1.0);
    }
    // A corner exactly, so that incident triangles tie exactly at a vertex.
    const Eigen::Vector2d closest = t >= 1 ? corners[next] : corners[k] + t * edge;
    const double squared_distance = (p - closest).squaredNorm();
    if (squared_distance < best) {
      best = squared_distance;
      *barycentric = Eigen::Vector3d::Zero();
      (*barycentric)[k] = 1 - t;
      (*barycentric)[next] = t;
    }
  }
  return best;
}

// The barycentric coordinates of p, solved against the edge opposite `apex`
// (the longest): the apex's coordinate from the distance to that edge, the
// other two from the position along it. Unlike ratios of sub-areas, this
// reconstructs p to round-off even in slivers, where the coordinates
// themselves are ill-conditioned.
Eigen::Vector3d SolveBarycentric(const Eigen::Vector2d* corners, int apex,
                                 const Eigen::Vector2d& p) {
  const int first = (apex + 1) % 3, second = (apex + 2) % 3;
  const Eigen::Vector2d edge = corners[second] - corners[first];
  const Eigen::Vector2d side = corners[apex] - corners[first];
  const Eigen::Vector2d offset = p - corners[first];
  const double apex_weight =
      (edge.x() * offset.y() - edge.y() * offset.x()) / (edge.x() * side.y() - edge.y() * side.x());
  const double along = (offset - apex_weight * side).dot(edge) / edge.squaredNorm();
  Eigen::Vector3d barycentric;
  barycentric[apex] = apex_weight;
  barycentric[second] = along;
  barycentric[first] = 1 - along - apex_weight;
  return barycentric;
}

}  // namespace

PointLocator::PointLocator(const Eigen::MatrixXd& UV, const Eigen::MatrixXi& F) {
  const int triangle_count = UV.cols() >= 2 && F.cols() >= 3 ? static_cast<int>(F.rows()) : 0;
  triangles_.resize(triangle_count);
  std::vector<int> proper, degenerate;  // listable triangles by kind, ascending
  for (int t = 0; t < triangle_count; ++t) {
    Triangle& triangle = triangles_[t];
    bool valid = true;
    for (int k = 0; k < 3; ++k) {
      const int vertex = F(t, k);
      if (vertex < 0 || vertex >= UV.rows()) {
        valid = false;
        break;
      }
      triangle.corners[k] = Eigen::Vector2d(UV(vertex, 0), UV(vertex, 1));
      valid = valid && triangle.corners[k].allFinite();
    }
    if (!valid) continue;
    double magnitude = 0, squared_longest_edge = -1;
    for (int k = 0; k < 3; ++k) {
      magnitude = std::max(magnitude, triangle.corners[k].cwiseAbs().maxCoeff());
      const double squared_edge =
          (triangle.corners[(k + 2) % 3] - triangle.corners[(k + 1) % 3]).squaredNorm();
      if (squared_edge > squared_longest_edge) {
        squared_longest_edge = squared_edge;
        triangle.apex = static_cast<signed char>(k);
      }
    }
    const double double_area =
        Orientation(triangle.corners[0], triangle.corners[1], triangle.corners[2]);
    triangle.orientation = double_area > 0 ? 1 : -1;
    triangle.tolerance = kRelativeTolerance * magnitude;
    // Degenerate when its height over the longest edge is within the tolerance.
    triangle.degenerate =
        !(std::abs(double_area) > triangle.tolerance * std::sqrt(squared_longest_edge));
    (triangle.degenerate ? degenerate : proper).push_back(t);
  }
  BuildGrid(proper.empty() ? degenerate : proper);
}

void PointLocator::BuildGrid(const std::vector<int>& listed) {
  if (listed.empty()) return;
  Eigen::Vector2d box_min = Eigen::Vector2d::Constant(kInfinity);
  Eigen::Vector2d box_max = -box_min;
  for (const int t : listed) {
    for (const Eigen::Vector2d& corner : triangles_[t].corners) {
      box_min = box_min.cwiseMin(corner);
      box_max = box_max.cwiseMax(corner);
    }
  }
  origin_ = box_min;
  box_max_ = box_max;
  const Eigen::Vector2d extent = box_max - box_min;
  const double count = static_cast<double>(listed.size());
  const double max_cells = std::min(kMaxCellsPerTriangle * count + kMinCellBudget, INT_MAX - 1.0);
  const double max_entries =
      std::min(kMaxEntriesPerTriangle * count + kMinEntryBudget, static_cast<double>(INT_MAX));
  if (!extent.allFinite()) {
    // Coordinates so far apart that their difference overflows: one cell.
    SetGrid(std::numeric_limits<double>::max(), 1, 1);
  } else {
    // About one cell per triangle; a box of zero width or height (only
    // degenerate triangles) spreads them along its length.
    double cell_size = 1;
    if (extent.x() > 0 && extent.y() > 0) {
      cell_size = std::sqrt(extent.x()) * std::sqrt(extent.y()) / std::sqrt(count);
    } else if (extent.maxCoeff() > 0) {
      cell_size = extent.maxCoeff() / count;
    }
    for (;;) {
      const double columns = std::max(1.0, std::ceil(extent.x() / cell_size));
      const double rows = std::max(1.0, std::ceil(extent.y() / cell_size));
      if (columns * rows > max_cells) {  // a long thin box
        cell_size *= std::max(kCoarsening, std::sqrt(columns * rows / max_cells));
        continue;
      }
      SetGrid(cell_size, static_cast<int>(columns), static_cast<int>(rows));
      const double entries =
          static_cast<double>(CountCellEntries(listed, static_cast<long long>(max_entries)));
      if (entries <= max_entries) break;
      // Giant triangles crossing many cells: coarsen until they fit the budget.
      cell_size *= std::max(kCoarsening, std::sqrt(entries / max_entries));
    }
  }

  // Counting pass: cell_start_[cell] ends up at the end of the cell's range.
  const int cell_count = columns_ * rows_;
  cell_start_.assign(cell_count + 1, 0);
  for (const int t : listed) {
    ForEachCoveredSpan(triangles_[t], [&](int row, int first_column, int last_column) {
      for (int column = first_column; column <= last_column; ++column) {
        ++cell_start_[row * columns_ + column];
      }
    });
  }
  for (int cell = 1; cell < cell_count; ++cell) cell_start_[cell] += cell_start_[cell - 1];
  cell_start_[cell_count] = cell_start_[cell_count - 1];
  // Fill pass, backwards, so that each cell's range is ascending and its start
  // is where the last decrement leaves it.
  cell_triangles_.resize(cell_start_[cell_count]);
  for (auto t = listed.rbegin(); t != listed.rend(); ++t) {
    ForEachCoveredSpan(triangles_[*t], [&](int row, int first_column, int last_column) {
      for (int column = first_column; column <= last_column; ++column) {
        cell_triangles_[--cell_start_[row * columns_ + column]] = *t;
      }
    });
  }
}

void PointLocator::SetGrid(double cell_size, int columns, int rows) {
  cell_size_ = cell_size;
  inverse_cell_size_ = 1 / cell_size;
  columns_ = columns;
  rows_ = rows;
  const double span = std::max(columns, rows) * cell_size;
  grid_slack_ = kRelativeGridSlack * (origin_.cwiseAbs().maxCoeff() + span);
}

long long PointLocator::CountCellEntries(const std::vector<int>& listed, long long budget) const {
  long long entries = 0;
  for (size_t counted = 0; counted < listed.size(); ++counted) {
    ForEachCoveredSpan(triangles_[listed[counted]], [&](int, int first_column, int last_column) {
      entries += last_column - first_column + 1;
    });
    if (entries > budget) {
      const double share = static_cast<double>(listed.size()) / static_cast<double>(counted + 1);
      return static_cast<long long>(std::min(static_cast<double>(entries) * share, 1e18));
    }
  }
  return entries;
}

// A conservative scanline rasterization. The triangle grown by `pad` meets a
// row of cells only where the triangle meets the row's slab grown by `pad`;
// there its x-range, grown by `pad`, spans the cells. A convex polygon's x-range
// over a slab is reached on the slab's bounds or at a corner inside it.
template <typename Visit>
void PointLocator::ForEachCoveredSpan(const Triangle& triangle, Visit visit) const {
  const double pad = triangle.tolerance + grid_slack_;
  // The corners by increasing y: low, middle, high.
  const Eigen::Vector2d* low = &triangle.corners[0];
  const Eigen::Vector2d* middle = &triangle.corners[1];
  const Eigen::Vector2d* high = &triangle.corners[2];
  if (low->y() > middle->y()) std::swap(low, middle);
  if (middle->y() > high->y()) std::swap(middle, high);
  if (low->y() > middle->y()) std::swap(low, middle);
  const double x_min = std::min({low->x(), middle->x(), high->x()});
  const double x_max = std::max({low->x(), middle->x(), high->x()});
  const int first_row = RowOf(low->y() - pad), last_row = RowOf(high->y() + pad);
  if (first_row == last_row || high->y() == low->y()) {
    for (int row = first_row; row <= last_row; ++row) {
      visit(row, ColumnOf(x_min - pad), ColumnOf(x_max + pad));
    }
    return;
  }
  const double long_slope = (high->x() - low->x()) / (high->y() - low->y());
  const double lower_slope =
      middle->y() > low->y() ? (middle->x() - low->x()) / (middle->y() - low->y()) : 0;
  const double upper_slope =
      high->y() > middle->y() ? (high->x() - middle->x()) / (high->y() - middle->y()) : 0;
  // The two ends of the triangle's cross-section at height y.
  const auto cross_section = [&](double y, double* section_min, double* section_max) {
    const double on_long = low->x() + (y - low->y()) * long_slope;
    const double on_short = y < middle->y()   ? low->x() + (y - low->y()) * lower_slope
                            : y > middle->y() ? middle->x() + (y - middle->y()) * upper_slope
                                              : middle->x();
    *section_min = std::min({*section_min, on_long, on_short});
    *section_max = std::max({*section_max, on_long, on_short});
  };
  for (int row = first_row; row <= last_row; ++row) {
    // The outermost rows also take whatever the clamping puts in them.
    const double slab_low =
        row == first_row ? low->y() : std::max(low->y(), origin_.y() + row * cell_size_ - pad);
    const double slab_high = row == last_row
                                 ? high->y()
                                 : std::min(high->y(), origin_.y() + (row + 1) * cell_size_ + pad);
    if (slab_low > slab_high) continue;
    double section_min = kInfinity, section_max = -kInfinity;
    cross_section(slab_low, &section_min, &section_max);
    cross_section(slab_high, &section_min, &section_max);
    if (slab_low <= middle->y() && middle->y() <= slab_high) {
      section_min = std::min(section_min, middle->x());
      section_max = std::max(section_max, middle->x());
    }
    visit(row, ColumnOf(section_min - pad), ColumnOf(section_max + pad));
  }
}

int PointLocator::ColumnOf(double x) const {
  return CellCoordinate(x - origin_.x(), inverse_cell_size_, columns_);
}

int PointLocator::RowOf(double y) const {
  return CellCoordinate(y - origin_.y(), inverse_cell_size_, rows_);
}

PointLocation PointLocator::Locate(const Eigen::Vector2d& point) const {
  PointLocation location;
  if (cell_triangles_.empty()) return location;
  if (!point.allFinite()) {
    location.triangle = cell_triangles_.front();
    location.barycentric = Eigen::Vector3d::Constant(1.0 / 3);
    location.distance = kInfinity;
    return location;
  }
  const int column = ColumnOf(point.x()), row = RowOf(point.y());
  Candidate found = FindContaining(point, column, row);
  if (found.triangle < 0) found = FindNearest(point, column, row);
  location.triangle = found.triangle;
  location.barycentric = found.barycentric;
  location.distance = std::sqrt(found.squared_distance);
  return location;
}

PointLocator::Candidate PointLocator::FindContaining(const Eigen::Vector2d& point, int column,
                                                     int row) const {
  const int cell = row * columns_ + column;
  for (int entry = cell_start_[cell]; entry < cell_start_[cell + 1]; ++entry) {
    const int t = cell_triangles_[entry];
    const Triangle& triangle = triangles_[t];
    if (triangle.degenerate) continue;
    const double orientation = triangle.orientation;
    const double squared_tolerance = triangle.tolerance * triangle.tolerance;
    // A cheap filter first: the point within the tolerance of every edge's line.
    bool beyond_tolerance = false;
    for (int k = 0; k < 3 && !beyond_tolerance; ++k) {
      const Eigen::Vector2d& a = triangle.corners[k];
      const Eigen::Vector2d& b = triangle.corners[(k + 1) % 3];
      const double sub_area = orientation * Orientation(a, b, point);
      // The distance to the edge's line is -sub_area / |b - a| when outside.
      beyond_tolerance =
          sub_area < 0 && sub_area * sub_area > squared_tolerance * (b - a).squaredNorm();
    }
    if (beyond_tolerance) continue;
    Candidate candidate;
    candidate.triangle = t;
    candidate.barycentric = SolveBarycentric(triangle.corners, triangle.apex, point);
    if (candidate.barycentric.minCoeff() >= 0) return candidate;
    // Outside by round-off or by less than the tolerance: project onto the
    // boundary, unless the point is beyond the tolerance of a sharp corner.
    if (SquaredDistanceToEdges(triangle.corners, point, &candidate.barycentric) <=
        squared_tolerance) {
      return candidate;
    }
  }
  return Candidate();
}

PointLocator::Candidate PointLocator::FindNearest(const Eigen::Vector2d& point, int column,
                                                  int row) const {
  Candidate best;
  best.squared_distance = kInfinity;
  const auto visit_cell = [&](int cell_column, int cell_row) {
    const int cell = cell_row * columns_ + cell_column;
    for (int entry = cell_start_[cell]; entry < cell_start_[cell + 1]; ++entry) {
      const int t = cell_triangles_[entry];
      Eigen::Vector3d barycentric;
      const double squared_distance =
          SquaredDistanceToEdges(triangles_[t].corners, point, &barycentric);
      if (squared_distance < best.squared_distance ||
          (squared_distance == best.squared_distance && t < best.triangle)) {
        best.triangle = t;
        best.squared_distance = squared_distance;
        best.barycentric = barycentric;
      }
    }
  };
  for (int ring = 0;; ++ring) {
    if (best.triangle >= 0) {
      const double bound = RingDistanceBound(point, column, row, ring);
      if (bound * bound > best.squared_distance) break;
    }
    if (ring == 0) {
      visit_cell(column, row);
      continue;
    }
    const int first_column = std::max(column - ring, 0);
    const int last_column = std::min(column + ring, columns_ - 1);
    const int first_row = std::max(row - ring + 1, 0);
    const int last_row = std::min(row + ring - 1, rows_ - 1);
    bool in_grid = false;
    for (const int ring_row : {row - ring, row + ring}) {
      if (ring_row < 0 || ring_row >= rows_) continue;
      in_grid = true;
      for (int c = first_column; c <= last_column; ++c) visit_cell(c, ring_row);
    }
    for (const int ring_column : {column - ring, column + ring}) {
      if (ring_column < 0 || ring_column >= columns_) continue;
      in_grid = true;
      for (int r = first_row; r <= last_row; ++r) visit_cell(ring_column, r);
    }
    if (!in_grid) break;  // every cell has been visited
  }
  return best;
}

double PointLocator::RingDistanceBound(const Eigen::Vector2d& point, int column, int row,
                                       int ring) const {
  // The distance from a coordinate to a cell's interval along one axis, cut
  // to the box of the corners: the last cells reach past it.
  const auto gap = [this](double value, double origin, double box_max, int cell) {
    const double low = origin + cell * cell_size_;
    const double high = std::min(low + cell_size_, box_max);
    return value < low ? low - value : value > high ? value - high : 0.0;
  };
  const auto gap_x = [&](int c) { return gap(point.x(), origin_.x(), box_max_.x(), c); };
  const auto gap_y = [&](int r) { return gap(point.y(), origin_.y(), box_max_.y(), r); };
  // The gaps grow away from (column, row), the point's clamped cell: cells at
  // least `ring` columns away are at least the nearer such column's gap away.
  double across = kInfinity, along = kInfinity;
  if (column - ring >= 0) across = gap_x(column - ring);
  if (column + ring < columns_) across = std::min(across, gap_x(column + ring));
  if (row - ring >= 0) along = gap_y(row - ring);
  if (row + ring < rows_) along = std::min(along, gap_y(row + ring));
  const double bound = std::min(std::hypot(across, gap_y(row)), std::hypot(along, gap_x(column)));
  return std::max(0.0, bound - grid_slack_);
}

}  // namespace rigcook::clone
