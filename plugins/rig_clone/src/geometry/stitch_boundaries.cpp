#include "stitch_boundaries.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>

#include "closest_point.h"
#include "mesh_connectivity.h"
#include "surface_topology.h"

namespace rigcook::clone {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct Loop {
  std::vector<int> vertices;
  int part = -1;
  Eigen::Vector3d low, high;
  double perimeter = 0;
};

double DistanceToSegment(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return (a + ClosestSegmentParameter(p, a, b) * (b - a) - p).norm();
}

// The largest distance from a vertex of `from` to the closed polyline `to`,
// and the index on `to` of the segment nearest to `from`'s first vertex.
double OneSidedDistance(const Eigen::MatrixXd& V, const Loop& from, const Loop& to, double give_up,
                        int* nearest_to_first) {
  double worst = 0;
  const size_t n = to.vertices.size();
  for (size_t i = 0; i < from.vertices.size(); ++i) {
    const Eigen::Vector3d p = V.row(from.vertices[i]).transpose();
    double best = std::numeric_limits<double>::infinity();
    for (size_t j = 0; j < n; ++j) {
      const double d = DistanceToSegment(p, V.row(to.vertices[j]).transpose(), V.row(to.vertices[(j + 1) % n]).transpose());
      if (d < best) {
        best = d;
        if (i == 0 && nearest_to_first) *nearest_to_first = static_cast<int>(j);
      }
    }
    worst = std::max(worst, best);
    if (worst > give_up) return worst;
  }
  return worst;
}

// Mean cosine between the tangents of loop a and of b walked in reverse, each
// of a's vertices against b's nearest: positive when the loops run in opposite
// directions (parts oriented consistently), negative when one is inside out.
double ReversedAgreement(const Eigen::MatrixXd& V, const std::vector<int>& a, const std::vector<int>& b_reversed) {
  double sum = 0;
  const size_t n = a.size(), m = b_reversed.size();
  for (size_t i = 0; i < n; ++i) {
    size_t j = 0;
    double best = std::numeric_limits<double>::infinity();
    for (size_t k = 0; k < m; ++k) {
      const double d = (V.row(b_reversed[k]) - V.row(a[i])).squaredNorm();
      if (d < best) best = d, j = k;
    }
    const Eigen::Vector3d ta = (V.row(a[(i + 1) % n]) - V.row(a[(i + n - 1) % n])).transpose();
    const Eigen::Vector3d tb = (V.row(b_reversed[(j + 1) % m]) - V.row(b_reversed[(j + m - 1) % m])).transpose();
    const double norms = ta.norm() * tb.norm();
    if (norms > 0) sum += ta.dot(tb) / norms;
  }
  return sum / static_cast<double>(n);
}

// Zips loop a (as the faces wind it) and loop b walked in reverse, both starting
// at matched vertices, into a strip of |a| + |b| triangles.
void Zip(const Eigen::MatrixXd& V, const std::vector<int>& a, const std::vector<int>& b,
         std::vector<Eigen::Vector3i>* faces) {
  const size_t n = a.size(), m = b.size();
  size_t i = 0, j = 0;
  auto A = [&](size_t k) { return a[k % n]; };
  auto B = [&](size_t k) { return b[k % m]; };
  while (i < n || j < m) {
    bool advance_a;
    if (i == n) {
      advance_a = false;
    } else if (j == m) {
      advance_a = true;
    } else {
      const double diagonal_a = (V.row(A(i + 1)) - V.row(B(j))).squaredNorm();
      const double diagonal_b = (V.row(A(i)) - V.row(B(j + 1))).squaredNorm();
      advance_a = diagonal_a <= diagonal_b;
    }
    if (advance_a) {
      faces->emplace_back(A(i + 1), A(i), B(j));
      ++i;
    } else {
      faces->emplace_back(B(j), B(j + 1), A(i));
      ++j;
    }
  }
}

}  // namespace

StitchResult StitchOpenBoundaries(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                                  const std::vector<int>& part, double tolerance) {
  StitchResult result;
  const MeshConnectivity connectivity(static_cast<int>(V.rows()), F);
  bool pinched = false;
  std::vector<std::vector<int>> raw = BoundaryLoops(connectivity, F, &pinched);
  // A vertex on several loops is a pinch: leave those loops alone.
  std::vector<int> loops_at(static_cast<size_t>(V.rows()), 0);
  for (const auto& loop : raw) {
    for (int v : loop) ++loops_at[v];
  }
  std::vector<int> part_of_vertex(static_cast<size_t>(V.rows()), -1);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) part_of_vertex[F(f, k)] = part[f];
  }
  std::vector<Loop> loops;
  for (auto& vertices : raw) {
    if (vertices.size() < 3) continue;
    if (std::any_of(vertices.begin(), vertices.end(), [&](int v) { return loops_at[v] != 1; })) continue;
    Loop loop;
    loop.part = part_of_vertex[vertices[0]];
    loop.low = loop.high = V.row(vertices[0]).transpose();
    for (size_t i = 0; i < vertices.size(); ++i) {
      const Eigen::Vector3d p = V.row(vertices[i]).transpose();
      loop.low = loop.low.cwiseMin(p);
      loop.high = loop.high.cwiseMax(p);
      loop.perimeter += (V.row(vertices[(i + 1) % vertices.size()]) - V.row(vertices[i])).norm();
    }
    loop.vertices = std::move(vertices);
    loops.push_back(std::move(loop));
  }
  // Candidate seams, closest first (ties by loop order, so the result is deterministic).
  struct Candidate {
    double gap;
    size_t first, second;
    int start;  // segment of `second` nearest to `first`'s first vertex
  };
  std::vector<Candidate> candidates;
  for (size_t x = 0; x < loops.size(); ++x) {
    for (size_t y = x + 1; y < loops.size(); ++y) {
      const Loop& a = loops[x];
      const Loop& b = loops[y];
      if (a.part == b.part) continue;
      if (((a.low - b.high).array() > tolerance).any() || ((b.low - a.high).array() > tolerance).any()) continue;
      const double limit = std::min(tolerance, 0.5 * std::min(a.perimeter, b.perimeter) / (2 * kPi));
      int start = 0;
      const double ab = OneSidedDistance(V, a, b, limit, &start);
      if (ab > limit) continue;
      const double ba = OneSidedDistance(V, b, a, limit, nullptr);
      if (ba > limit) continue;
      candidates.push_back({std::max(ab, ba), x, y, start});
    }
  }
  std::sort(candidates.begin(), candidates.end(), [](const Candidate& p, const Candidate& q) {
    return std::tie(p.gap, p.first, p.second) < std::tie(q.gap, q.first, q.second);
  });
  std::vector<char> used(loops.size(), 0);
  std::vector<Eigen::Vector3i> faces;
  for (const Candidate& c : candidates) {
    if (used[c.first] || used[c.second]) continue;
    const Loop& a = loops[c.first];
    const Loop& b = loops[c.second];
    // b walked in reverse, from the end of its segment nearest to a's first vertex.
    const size_t m = b.vertices.size();
    const Eigen::Vector3d a0 = V.row(a.vertices[0]).transpose();
    const size_t s0 = static_cast<size_t>(c.start), s1 = (s0 + 1) % m;
    const size_t begin = (V.row(b.vertices[s0]).transpose() - a0).norm() <= (V.row(b.vertices[s1]).transpose() - a0).norm() ? s0 : s1;
    std::vector<int> b_reversed(m);
    for (size_t k = 0; k < m; ++k) b_reversed[k] = b.vertices[(begin + m - k) % m];
    if (ReversedAgreement(V, a.vertices, b_reversed) <= 0) continue;  // inconsistently oriented parts
    Zip(V, a.vertices, b_reversed, &faces);
    used[c.first] = used[c.second] = 1;
    result.seams.push_back({a.part, b.part, static_cast<int>(a.vertices.size() + m), c.gap});
  }
  result.bridge_faces.resize(static_cast<Eigen::Index>(faces.size()), 3);
  for (size_t f = 0; f < faces.size(); ++f) result.bridge_faces.row(static_cast<Eigen::Index>(f)) = faces[f];
  return result;
}

}  // namespace rigcook::clone
