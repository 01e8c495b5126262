// Feature alignment as a fold-over-checked flow (see align_features.h), in the
// spirit of Fujimura and Makarov: features move toward their targets in small
// steps, the rest of the embedding follows, and no step that would fold a
// triangle is ever taken.
//
// One iteration:
//  1. Plan: every feature that is not at its goal proposes a step along its way
//     (the straight line, or legs round features that stay put; WayPlanner), at
//     most kStepFraction of its support radius r_k (its distance to the fixed
//     set); features move the same fraction of their remaining way, so that
//     consistent displacements stay consistent on the way.
//  2. Spread: every free vertex x moves by a smooth blend of the steps,
//       u(x) = sum_k w_k(x) bump(|x - p_k| / r_k) step_k / sum_k w_k(x),
//     with Shepard weights w_k(x) = |x - p_k|^-2 and a smoothstep bump, all
//     evaluated at the current positions (StepField). u(p_k) = step_k exactly,
//     with zero gradient, so a feature's neighbourhood travels with it;
//     features moving alike carry the region between them; |u| never exceeds
//     the largest step; u vanishes on the fixed set; a feature already at its
//     goal has a zero step and pins its neighbourhood.
//  3. Check: the step is taken only if every triangle stays counter-clockwise
//     with at least kMinAreaRatio of its area; otherwise the step of the
//     features to blame is halved and the iteration ends.
//  4. Relax: vertices of triangles distorted (against their input shape) beyond
//     a threshold take Newton steps on a barrier energy, each inside the kernel
//     of its one ring (ShapeRelaxer). This is what lets a feature travel far:
//     without it the material pushed ahead of a feature is squeezed into
//     slivers that the next step flips.
// A step that reaches a goal puts the feature on it exactly (no round-off).
// Because every taken step keeps every triangle counter-clockwise and the fixed
// vertices never move, the output is fold-over free whatever the targets.
//
// Unreachable targets end the loop early: a straight way that leaves the domain
// (crosses a fixed edge) is cut short just inside it, and a feature whose way
// does not shorten by kMinProgress over kProgressWindow iterations is given up
// (two features asked to swap places, a feature that would have to squeeze
// between features that stay put a triangle or two apart).
//
// Cost: O(V K) per iteration for the field, O(F) for the check and the
// distortion scan, plus the relaxation of the distorted region; a typical
// alignment takes tens of iterations. There is no linear system to factor.
#include "geometry/align_features.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <optional>
#include <queue>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Dense>

namespace rigcook::clone {
namespace {

// A feature moves at most this fraction of its support radius in one step, which
// keeps the slope of its share of the field (at most 1.5 / r_k per unit of step)
// well below one.
constexpr double kStepFraction = 0.25;
// A step is refused if it leaves any triangle with less than this fraction of
// its area, so that the flow never creeps up to a degenerate triangle.
constexpr double kMinAreaRatio = 0.25;
// Features that can cover at least this fraction of their remaining way move in
// step with each other (the same fraction), so that consistent displacements stay
// consistent on the way; slower features go at their own pace without holding
// the others back.
constexpr double kLaggingFraction = 1.0 / 16;
// A feature that has not shortened its remaining way by kMinProgress (a fraction)
// over the last kProgressWindow iterations is stuck (it presses against another
// feature or cannot get past compressed triangles), and the alignment gives up on
// it, so that impossible targets end the loop long before max_iterations.
constexpr int kProgressWindow = 32;
constexpr double kMinProgress = 0.01;
// A feature's way keeps kRoomyClearanceEdges of the longer of two ring edges
// away from the way of a slower feature if that costs a detour of at most
// kRoomyDetour times the way that keeps kTightClearanceEdges (see WayPlanner):
// passing close to a still feature stretches the triangles left between them.
constexpr double kRoomyClearanceEdges = 3;
constexpr double kTightClearanceEdges = 2;
constexpr double kRoomyDetour = 1.25;
// Gauss-Seidel sweeps of shape relaxation after each step taken, and at the end.
constexpr int kRelaxationSweeps = 2;
constexpr int kFinalRelaxationSweeps = 10;
// After a step is taken, each feature's next step may be this much longer (a
// refused step halves it), so that the step length settles just below what the
// mesh accepts instead of swinging about it.
constexpr double kStepGrowth = 1.25;
// When a step is refused, features whose share of the displacement at a vertex
// of a refused triangle is at least this fraction of the largest share are
// blamed and their step is halved.
constexpr double kBlameShare = 0.25;

Eigen::Vector2d Row(const Eigen::MatrixXd& matrix, int row) {
  return Eigen::Vector2d(matrix(row, 0), matrix(row, 1));
}

// Twice the signed area of triangle (a, b, c); positive when counter-clockwise.
double TwiceSignedArea(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                       const Eigen::Vector2d& c) {
  return (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
}

double TwiceSignedArea(const Eigen::MatrixXd& uv, const Eigen::MatrixXi& F, int triangle) {
  return TwiceSignedArea(Row(uv, F(triangle, 0)), Row(uv, F(triangle, 1)), Row(uv, F(triangle, 2)));
}

Status ValidateShapes(const Eigen::MatrixXi& F, const std::vector<bool>& fixed,
                      const std::vector<int>& features, const Eigen::MatrixXd& targets,
                      const AlignmentOptions& options, const Eigen::MatrixXd* UV) {
  if (UV == nullptr) return InvalidArgument("AlignFeatures: UV is null; pass the embedding");
  const Eigen::Index vertex_count = UV->rows();
  if (UV->cols() != 2) {
    return InvalidArgument("AlignFeatures: UV has " + std::to_string(UV->cols()) +
                           " columns; it must be V by 2");
  }
  if (F.cols() != 3) {
    return InvalidArgument("AlignFeatures: F has " + std::to_string(F.cols()) +
                           " columns; it must be F by 3 (triangles)");
  }
  if (static_cast<Eigen::Index>(fixed.size()) != vertex_count) {
    return InvalidArgument("AlignFeatures: fixed has " + std::to_string(fixed.size()) +
                           " flags for " + std::to_string(vertex_count) +
                           " vertices; give one flag per UV row");
  }
  if (targets.rows() != static_cast<Eigen::Index>(features.size()) || targets.cols() != 2) {
    return InvalidArgument("AlignFeatures: targets is " + std::to_string(targets.rows()) + " by " +
                           std::to_string(targets.cols()) + " for " +
                           std::to_string(features.size()) +
                           " features; it must be K by 2, one row per feature");
  }
  if (!std::isfinite(options.tolerance) || options.tolerance < 0) {
    return InvalidArgument("AlignFeatures: options.tolerance is " +
                           std::to_string(options.tolerance) +
                           "; it must be a finite, non-negative fraction of the diameter");
  }
  if (options.max_iterations < 0) {
    return InvalidArgument("AlignFeatures: options.max_iterations is " +
                           std::to_string(options.max_iterations) + "; it must be >= 0");
  }
  for (Eigen::Index triangle = 0; triangle < F.rows(); ++triangle) {
    for (int corner = 0; corner < 3; ++corner) {
      const int vertex = F(triangle, corner);
      if (vertex < 0 || vertex >= vertex_count) {
        return InvalidArgument("AlignFeatures: triangle " + std::to_string(triangle) +
                               " refers to vertex " + std::to_string(vertex) + " of " +
                               std::to_string(vertex_count));
      }
    }
  }
  if (!UV->allFinite()) return InvalidArgument("AlignFeatures: UV holds a NaN or infinity");
  if (!targets.allFinite()) {
    return InvalidArgument("AlignFeatures: targets hold a NaN or infinity");
  }
  return Status::Ok();
}

Status ValidateFeatures(const std::vector<bool>& fixed, const std::vector<int>& features) {
  const int vertex_count = static_cast<int>(fixed.size());
  std::vector<int> feature_of_vertex(fixed.size(), -1);
  for (size_t k = 0; k < features.size(); ++k) {
    const int vertex = features[k];
    const std::string name =
        "feature " + std::to_string(k) + " (vertex " + std::to_string(vertex) + ")";
    if (vertex < 0 || vertex >= vertex_count) {
      return InvalidArgument("AlignFeatures: " + name + " is not a vertex; there are " +
                             std::to_string(vertex_count));
    }
    if (fixed[vertex]) {
      return InvalidArgument("AlignFeatures: " + name +
                             " is fixed; features must be free (interior) vertices");
    }
    if (feature_of_vertex[vertex] >= 0) {
      return InvalidArgument("AlignFeatures: " + name + " repeats feature " +
                             std::to_string(feature_of_vertex[vertex]) + "; list each vertex once");
    }
    feature_of_vertex[vertex] = static_cast<int>(k);
  }
  return Status::Ok();
}

Status ValidateOrientation(const Eigen::MatrixXi& F, const Eigen::MatrixXd& uv) {
  int flipped = 0;
  Eigen::Index first = -1;
  for (Eigen::Index triangle = 0; triangle < F.rows(); ++triangle) {
    if (TwiceSignedArea(uv, F, static_cast<int>(triangle)) > 0) continue;
    if (first < 0) first = triangle;
    ++flipped;
  }
  if (flipped == 0) return Status::Ok();
  return InvalidArgument("AlignFeatures: the input embedding has " + std::to_string(flipped) +
                         " flipped or degenerate triangles (first: triangle " +
                         std::to_string(first) +
                         "); remove fold-overs first (RelaxFoldovers) so that every "
                         "triangle is counter-clockwise");
}

// Convex hull (Andrew's monotone chain), counter-clockwise, no collinear points.
std::vector<Eigen::Vector2d> ConvexHull(const Eigen::MatrixXd& uv) {
  std::vector<Eigen::Vector2d> points;
  points.reserve(uv.rows());
  for (Eigen::Index i = 0; i < uv.rows(); ++i) points.push_back(Row(uv, static_cast<int>(i)));
  std::sort(points.begin(), points.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  points.erase(std::unique(points.begin(), points.end()), points.end());
  if (points.size() < 3) return points;
  std::vector<Eigen::Vector2d> hull(2 * points.size());
  size_t size = 0;
  for (size_t i = 0; i < points.size(); ++i) {  // lower chain
    while (size >= 2 && TwiceSignedArea(hull[size - 2], hull[size - 1], points[i]) <= 0) --size;
    hull[size++] = points[i];
  }
  for (size_t i = points.size() - 1, lower = size + 1; i-- > 0;) {  // upper chain
    while (size >= lower && TwiceSignedArea(hull[size - 2], hull[size - 1], points[i]) <= 0) {
      --size;
    }
    hull[size++] = points[i];
  }
  hull.resize(size - 1);  // the last point repeats the first
  return hull;
}

// Largest distance between two points of a counter-clockwise convex polygon
// (rotating calipers, linear in its size).
double PolygonDiameter(const std::vector<Eigen::Vector2d>& hull) {
  const size_t n = hull.size();
  if (n < 2) return 0;
  if (n == 2) return (hull[1] - hull[0]).norm();
  double diameter = 0;
  size_t far = 1;
  for (size_t i = 0; i < n; ++i) {
    const size_t next = (i + 1) % n;
    while (TwiceSignedArea(hull[i], hull[next], hull[(far + 1) % n]) >
           TwiceSignedArea(hull[i], hull[next], hull[far])) {
      far = (far + 1) % n;
    }
    diameter = std::max({diameter, (hull[far] - hull[i]).norm(), (hull[far] - hull[next]).norm()});
  }
  return diameter;
}

double Cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

double PointSegmentDistance(const Eigen::Vector2d& point, const Eigen::Vector2d& a,
                            const Eigen::Vector2d& b) {
  const Eigen::Vector2d edge = b - a;
  const double length_squared = edge.squaredNorm();
  double t = length_squared > 0 ? (point - a).dot(edge) / length_squared : 0;
  t = std::clamp(t, 0.0, 1.0);
  return (point - (a + t * edge)).norm();
}

// What must not move: the mesh edges whose two ends are fixed, and the fixed
// vertices on no such edge. Its distance from a feature bounds the feature's
// support radius. The positions are copied: they never change.
class FixedSet {
 public:
  FixedSet(const Eigen::MatrixXi& F, const std::vector<bool>& fixed, const Eigen::MatrixXd& uv) {
    std::vector<std::pair<int, int>> edges;
    for (Eigen::Index triangle = 0; triangle < F.rows(); ++triangle) {
      for (int corner = 0; corner < 3; ++corner) {
        const int a = F(triangle, corner), b = F(triangle, (corner + 1) % 3);
        if (fixed[a] && fixed[b]) edges.emplace_back(std::min(a, b), std::max(a, b));
      }
    }
    std::sort(edges.begin(), edges.end());
    edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
    std::vector<bool> on_edge(fixed.size(), false);
    for (const auto& [a, b] : edges) {
      segments_.emplace_back(Row(uv, a), Row(uv, b));
      on_edge[a] = on_edge[b] = true;
    }
    for (size_t vertex = 0; vertex < fixed.size(); ++vertex) {
      if (fixed[vertex] && !on_edge[vertex]) points_.push_back(Row(uv, static_cast<int>(vertex)));
    }
  }

  // Where a feature moving in a straight line from start to target should stop
  // if the line crosses a fixed edge (the target is outside the domain): short
  // of the first crossing by half that edge's length (or half the way to it), so
  // that the triangles in between are not crushed. Nothing if it crosses none.
  std::optional<Eigen::Vector2d> StopBeforeCrossing(const Eigen::Vector2d& start,
                                                    const Eigen::Vector2d& target) const {
    const Eigen::Vector2d path = target - start;
    const double path_length = path.norm();
    double first = std::numeric_limits<double>::infinity(), edge_length = 0;
    for (const auto& [a, b] : segments_) {
      const Eigen::Vector2d edge = b - a, to_edge = a - start;
      const double denominator = Cross(path, edge);
      if (denominator == 0) continue;  // parallel
      const double along_path = Cross(to_edge, edge) / denominator;
      const double along_edge = Cross(to_edge, path) / denominator;
      if (along_path < 0 || along_path > 1 || along_edge < 0 || along_edge > 1) continue;
      if (along_path * path_length < first) {
        first = along_path * path_length;
        edge_length = edge.norm();
      }
    }
    if (!std::isfinite(first)) return std::nullopt;
    const double stop = first - std::min(edge_length, first) / 2;
    return Eigen::Vector2d(start + path * (stop / path_length));
  }

  // Infinity when nothing is fixed.
  double DistanceTo(const Eigen::Vector2d& point) const {
    double distance = std::numeric_limits<double>::infinity();
    for (const auto& [a, b] : segments_) {
      distance = std::min(distance, PointSegmentDistance(point, a, b));
    }
    for (const Eigen::Vector2d& fixed_point : points_) {
      distance = std::min(distance, (point - fixed_point).norm());
    }
    return distance;
  }

 private:
  std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> segments_;
  std::vector<Eigen::Vector2d> points_;
};

// The cubic smoothstep falling from 1 at s = 0 to 0 at s = 1, both with zero
// slope, its slope at most 1.5 in magnitude (at s = 1/2). Of the profiles tried
// (Wendland's C2 bump, (1 - s)^2, 1 - s) it left the least distortion.
double Bump(double s) {
  if (s >= 1) return 0;
  return (1 - s) * (1 - s) * (1 + 2 * s);
}

// The displacement field of one step (see the top of this file).
struct StepField {
  Eigen::MatrixXd positions;          // K by 2: the features now
  Eigen::MatrixXd steps;              // K by 2: their displacement in this step
  std::vector<double> support_radii;  // K

  // Calls visit(k, share) for every moving feature k whose bump covers point,
  // share being w_k(point) bump_k(point) step_k; returns the sum of the weights
  // w_k over all features. When point is at a feature, visits only that one
  // (with its step, if it moves) and returns infinity.
  template <typename Visit>
  double ForEachShare(const Eigen::Vector2d& point, Visit visit) const {
    double weight_sum = 0;
    for (Eigen::Index k = 0; k < positions.rows(); ++k) {
      const Eigen::Vector2d offset = point - Row(positions, static_cast<int>(k));
      const double squared = offset.squaredNorm();
      const Eigen::Vector2d step = Row(steps, static_cast<int>(k));
      const bool moving = step.x() != 0 || step.y() != 0;
      if (squared == 0) {
        if (moving) visit(static_cast<int>(k), step);
        return std::numeric_limits<double>::infinity();
      }
      const double weight = 1 / squared;
      weight_sum += weight;
      const double radius = support_radii[k];
      if (moving && squared < radius * radius) {
        visit(static_cast<int>(k),
              Eigen::Vector2d(weight * Bump(std::sqrt(squared) / radius) * step));
      }
    }
    return weight_sum;
  }

  Eigen::Vector2d DisplacementAt(const Eigen::Vector2d& point) const {
    Eigen::Vector2d numerator = Eigen::Vector2d::Zero();
    const double weight_sum =
        ForEachShare(point, [&](int, const Eigen::Vector2d& share) { numerator += share; });
    if (std::isinf(weight_sum)) return numerator;  // point is at a feature
    return weight_sum > 0 ? Eigen::Vector2d(numerator / weight_sum) : Eigen::Vector2d::Zero();
  }

  // Marks the features that make up a large part of the displacement at point.
  void Blame(const Eigen::Vector2d& point, std::vector<char>* blamed) const {
    std::vector<std::pair<int, double>> contributions;
    double largest = 0;
    ForEachShare(point, [&](int k, const Eigen::Vector2d& share) {
      contributions.emplace_back(k, share.norm());
      largest = std::max(largest, share.norm());
    });
    for (const auto& [k, contribution] : contributions) {
      if (contribution > 0 && contribution >= kBlameShare * largest) (*blamed)[k] = 1;
    }
  }
};

// Keeps triangles close to their input shape between steps: Gauss-Seidel sweeps
// over the free vertices of distorted triangles, each vertex taking one damped
// Newton step on the symmetric Dirichlet energy of its one ring,
//   E_i = sum_t rest_area_t (|J_t|^2 + |J_t^-1|^2),
// J_t the map from the triangle's input shape to its current one (4 for a
// rotation, infinite for a degenerate triangle). A move is kept only if every
// triangle of the ring stays counter-clockwise and E_i drops, so the vertex stays
// inside the kernel of its ring and nothing folds. Without this, material that a
// feature pushes ahead of it is squeezed into slivers that the next step flips.
class ShapeRelaxer {
 public:
  ShapeRelaxer(const Eigen::MatrixXi& F, const Eigen::MatrixXd& rest_uv,
               const std::vector<bool>& movable)
      : F_(F), movable_(movable), rest_areas_(F.rows()), gradients_(F.rows(), 6) {
    const size_t vertex_count = movable.size();
    ring_start_.assign(vertex_count + 1, 0);
    for (Eigen::Index t = 0; t < F.rows(); ++t) {
      for (int corner = 0; corner < 3; ++corner) ++ring_start_[F(t, corner) + 1];
    }
    for (size_t vertex = 0; vertex < vertex_count; ++vertex) {
      ring_start_[vertex + 1] += ring_start_[vertex];
    }
    ring_.resize(ring_start_.back());
    std::vector<int> fill(ring_start_.begin(), ring_start_.end() - 1);
    for (Eigen::Index t = 0; t < F.rows(); ++t) {
      const Eigen::Vector2d corners[3] = {Row(rest_uv, F(t, 0)), Row(rest_uv, F(t, 1)),
                                          Row(rest_uv, F(t, 2))};
      const double twice_area = TwiceSignedArea(corners[0], corners[1], corners[2]);
      rest_areas_[t] = twice_area / 2;
      for (int corner = 0; corner < 3; ++corner) {
        // The gradient of the corner's barycentric coordinate: the opposite
        // edge turned a quarter inwards over twice the area.
        const Eigen::Vector2d opposite = corners[(corner + 2) % 3] - corners[(corner + 1) % 3];
        gradients_(t, 2 * corner) = -opposite.y() / twice_area;
        gradients_(t, 2 * corner + 1) = opposite.x() / twice_area;
        ring_[fill[F(t, corner)]++] = {static_cast<int>(t), corner};
      }
    }
  }

  // Sweeps the movable vertices of the triangles whose distortion exceeds
  // kRelaxedDistortion.
  void Relax(int sweeps, Eigen::MatrixXd* uv) {
    marked_.assign(movable_.size(), 0);
    for (Eigen::Index t = 0; t < F_.rows(); ++t) {
      if (Distortion(Jacobian(static_cast<int>(t), *uv)) <= kRelaxedDistortion) continue;
      for (int corner = 0; corner < 3; ++corner) marked_[F_(t, corner)] = movable_[F_(t, corner)];
    }
    for (int sweep = 0; sweep < sweeps; ++sweep) {
      for (size_t vertex = 0; vertex < marked_.size(); ++vertex) {
        if (marked_[vertex]) RelaxVertex(static_cast<int>(vertex), uv);
      }
    }
  }

 private:
  struct Corner {
    int triangle;
    int corner;
  };

  // Above this, a triangle's vertices are relaxed: 4 is the undistorted
  // minimum, 5 about a stretch by 1.6 in one direction.
  static constexpr double kRelaxedDistortion = 5.0;

  Eigen::Vector2d Gradient(int triangle, int corner) const {
    return Eigen::Vector2d(gradients_(triangle, 2 * corner), gradients_(triangle, 2 * corner + 1));
  }

  Eigen::Matrix2d Jacobian(int triangle, const Eigen::MatrixXd& uv) const {
    Eigen::Matrix2d jacobian = Eigen::Matrix2d::Zero();
    for (int corner = 0; corner < 3; ++corner) {
      jacobian += Row(uv, F_(triangle, corner)) * Gradient(triangle, corner).transpose();
    }
    return jacobian;
  }

  static double Distortion(const Eigen::Matrix2d& jacobian) {
    const double determinant = jacobian.determinant();
    if (!(determinant > 0)) return std::numeric_limits<double>::infinity();
    return jacobian.squaredNorm() * (1 + 1 / (determinant * determinant));
  }

  // One damped Newton step of vertex on its ring's energy, with a positive
  // definite approximation of the Hessian (the terms mixing |J|^2 and det J are
  // left out).
  void RelaxVertex(int vertex, Eigen::MatrixXd* uv) {
    jacobians_.clear();
    barycentric_gradients_.clear();
    ring_areas_.clear();
    double energy = 0;
    Eigen::Vector2d gradient = Eigen::Vector2d::Zero();
    Eigen::Matrix2d hessian = Eigen::Matrix2d::Zero();
    for (int entry = ring_start_[vertex]; entry < ring_start_[vertex + 1]; ++entry) {
      const auto [triangle, corner] = ring_[entry];
      const Eigen::Matrix2d jacobian = Jacobian(triangle, *uv);
      const Eigen::Vector2d b = Gradient(triangle, corner);  // dJ = dx b^T
      const double determinant = jacobian.determinant();
      if (!(determinant > 0)) return;
      const double squared_norm = jacobian.squaredNorm();
      const double inverse_squared = 1 / (determinant * determinant);
      Eigen::Matrix2d cofactor;
      cofactor << jacobian(1, 1), -jacobian(1, 0), -jacobian(0, 1), jacobian(0, 0);
      const Eigen::Vector2d norm_gradient = 2 * jacobian * b;
      const Eigen::Vector2d determinant_gradient = cofactor * b;
      const double area = rest_areas_[triangle];
      energy += area * squared_norm * (1 + inverse_squared);
      gradient += area * ((1 + inverse_squared) * norm_gradient -
                          2 * squared_norm * inverse_squared / determinant * determinant_gradient);
      hessian += area * (2 * b.squaredNorm() * (1 + inverse_squared) * Eigen::Matrix2d::Identity() +
                         6 * squared_norm * inverse_squared * inverse_squared *
                             determinant_gradient * determinant_gradient.transpose());
      jacobians_.push_back(jacobian);
      barycentric_gradients_.push_back(b);
      ring_areas_.push_back(area);
    }
    const Eigen::Vector2d direction = -hessian.ldlt().solve(gradient);
    if (!direction.allFinite()) return;
    for (double length = 1; length > 1.0 / 64; length /= 2) {
      const Eigen::Vector2d move = length * direction;
      double trial_energy = 0;
      for (size_t i = 0; i < jacobians_.size() && trial_energy < energy; ++i) {
        trial_energy += ring_areas_[i] *
                        Distortion(jacobians_[i] + move * barycentric_gradients_[i].transpose());
      }
      if (trial_energy < energy && RingStaysCounterClockwise(vertex, move, uv)) return;
    }
  }

  // Moves vertex by move if that leaves every triangle of its ring with a
  // positive signed area as TwiceSignedArea computes it (the test the result is
  // held to, which the Jacobians' determinants only approximate in round-off).
  bool RingStaysCounterClockwise(int vertex, const Eigen::Vector2d& move,
                                 Eigen::MatrixXd* uv) const {
    const Eigen::RowVector2d old_position = uv->row(vertex);
    uv->row(vertex) += move.transpose();
    for (int entry = ring_start_[vertex]; entry < ring_start_[vertex + 1]; ++entry) {
      if (!(TwiceSignedArea(*uv, F_, ring_[entry].triangle) > 0)) {
        uv->row(vertex) = old_position;
        return false;
      }
    }
    return true;
  }

  const Eigen::MatrixXi& F_;
  const std::vector<bool> movable_;  // V: neither fixed nor a feature
  std::vector<double> rest_areas_;   // F
  Eigen::MatrixXd gradients_;        // F by 6: the corners' barycentric gradients at rest
  std::vector<int> ring_start_;      // V + 1 offsets into ring_
  std::vector<Corner> ring_;         // the corners of each vertex, grouped by vertex
  std::vector<char> marked_;
  std::vector<Eigen::Matrix2d> jacobians_;  // scratch: the ring being relaxed
  std::vector<Eigen::Vector2d> barycentric_gradients_;
  std::vector<double> ring_areas_;
};

// V flags: neither fixed nor a feature.
std::vector<bool> FreeVertexFlags(const std::vector<bool>& fixed,
                                  const std::vector<int>& features) {
  std::vector<bool> free = fixed;
  free.flip();
  for (int vertex : features) free[vertex] = false;
  return free;
}

double SegmentDistance(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c,
                       const Eigen::Vector2d& d) {
  const double abc = Cross(b - a, c - a), abd = Cross(b - a, d - a);
  const double cda = Cross(d - c, a - c), cdb = Cross(d - c, b - c);
  if (((abc > 0 && abd < 0) || (abc < 0 && abd > 0)) &&
      ((cda > 0 && cdb < 0) || (cda < 0 && cdb > 0))) {
    return 0;  // they cross
  }
  return std::min({PointSegmentDistance(a, c, d), PointSegmentDistance(b, c, d),
                   PointSegmentDistance(c, a, b), PointSegmentDistance(d, a, b)});
}

// Plans the way of each feature to its goal as straight legs, the last ending
// on the goal. The way is the straight line unless that runs within the
// clearance (kClearanceEdges of the longer ring edge) of the way of a feature
// that moves less than half as far, which would crush the triangles between
// them; then it is the shortest path over mesh edges whose vertices keep the
// clearance from every such way (A*), cut to as few legs as keep it. The roomy
// clearance is kept unless that costs too long a detour; a feature that cannot
// keep even the tight one goes straight. Features that move alike need no
// plan: consistent motions do not collide, and inconsistent ones (two features
// swapping places) are not asked for.
class WayPlanner {
 public:
  WayPlanner(const Eigen::MatrixXi& F, const std::vector<bool>& fixed,
             const std::vector<int>& features, const Eigen::MatrixXd& goals,
             const Eigen::MatrixXd& uv)
      : fixed_(fixed),
        features_(features),
        goals_(goals),
        uv_(uv),
        ring_edges_(features.size(), 0) {
    // Each vertex lists the other two corners of each of its triangles, so an
    // inner edge's far end appears twice, which costs A* nothing.
    neighbour_start_.assign(fixed.size() + 1, 0);
    for (Eigen::Index t = 0; t < F.rows(); ++t) {
      for (int corner = 0; corner < 3; ++corner) neighbour_start_[F(t, corner) + 1] += 2;
    }
    for (size_t vertex = 0; vertex < fixed.size(); ++vertex) {
      neighbour_start_[vertex + 1] += neighbour_start_[vertex];
    }
    neighbours_.resize(neighbour_start_.back());
    std::vector<int> fill(neighbour_start_.begin(), neighbour_start_.end() - 1);
    for (Eigen::Index t = 0; t < F.rows(); ++t) {
      for (int corner = 0; corner < 3; ++corner) {
        const int vertex = F(t, corner);
        neighbours_[fill[vertex]++] = F(t, (corner + 1) % 3);
        neighbours_[fill[vertex]++] = F(t, (corner + 2) % 3);
      }
    }
    for (size_t k = 0; k < features.size(); ++k) {
      const int vertex = features[k];
      for (int entry = neighbour_start_[vertex]; entry < neighbour_start_[vertex + 1]; ++entry) {
        ring_edges_[k] =
            std::max(ring_edges_[k], (Position(neighbours_[entry]) - Position(vertex)).norm());
      }
    }
  }

  std::vector<Eigen::Vector2d> Plan(int k) const {
    const Eigen::Vector2d start = Position(features_[k]), goal = Row(goals_, k);
    if (goal == start) return {goal};
    const std::optional<Legs> roomy = PlanWithClearance(k, kRoomyClearanceEdges);
    if (roomy && roomy->size() == 1) return *roomy;  // straight
    const std::optional<Legs> tight = PlanWithClearance(k, kTightClearanceEdges);
    if (roomy && (!tight || Length(start, *roomy) <= kRoomyDetour * Length(start, *tight))) {
      return *roomy;
    }
    return tight ? *tight : Legs{goal};
  }

 private:
  using Legs = std::vector<Eigen::Vector2d>;  // the ends of straight legs, the last the goal

  struct Obstacle {
    Eigen::Vector2d start, goal;  // the other feature's way
    double clearance;
  };

  // Feature k's way keeping clearance_edges: straight if that keeps it, else
  // the shortest clear path cut to as few legs as keep it; nothing if no path
  // keeps it.
  std::optional<Legs> PlanWithClearance(int k, double clearance_edges) const {
    const Eigen::Vector2d start = Position(features_[k]), goal = Row(goals_, k);
    const std::vector<Obstacle> obstacles = ObstaclesTo(k, clearance_edges);
    if (Clear(start, goal, obstacles)) return Legs{goal};
    Legs path = ShortestClearPath(features_[k], goal, obstacles);
    if (path.empty()) return std::nullopt;
    path.push_back(goal);
    Legs legs;  // greedy: the farthest point still in clear sight
    Eigen::Vector2d from = start;
    for (size_t next = 0; next < path.size();) {
      size_t farthest = next;
      for (size_t candidate = next + 1; candidate < path.size(); ++candidate) {
        if (Clear(from, path[candidate], obstacles)) farthest = candidate;
      }
      from = path[farthest];
      legs.push_back(from);
      next = farthest + 1;
    }
    return legs;
  }

  static double Length(const Eigen::Vector2d& start, const Legs& legs) {
    double length = 0;
    Eigen::Vector2d from = start;
    for (const Eigen::Vector2d& to : legs) {
      length += (to - from).norm();
      from = to;
    }
    return length;
  }

  // The ways of the features that move less than kSlowerFraction as far as
  // feature k, each with clearance_edges of the longer of the two ring edges.
  std::vector<Obstacle> ObstaclesTo(int k, double clearance_edges) const {
    const double way_length = (Row(goals_, k) - Position(features_[k])).norm();
    std::vector<Obstacle> obstacles;
    for (size_t j = 0; j < features_.size(); ++j) {
      const Eigen::Vector2d other_start = Position(features_[j]);
      const Eigen::Vector2d other_goal = Row(goals_, static_cast<int>(j));
      if (static_cast<int>(j) == k ||
          (other_goal - other_start).norm() > kSlowerFraction * way_length) {
        continue;
      }
      const double clearance = clearance_edges * std::max(ring_edges_[k], ring_edges_[j]);
      obstacles.push_back({other_start, other_goal, clearance});
    }
    return obstacles;
  }

  // A feature moves at most this fraction as far as another to be an obstacle
  // to it.
  static constexpr double kSlowerFraction = 0.5;

  Eigen::Vector2d Position(int vertex) const { return Row(uv_, vertex); }

  static bool Clear(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                    const std::vector<Obstacle>& obstacles) {
    for (const Obstacle& obstacle : obstacles) {
      if (SegmentDistance(a, b, obstacle.start, obstacle.goal) < obstacle.clearance) return false;
    }
    return true;
  }

  // Vertex positions from the feature's vertex to the clear free vertex nearest
  // the goal (A* over edges, Euclidean lengths), without the start; empty if
  // that vertex cannot be reached.
  std::vector<Eigen::Vector2d> ShortestClearPath(int start, const Eigen::Vector2d& goal,
                                                 const std::vector<Obstacle>& obstacles) const {
    const int vertex_count = static_cast<int>(fixed_.size());
    std::vector<char> clear(fixed_.size(), 0);
    int end = -1;
    double end_distance = std::numeric_limits<double>::infinity();
    for (int vertex = 0; vertex < vertex_count; ++vertex) {
      if (fixed_[vertex]) continue;
      const Eigen::Vector2d position = Position(vertex);
      clear[vertex] = vertex == start || Clear(position, position, obstacles);
      const double distance = (position - goal).norm();
      if (clear[vertex] && distance < end_distance) {
        end = vertex;
        end_distance = distance;
      }
    }
    if (end < 0) return {};
    std::vector<double> cost(fixed_.size(), std::numeric_limits<double>::infinity());
    std::vector<int> previous(fixed_.size(), -1);
    using Entry = std::pair<double, int>;  // estimate, vertex
    std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> queue;
    const Eigen::Vector2d end_position = Position(end);
    cost[start] = 0;
    queue.emplace((Position(start) - end_position).norm(), start);
    while (!queue.empty() && queue.top().second != end) {
      const auto [estimate, vertex] = queue.top();
      queue.pop();
      if (estimate > cost[vertex] + (Position(vertex) - end_position).norm()) continue;  // stale
      for (int entry = neighbour_start_[vertex]; entry < neighbour_start_[vertex + 1]; ++entry) {
        const int next = neighbours_[entry];
        if (!clear[next]) continue;
        const double next_cost = cost[vertex] + (Position(next) - Position(vertex)).norm();
        if (next_cost >= cost[next]) continue;
        cost[next] = next_cost;
        previous[next] = vertex;
        queue.emplace(next_cost + (Position(next) - end_position).norm(), next);
      }
    }
    if (queue.empty()) return {};
    std::vector<Eigen::Vector2d> path;
    for (int vertex = end; vertex != start; vertex = previous[vertex]) {
      path.push_back(Position(vertex));
    }
    std::reverse(path.begin(), path.end());
    return path;
  }

  const std::vector<bool>& fixed_;
  const std::vector<int>& features_;
  const Eigen::MatrixXd& goals_;
  const Eigen::MatrixXd& uv_;
  std::vector<int> neighbour_start_;  // V + 1 offsets into neighbours_
  std::vector<int> neighbours_;
  std::vector<double> ring_edges_;  // K: the longest edge from each feature
};

// The iteration's state and its two halves: planning a step and trying it.
class FeatureFlow {
 public:
  FeatureFlow(const Eigen::MatrixXi& F, const std::vector<bool>& fixed,
              const std::vector<int>& features, const Eigen::MatrixXd& targets, double diameter,
              const Eigen::MatrixXd& uv)
      : F_(F),
        features_(features),
        fixed_set_(F, fixed, uv),
        relaxer_(F, uv, FreeVertexFlags(fixed, features)),
        diameter_(diameter),
        ways_(features.size()),
        next_leg_(features.size(), 0),
        step_scales_(features.size(), 1.0),
        landing_(features.size(), 0),
        stuck_(features.size(), 0),
        window_start_remaining_(features.size(), std::numeric_limits<double>::infinity()) {
    const std::vector<bool> free = FreeVertexFlags(fixed, features);
    for (size_t vertex = 0; vertex < free.size(); ++vertex) {
      if (free[vertex]) free_vertices_.push_back(static_cast<int>(vertex));
    }
    Eigen::MatrixXd goals = targets;
    for (size_t k = 0; k < features.size(); ++k) {
      const int row = static_cast<int>(k);
      const std::optional<Eigen::Vector2d> stop =
          fixed_set_.StopBeforeCrossing(Row(uv, features[k]), Row(targets, row));
      if (stop) goals.row(row) = stop->transpose();
    }
    const WayPlanner planner(F, fixed, features, goals, uv);
    for (size_t k = 0; k < features.size(); ++k) ways_[k] = planner.Plan(static_cast<int>(k));
    UpdateAreas(uv);
    const Eigen::Index feature_count = static_cast<Eigen::Index>(features.size());
    field_.positions.resize(feature_count, 2);
    field_.steps.resize(feature_count, 2);
    field_.support_radii.resize(features.size());
  }

  // Fills the step field from the current embedding. Returns false when no
  // feature can move any more (all are at their goal or stuck).
  bool PlanStep(const Eigen::MatrixXd& uv) {
    const int feature_count = static_cast<int>(features_.size());
    const bool window_ends = ++plans_ % kProgressWindow == 0;
    std::vector<double> fractions(features_.size(), 0);  // of the remaining way
    std::vector<double> remaining(features_.size(), 0);
    bool any_can_move = false;
    double common_fraction = 1;
    for (int k = 0; k < feature_count; ++k) {
      const Eigen::Vector2d position = Row(uv, features_[k]);
      field_.positions.row(k) = position.transpose();
      field_.support_radii[k] = std::min(fixed_set_.DistanceTo(position), diameter_);
      remaining[k] = RemainingWay(k, position);
      if (window_ends) {
        stuck_[k] |= remaining[k] > (1 - kMinProgress) * window_start_remaining_[k];
        window_start_remaining_[k] = remaining[k];
      }
      if (remaining[k] == 0 || stuck_[k]) continue;
      any_can_move = true;
      const double reach = step_scales_[k] * kStepFraction * field_.support_radii[k];
      fractions[k] = std::min(1.0, reach / remaining[k]);
      if (fractions[k] >= kLaggingFraction) {
        common_fraction = std::min(common_fraction, fractions[k]);
      }
    }
    for (int k = 0; k < feature_count; ++k) {
      const Eigen::Vector2d to_aim = Aim(k) - Row(field_.positions, k);
      const double length = std::min(fractions[k], common_fraction) * remaining[k];
      landing_[k] = length > 0 && length >= to_aim.norm();
      const Eigen::Vector2d step = landing_[k]  ? to_aim
                                   : length > 0 ? Eigen::Vector2d(to_aim * (length / to_aim.norm()))
                                                : Eigen::Vector2d::Zero();
      field_.steps.row(k) = step.transpose();
    }
    return any_can_move;
  }

  // Applies the planned step to uv if it keeps every triangle counter-clockwise
  // with at least kMinAreaRatio of its area, then relaxes; otherwise halves the
  // step of the features to blame. Returns whether the step was taken.
  bool TryStep(Eigen::MatrixXd* uv) {
    trial_ = *uv;
    for (int vertex : free_vertices_) {
      const Eigen::Vector2d displacement = field_.DisplacementAt(Row(*uv, vertex));
      if (displacement.x() != 0 || displacement.y() != 0) {
        trial_.row(vertex) += displacement.transpose();
      }
    }
    for (size_t k = 0; k < features_.size(); ++k) {
      if (landing_[k]) {  // exactly on the aim, not at p + (aim - p)
        trial_.row(features_[k]) = Aim(static_cast<int>(k)).transpose();
      } else {
        trial_.row(features_[k]) += field_.steps.row(static_cast<Eigen::Index>(k));
      }
    }
    refused_.clear();
    for (Eigen::Index triangle = 0; triangle < F_.rows(); ++triangle) {
      const double area = TwiceSignedArea(trial_, F_, static_cast<int>(triangle));
      if (!(area >= kMinAreaRatio * areas_[triangle])) {
        refused_.push_back(static_cast<int>(triangle));
      }
    }
    if (!refused_.empty()) {
      HalveBlamedSteps(*uv);
      return false;
    }
    uv->swap(trial_);
    relaxer_.Relax(kRelaxationSweeps, uv);
    UpdateAreas(*uv);
    for (size_t k = 0; k < features_.size(); ++k) {
      step_scales_[k] = std::min(1.0, kStepGrowth * step_scales_[k]);
      if (landing_[k] && next_leg_[k] + 1 < ways_[k].size()) ++next_leg_[k];
    }
    return true;
  }

  // Relaxes what the steps left distorted a little further.
  void Finish(Eigen::MatrixXd* uv) { relaxer_.Relax(kFinalRelaxationSweeps, uv); }

 private:
  Eigen::Vector2d Aim(int k) const { return ways_[k][next_leg_[k]]; }

  // Along the legs still ahead; 0 at the goal.
  double RemainingWay(int k, const Eigen::Vector2d& position) const {
    double length = (Aim(k) - position).norm();
    for (size_t leg = next_leg_[k] + 1; leg < ways_[k].size(); ++leg) {
      length += (ways_[k][leg] - ways_[k][leg - 1]).norm();
    }
    return length;
  }

  void UpdateAreas(const Eigen::MatrixXd& uv) {
    areas_.resize(F_.rows());
    for (Eigen::Index triangle = 0; triangle < F_.rows(); ++triangle) {
      areas_[triangle] = TwiceSignedArea(uv, F_, static_cast<int>(triangle));
    }
  }

  void HalveBlamedSteps(const Eigen::MatrixXd& uv) {
    std::vector<char> blamed(features_.size(), 0);
    for (int triangle : refused_) {
      for (int corner = 0; corner < 3; ++corner) {
        field_.Blame(Row(uv, F_(triangle, corner)), &blamed);
      }
    }
    if (std::find(blamed.begin(), blamed.end(), 1) == blamed.end()) blamed.assign(blamed.size(), 1);
    for (size_t k = 0; k < features_.size(); ++k) {
      if (!blamed[k]) continue;
      const double step_length = field_.steps.row(static_cast<Eigen::Index>(k)).norm();
      const double full_reach = kStepFraction * field_.support_radii[k];
      if (full_reach > 0) {
        step_scales_[k] = std::min(step_scales_[k], 0.5 * step_length / full_reach);
      }
    }
  }

  const Eigen::MatrixXi& F_;
  const std::vector<int>& features_;
  const FixedSet fixed_set_;
  ShapeRelaxer relaxer_;
  const double diameter_;
  std::vector<std::vector<Eigen::Vector2d>> ways_;  // K: the legs' ends, the last the goal
  std::vector<size_t> next_leg_;                    // K: into ways_
  std::vector<int> free_vertices_;                  // neither fixed nor a feature
  std::vector<double> areas_;                       // twice the signed area of each triangle now
  std::vector<double> step_scales_;  // K, in (0, 1]: the adaptive share of the full reach
  std::vector<char> landing_;        // K: this step ends exactly on the aim
  std::vector<char> stuck_;          // K: given up on
  std::vector<double> window_start_remaining_;  // K
  int plans_ = 0;
  StepField field_;
  Eigen::MatrixXd trial_;
  std::vector<int> refused_;
};

double MaxResidual(const std::vector<int>& features, const Eigen::MatrixXd& targets,
                   const Eigen::MatrixXd& uv) {
  double residual = 0;
  for (size_t k = 0; k < features.size(); ++k) {
    residual =
        std::max(residual, (Row(uv, features[k]) - Row(targets, static_cast<int>(k))).norm());
  }
  return residual;
}

int CountFoldovers(const Eigen::MatrixXi& F, const Eigen::MatrixXd& uv) {
  int foldovers = 0;
  for (Eigen::Index triangle = 0; triangle < F.rows(); ++triangle) {
    foldovers += TwiceSignedArea(uv, F, static_cast<int>(triangle)) <= 0;
  }
  return foldovers;
}

}  // namespace

StatusOr<AlignmentResult> AlignFeatures(const Eigen::MatrixXi& F, const std::vector<bool>& fixed,
                                        const std::vector<int>& features,
                                        const Eigen::MatrixXd& targets,
                                        const AlignmentOptions& options, Eigen::MatrixXd* UV) {
  RIGCOOK_RETURN_IF_ERROR(ValidateShapes(F, fixed, features, targets, options, UV));
  RIGCOOK_RETURN_IF_ERROR(ValidateFeatures(fixed, features));
  RIGCOOK_RETURN_IF_ERROR(ValidateOrientation(F, *UV));

  const double measured_diameter = PolygonDiameter(ConvexHull(*UV));
  const double diameter = measured_diameter > 0 ? measured_diameter : 1;
  const double tolerance_length = options.tolerance * diameter;
  AlignmentResult result;
  if (MaxResidual(features, targets, *UV) > tolerance_length) {
    FeatureFlow flow(F, fixed, features, targets, diameter, *UV);
    while (result.iterations < options.max_iterations && flow.PlanStep(*UV)) {
      flow.TryStep(UV);
      ++result.iterations;
    }
    flow.Finish(UV);
  }
  result.max_residual = MaxResidual(features, targets, *UV) / diameter;
  result.foldovers = CountFoldovers(F, *UV);
  return result;
}

}  // namespace rigcook::clone
