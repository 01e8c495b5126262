#include "fit_surface.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include <Eigen/IterativeLinearSolvers>

#include "parallel_for.h"
#include "surface_closest_points.h"
#include "vertex_normals.h"

namespace rigcook::clone {
namespace {

using SparseMatrix = Eigen::SparseMatrix<double>;

// The uniform graph Laplacian of F's edges (V by V), with every diagonal
// entry stored (zero for an isolated vertex) so that weights can be added to it.
SparseMatrix GraphLaplacian(Eigen::Index vertex_count, const Eigen::MatrixXi& F) {
  std::vector<std::pair<int, int>> edges;
  edges.reserve(static_cast<size_t>(3 * F.rows()));
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const int a = F(f, k), b = F(f, (k + 1) % 3);
      edges.emplace_back(std::min(a, b), std::max(a, b));
    }
  }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(4 * edges.size() + static_cast<size_t>(vertex_count));
  for (Eigen::Index v = 0; v < vertex_count; ++v) triplets.emplace_back(v, v, 0.0);
  for (const auto& [a, b] : edges) {
    if (a == b) continue;
    triplets.emplace_back(a, b, -1.0);
    triplets.emplace_back(b, a, -1.0);
    triplets.emplace_back(a, a, 1.0);
    triplets.emplace_back(b, b, 1.0);
  }
  SparseMatrix L(vertex_count, vertex_count);
  L.setFromTriplets(triplets.begin(), triplets.end());
  return L;
}

// Weight that keeps every vertex from drifting where nothing else holds it (a
// region with no trusted closest point and no pin).
constexpr double kAnchorWeight = 1e-6;
// Vertices per thread at least for the closest-point queries.
constexpr int64_t kMinChunk = 2048;
// Relative residual and iterations of each round's solve.
constexpr double kSolverTolerance = 1e-7;
constexpr int kSolverIterations = 300;

}  // namespace

SurfaceFitResult FitSurface(const SurfaceClosestPoints& target, const Eigen::MatrixXi& F, const std::vector<int>& pinned,
                            const Eigen::MatrixXd& pinned_positions, const SurfaceFitOptions& options,
                            Eigen::MatrixXd* V) {
  SurfaceFitResult result;
  const Eigen::Index n = V->rows();
  if (n == 0 || target.F().rows() == 0) return result;
  const Eigen::Vector3d low = target.V().colwise().minCoeff(), high = target.V().colwise().maxCoeff();
  const double max_distance = options.max_distance * (high - low).norm();

  const SparseMatrix L = GraphLaplacian(n, F);
  Eigen::MatrixXd shape = L * *V;  // differential coordinates of the shape held
  Eigen::VectorXd pin_weight = Eigen::VectorXd::Zero(n);
  Eigen::MatrixXd pin_target = Eigen::MatrixXd::Zero(n, 3);
  for (size_t p = 0; p < pinned.size(); ++p) {
    pin_weight[pinned[p]] = options.pin_weight;
    pin_target.row(pinned[p]) = pinned_positions.row(static_cast<Eigen::Index>(p));
  }

  // Conjugate gradients from the previous round's positions: the system is
  // well conditioned (the data and pin weights sit on its diagonal) and each
  // round starts close to its solution, so a few dozen iterations beat a
  // factorization per round.
  // One solver per coordinate: a solve records its iterations and error in
  // the solver, so the three that run side by side must not share one.
  using Solver = Eigen::ConjugateGradient<SparseMatrix, Eigen::Lower | Eigen::Upper>;
  std::array<Solver, 3> solvers;
  for (Solver& solver : solvers) {
    solver.setTolerance(kSolverTolerance);
    solver.setMaxIterations(kSolverIterations);
  }
  SparseMatrix A = L;
  Eigen::MatrixXd closest(n, 3);
  Eigen::VectorXd data_weight(n);
  Eigen::VectorXd distance(n);
  Eigen::MatrixXd rhs(n, 3);
  const int rounds = std::max(1, options.rounds);
  for (int round = 0; round <= rounds; ++round) {
    const Eigen::MatrixXd normals = VertexNormals(*V, F);
    ParallelFor(n, kMinChunk, [&](int64_t begin, int64_t end) {
      for (Eigen::Index v = begin; v < end; ++v) {
        const Eigen::Vector3d p = V->row(v).transpose();
        const SurfaceClosestPoint found = target.Find(p);
        closest.row(v) = found.point.transpose();
        distance[v] = (found.point - p).norm();
        const bool trust = distance[v] <= max_distance &&
                           normals.row(v).dot(found.face_normal.transpose()) >= options.min_normal_cosine;
        data_weight[v] = trust ? 1.0 : 0.0;
      }
    });
    const double distance_sum = distance.sum();
    const int trusted = static_cast<int>(data_weight.sum());
    if (round == 0) result.mean_distance_before = distance_sum / static_cast<double>(n);
    result.mean_distance_after = distance_sum / static_cast<double>(n);
    if (round == rounds) break;  // the last pass only measures
    result.trusted_vertices = trusted;

    const double t = rounds > 1 ? static_cast<double>(round) / (rounds - 1) : 1.0;
    const double stiffness = options.initial_stiffness * std::pow(options.final_stiffness / options.initial_stiffness, t);
    A = stiffness * L;
    const Eigen::VectorXd diagonal = data_weight + pin_weight + Eigen::VectorXd::Constant(n, kAnchorWeight);
    for (Eigen::Index v = 0; v < n; ++v) A.coeffRef(v, v) += diagonal[v];
    for (Solver& solver : solvers) solver.compute(A);
    rhs = stiffness * shape + data_weight.asDiagonal() * closest + pin_weight.asDiagonal() * pin_target + kAnchorWeight * *V;
    // The three coordinates are independent solves, side by side.
    Eigen::MatrixXd solved(n, 3);
    ParallelFor(3, 1, [&](int64_t begin, int64_t end) {
      for (int64_t k = begin; k < end; ++k) solved.col(k) = solvers[static_cast<size_t>(k)].solveWithGuess(rhs.col(k), V->col(k));
    });
    if (!solved.allFinite()) break;
    *V = solved;
    if (options.follow_fitted_shape) shape = L * *V;
  }
  return result;
}

}  // namespace rigcook::clone
