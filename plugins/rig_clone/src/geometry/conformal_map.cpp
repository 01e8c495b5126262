// Discrete conformal map with a fixed boundary; see conformal_map.h.
//
// Create() numbers the I interior vertices (those referenced by a triangle and
// not on the boundary loop) and assembles, once, the system
//   A u_interior = C u_boundary,  A_ii = sum_j w_ij,  A_ij = -w_ij,  C_ib = w_ib,
//   w_ij = dirichlet_weight * (cot alpha_ij + cot beta_ij)
//        + chi_weight * (cot gamma_ij + cot delta_ij) / |x_i - x_j|^2,
// the optimality condition of dirichlet_weight * E_A + chi_weight * E_chi for
// the interior coordinates. With chi_weight 0, A is symmetric positive definite
// (a P1 stiffness matrix with Dirichlet conditions) and gets a sparse LDL^T. The
// chi weights are not symmetric, so otherwise A gets a sparse LU; A's pattern is
// still symmetric, so the LU is handed A permuted symmetrically by minimum
// degree on A + A^T, which keeps the diagonal pivots sparse (SparseLU's default
// COLAMD column ordering filled twice as much on a 100k-vertex disk).
// Solve() is one sparse product (C times the B by 2 boundary) and two
// back-substitutions. Assembly is O(F); factoring is dominated by fill-in,
// roughly O(I^1.5) for a planar mesh.
//
// The chi weights carry a 1 / length^2 factor that the cotangent weights lack,
// so the balance of the two energies depends on the patch's scale, as in
// Desbrun et al.
#include "geometry/conformal_map.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <numeric>
#include <string>

#include <Eigen/Geometry>
#include <Eigen/OrderingMethods>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <Eigen/SparseLU>

namespace rigcook::clone {
namespace {

using SparseMatrix = Eigen::SparseMatrix<double>;
using Triplet = Eigen::Triplet<double>;

// Cotangent clamp. A sliver's cotangents grow without bound (cot of 0.006
// degrees is 1e4) and would dominate the system's conditioning. When a
// triangle's largest cotangent magnitude exceeds kMaxCotangent, all three of its
// cotangents are scaled by the same factor so that the largest becomes
// kMaxCotangent. Scaling a triangle's stiffness by a positive factor keeps it
// positive semidefinite, so the Dirichlet system stays positive definite;
// clamping each cotangent separately would not.
constexpr double kMaxCotangent = 1e4;

// A triangle whose doubled area is at most this fraction of its longest edge
// squared (its smallest angle is below about 1e-12 radians) is degenerate: it
// contributes nothing to the system.
constexpr double kDegenerateAreaRatio = 1e-12;

constexpr double kTwoPi = 6.283185307179586476925286766559;

// Cotangents of the corner angles of triangle (x0, x1, x2), clamped as described
// above. Returns false for a degenerate triangle.
bool CornerCotangents(const Eigen::Vector3d& x0, const Eigen::Vector3d& x1,
                      const Eigen::Vector3d& x2, double cotangents[3]) {
  const Eigen::Vector3d edge01 = x1 - x0, edge12 = x2 - x1, edge20 = x0 - x2;
  const double double_area = edge01.cross(-edge20).norm();
  const double longest_squared =
      std::max({edge01.squaredNorm(), edge12.squaredNorm(), edge20.squaredNorm()});
  if (!(double_area > kDegenerateAreaRatio * longest_squared)) return false;
  // cot(angle between a and b) = a.b / |a x b|, and |a x b| is the doubled area
  // at every corner.
  cotangents[0] = edge01.dot(-edge20) / double_area;
  cotangents[1] = edge12.dot(-edge01) / double_area;
  cotangents[2] = edge20.dot(-edge12) / double_area;
  const double largest =
      std::max({std::abs(cotangents[0]), std::abs(cotangents[1]), std::abs(cotangents[2])});
  if (largest > kMaxCotangent) {
    const double scale = kMaxCotangent / largest;
    for (int corner = 0; corner < 3; ++corner) cotangents[corner] *= scale;
  }
  return true;
}

Status ValidateInputs(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                      const Eigen::VectorXi& boundary, const ConformalMapOptions& options) {
  if (V.cols() != 3) {
    return InvalidInput(
        "", "patch",
        "positions have " + std::to_string(V.cols()) + " columns, expected 3 (V by 3)");
  }
  if (F.cols() != 3) {
    return InvalidInput(
        "", "patch",
        "triangles have " + std::to_string(F.cols()) + " columns, expected 3 (F by 3)");
  }
  if (!V.allFinite()) return InvalidInput("", "patch", "a vertex position is not finite");
  const int vertex_count = static_cast<int>(V.rows());
  for (Eigen::Index t = 0; t < F.rows(); ++t) {
    for (int corner = 0; corner < 3; ++corner) {
      if (F(t, corner) < 0 || F(t, corner) >= vertex_count) {
        return InvalidInput("", "patch",
                            "triangle " + std::to_string(t) + " references vertex " +
                                std::to_string(F(t, corner)) + " of " +
                                std::to_string(vertex_count));
      }
    }
  }
  if (boundary.size() < 3) {
    return InvalidInput("", "patch",
                        "the boundary loop has " + std::to_string(boundary.size()) +
                            " vertices, a disk needs at least 3");
  }
  std::vector<char> on_boundary(vertex_count, 0);
  for (Eigen::Index slot = 0; slot < boundary.size(); ++slot) {
    const int vertex = boundary[slot];
    if (vertex < 0 || vertex >= vertex_count) {
      return InvalidInput("", "patch",
                          "boundary slot " + std::to_string(slot) + " references vertex " +
                              std::to_string(vertex) + " of " + std::to_string(vertex_count));
    }
    if (on_boundary[vertex]) {
      return InvalidInput(
          "", "patch", "vertex " + std::to_string(vertex) + " appears twice in the boundary loop");
    }
    on_boundary[vertex] = 1;
  }
  const bool weights_valid = std::isfinite(options.dirichlet_weight) &&
                             std::isfinite(options.chi_weight) && options.dirichlet_weight >= 0 &&
                             options.chi_weight >= 0 &&
                             options.dirichlet_weight + options.chi_weight > 0;
  if (!weights_valid) {
    return InvalidArgument(
        "conformal map: dirichlet_weight and chi_weight must be finite, "
        "non-negative and not both 0");
  }
  return Status::Ok();
}

// Union-find over vertices, used to check that every interior vertex reaches the
// boundary through non-degenerate triangles (otherwise A is singular).
class VertexSets {
 public:
  explicit VertexSets(int vertex_count) : parent_(vertex_count) {
    std::iota(parent_.begin(), parent_.end(), 0);
  }
  int Find(int vertex) {
    while (parent_[vertex] != vertex) {
      parent_[vertex] = parent_[parent_[vertex]];
      vertex = parent_[vertex];
    }
    return vertex;
  }
  void Merge(int a, int b) { parent_[Find(a)] = Find(b); }

 private:
  std::vector<int> parent_;
};

}  // namespace

struct ConformalMapSolver::Impl {
  int vertex_count = 0;
  Eigen::VectorXi boundary;
  std::vector<int> interior_vertices;      // I entries: unknown -> vertex
  std::vector<int> unreferenced_vertices;  // in no triangle and not on the boundary
  SparseMatrix boundary_coupling;          // C: I by B
  bool symmetric = true;
  Eigen::SimplicialLDLT<SparseMatrix> cholesky;  // used when symmetric
  // Used otherwise: lu factors P^T A P with P = lu_ordering.
  Eigen::SparseLU<SparseMatrix, Eigen::NaturalOrdering<int>> lu;
  Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> lu_ordering;
};

ConformalMapSolver::ConformalMapSolver() : impl_(std::make_unique<Impl>()) {}
ConformalMapSolver::~ConformalMapSolver() = default;

StatusOr<std::unique_ptr<ConformalMapSolver>> ConformalMapSolver::Create(
    const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, const Eigen::VectorXi& boundary,
    const ConformalMapOptions& options) {
  RIGCOOK_RETURN_IF_ERROR(ValidateInputs(V, F, boundary, options));
  const int vertex_count = static_cast<int>(V.rows());
  const int triangle_count = static_cast<int>(F.rows());

  // Corner cotangents, triangle by triangle; degenerate triangles are flagged.
  Eigen::MatrixXd cotangents(triangle_count, 3);
  std::vector<char> degenerate(triangle_count, 0);
  std::vector<char> referenced(vertex_count, 0);
  VertexSets connected(vertex_count);
  int valid_triangles = 0;
  for (int t = 0; t < triangle_count; ++t) {
    double corner_cotangents[3];
    const int a = F(t, 0), b = F(t, 1), c = F(t, 2);
    referenced[a] = referenced[b] = referenced[c] = 1;
    if (!CornerCotangents(V.row(a).transpose(), V.row(b).transpose(), V.row(c).transpose(),
                          corner_cotangents)) {
      degenerate[t] = 1;
      continue;
    }
    for (int corner = 0; corner < 3; ++corner) cotangents(t, corner) = corner_cotangents[corner];
    connected.Merge(a, b);
    connected.Merge(b, c);
    ++valid_triangles;
  }
  if (valid_triangles == 0) {
    return InvalidInput("", "patch",
                        "all " + std::to_string(triangle_count) +
                            " triangles are degenerate (zero area); nothing to map");
  }

  auto solver = std::unique_ptr<ConformalMapSolver>(new ConformalMapSolver());
  Impl& impl = *solver->impl_;
  impl.vertex_count = vertex_count;
  impl.boundary = boundary;
  impl.symmetric = options.chi_weight == 0;

  // Vertex roles: boundary slot, interior unknown, or unreferenced.
  std::vector<int> boundary_slot(vertex_count, -1);
  std::vector<char> touches_boundary(vertex_count, 0);  // per union-find root
  for (Eigen::Index slot = 0; slot < boundary.size(); ++slot) {
    boundary_slot[boundary[slot]] = static_cast<int>(slot);
    touches_boundary[connected.Find(boundary[slot])] = 1;
  }
  std::vector<int> unknown(vertex_count, -1);
  for (int vertex = 0; vertex < vertex_count; ++vertex) {
    if (boundary_slot[vertex] >= 0) continue;
    if (!referenced[vertex]) {
      impl.unreferenced_vertices.push_back(vertex);
      continue;
    }
    if (!touches_boundary[connected.Find(vertex)]) {
      return InvalidInput("", "patch",
                          "vertex " + std::to_string(vertex) +
                              " is not connected to the boundary loop through "
                              "non-degenerate triangles");
    }
    unknown[vertex] = static_cast<int>(impl.interior_vertices.size());
    impl.interior_vertices.push_back(vertex);
  }
  const int interior_count = static_cast<int>(impl.interior_vertices.size());

  // Each triangle adds, for each ordered pair (i, j) of its corners with k the
  // third, w = dirichlet * cot(k) + chi * cot(j) / |x_i - x_j|^2 to row i. The
  // diagonal is summed densely; a symmetric system stores its lower triangle only
  // (all that SimplicialLDLT reads), which halves the triplets.
  Eigen::VectorXd diagonal = Eigen::VectorXd::Zero(interior_count);
  std::vector<Triplet> system_entries;
  std::vector<Triplet> coupling_entries;
  system_entries.reserve((impl.symmetric ? 3 : 6) * static_cast<size_t>(valid_triangles) +
                         interior_count);
  coupling_entries.reserve(8 * static_cast<size_t>(boundary.size()));
  for (int t = 0; t < triangle_count; ++t) {
    if (degenerate[t]) continue;
    for (int corner_i = 0; corner_i < 3; ++corner_i) {
      const int i = F(t, corner_i);
      const int row = unknown[i];
      if (row < 0) continue;
      for (int step = 1; step <= 2; ++step) {
        const int corner_j = (corner_i + step) % 3;
        const int corner_k = (corner_i + 3 - step) % 3;
        const int j = F(t, corner_j);
        double weight = options.dirichlet_weight * cotangents(t, corner_k);
        if (options.chi_weight != 0) {
          weight +=
              options.chi_weight * cotangents(t, corner_j) / (V.row(i) - V.row(j)).squaredNorm();
        }
        diagonal[row] += weight;
        const int column = unknown[j];
        if (column < 0) {
          coupling_entries.emplace_back(row, boundary_slot[j], weight);
        } else if (!impl.symmetric || row > column) {
          system_entries.emplace_back(row, column, -weight);
        }
      }
    }
  }
  for (int row = 0; row < interior_count; ++row) {
    system_entries.emplace_back(row, row, diagonal[row]);
  }
  impl.boundary_coupling.resize(interior_count, boundary.size());
  impl.boundary_coupling.setFromTriplets(coupling_entries.begin(), coupling_entries.end());
  if (interior_count == 0) return solver;

  SparseMatrix system(interior_count, interior_count);
  system.setFromTriplets(system_entries.begin(), system_entries.end());
  if (impl.symmetric) {
    impl.cholesky.compute(system);
    if (impl.cholesky.info() != Eigen::Success) {
      return InvalidInput("", "patch",
                          "the cotangent system of " + std::to_string(interior_count) +
                              " interior vertices could not be factored; the "
                              "triangles are too degenerate");
    }
  } else {
    Eigen::AMDOrdering<int>()(system, impl.lu_ordering);
    const SparseMatrix permuted = impl.lu_ordering.transpose() * system * impl.lu_ordering;
    impl.lu.analyzePattern(permuted);
    impl.lu.factorize(permuted);
    if (impl.lu.info() != Eigen::Success) {
      return InvalidInput("", "patch",
                          "the conformal/authalic system of " + std::to_string(interior_count) +
                              " interior vertices could not be factored (" +
                              impl.lu.lastErrorMessage() + ")");
    }
  }
  return solver;
}

Status ConformalMapSolver::Solve(const Eigen::MatrixXd& boundary_uv, Eigen::MatrixXd* UV) const {
  const Impl& impl = *impl_;
  if (UV == nullptr) return InvalidArgument("conformal map: UV output is null");
  if (boundary_uv.rows() != impl.boundary.size() || boundary_uv.cols() != 2) {
    return InvalidInput("", "patch",
                        "boundary placement is " + std::to_string(boundary_uv.rows()) + " by " +
                            std::to_string(boundary_uv.cols()) + ", expected " +
                            std::to_string(impl.boundary.size()) + " by 2");
  }
  if (!boundary_uv.allFinite()) {
    return InvalidInput("", "patch", "a boundary placement coordinate is not finite");
  }

  Eigen::MatrixXd interior_uv;
  if (!impl.interior_vertices.empty()) {
    const Eigen::MatrixXd right_hand_side = impl.boundary_coupling * boundary_uv;
    interior_uv =
        impl.symmetric
            ? Eigen::MatrixXd(impl.cholesky.solve(right_hand_side))
            : Eigen::MatrixXd(impl.lu_ordering *
                              impl.lu.solve(impl.lu_ordering.transpose() * right_hand_side));
    if (!interior_uv.allFinite()) {
      return Internal("conformal map: back-substitution produced non-finite coordinates");
    }
  }

  UV->resize(impl.vertex_count, 2);
  for (Eigen::Index slot = 0; slot < impl.boundary.size(); ++slot) {
    UV->row(impl.boundary[slot]) = boundary_uv.row(slot);
  }
  for (size_t unknown = 0; unknown < impl.interior_vertices.size(); ++unknown) {
    UV->row(impl.interior_vertices[unknown]) = interior_uv.row(static_cast<Eigen::Index>(unknown));
  }
  const Eigen::RowVector2d centroid = boundary_uv.colwise().mean();
  for (int vertex : impl.unreferenced_vertices) UV->row(vertex) = centroid;
  return Status::Ok();
}

Eigen::MatrixXd PlaceBoundaryOnCircle(const Eigen::MatrixXd& V, const Eigen::VectorXi& boundary,
                                      const std::vector<int>& anchor_slots,
                                      const std::vector<double>& anchor_angles) {
  assert(anchor_slots.size() == anchor_angles.size());
  const int count = static_cast<int>(boundary.size());
  Eigen::MatrixXd placed(count, 2);
  if (count == 0) return placed;

  // segment_length[s]: surface distance from loop vertex s to vertex s + 1 (cyclic).
  std::vector<double> segment_length(count);
  for (int slot = 0; slot < count; ++slot) {
    segment_length[slot] = (V.row(boundary[(slot + 1) % count]) - V.row(boundary[slot])).norm();
  }

  const std::vector<int> slots = anchor_slots.empty() ? std::vector<int>{0} : anchor_slots;
  const std::vector<double> angles =
      anchor_angles.empty() ? std::vector<double>{0.0} : anchor_angles;
  const int anchor_count = static_cast<int>(slots.size());
  for (int anchor = 0; anchor < anchor_count; ++anchor) {
    const bool last = anchor + 1 == anchor_count;
    const int start = slots[anchor];
    const int end = last ? slots[0] : slots[anchor + 1];
    int steps = ((end - start) % count + count) % count;
    if (steps == 0) steps = count;  // a single anchor spans the whole loop
    const double start_angle = angles[anchor];
    const double end_angle = last ? angles[0] + kTwoPi : angles[anchor + 1];

    double span_length = 0;
    for (int step = 0; step < steps; ++step) span_length += segment_length[(start + step) % count];
    placed.row(start) << std::cos(start_angle), std::sin(start_angle);
    double arc_length = 0;
    for (int step = 1; step < steps; ++step) {
      arc_length += segment_length[(start + step - 1) % count];
      // Coincident vertices (zero span) are spread evenly instead.
      const double fraction =
          span_length > 0 ? arc_length / span_length : static_cast<double>(step) / steps;
      const double angle = start_angle + fraction * (end_angle - start_angle);
      placed.row((start + step) % count) << std::cos(angle), std::sin(angle);
    }
  }
  return placed;
}

Eigen::VectorXd SignedDoubleAreas(const Eigen::MatrixXd& UV, const Eigen::MatrixXi& F) {
  Eigen::VectorXd areas(F.rows());
  for (Eigen::Index t = 0; t < F.rows(); ++t) {
    const Eigen::RowVector2d a = UV.row(F(t, 0));
    const Eigen::RowVector2d ab = UV.row(F(t, 1)) - a;
    const Eigen::RowVector2d ac = UV.row(F(t, 2)) - a;
    areas[t] = ab.x() * ac.y() - ab.y() * ac.x();
  }
  return areas;
}

int CountFoldovers(const Eigen::MatrixXd& UV, const Eigen::MatrixXi& F) {
  const Eigen::VectorXd areas = SignedDoubleAreas(UV, F);
  int foldovers = 0;
  for (Eigen::Index t = 0; t < areas.size(); ++t) {
    if (!(areas[t] > 0)) ++foldovers;  // NaN counts as folded
  }
  return foldovers;
}

}  // namespace rigcook::clone
