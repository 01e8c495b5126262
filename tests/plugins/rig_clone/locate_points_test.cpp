// Tests of PointLocator against a brute-force scan of every triangle: random
// points inside jittered-grid and fan triangulations, points exactly on edges
// and vertices, points a hair or far outside, gaps between triangles,
// degenerate triangles, an empty mesh, and meshes whose giant triangles would
// overflow an unbudgeted grid.
#include "geometry/locate_points.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <climits>
#include <cmath>
#include <limits>
#include <map>
#include <random>
#include <utility>
#include <vector>

namespace rigcook::clone {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct Mesh {
  Eigen::MatrixXd UV;  // V by 2
  Eigen::MatrixXi F;   // F by 3
};

Eigen::Vector2d Corner(const Mesh& mesh, int triangle, int k) {
  return mesh.UV.row(mesh.F(triangle, k)).transpose();
}

double Cross(const Eigen::Vector2d& u, const Eigen::Vector2d& v) {
  return u.x() * v.y() - u.y() * v.x();
}

double SegmentDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                       const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double length_squared = ab.squaredNorm();
  const double t = length_squared == 0 ? 0 : std::clamp((p - a).dot(ab) / length_squared, 0.0, 1.0);
  return (p - (a + t * ab)).norm();
}

// The reference: every triangle scanned, written for plainness, not speed.
class BruteForce {
 public:
  explicit BruteForce(const Mesh& mesh) : corners_(mesh.F.rows()), double_areas_(mesh.F.rows()) {
    for (int t = 0; t < mesh.F.rows(); ++t) {
      for (int k = 0; k < 3; ++k) corners_[t][k] = Corner(mesh, t, k);
      const auto& [a, b, c] = corners_[t];
      double_areas_[t] = Cross(b - a, c - a);
    }
  }

  int size() const { return static_cast<int>(corners_.size()); }
  const std::array<Eigen::Vector2d, 3>& corners(int t) const { return corners_[t]; }

  bool IsDegenerate(int t) const { return double_areas_[t] == 0; }

  // The signed sub-areas opposite each corner, positive inside a CCW triangle.
  Eigen::Vector3d SubAreas(int t, const Eigen::Vector2d& p) const {
    const auto& [a, b, c] = corners_[t];
    return Eigen::Vector3d(Cross(c - b, p - b), Cross(a - c, p - c), Cross(b - a, p - a));
  }

  bool StrictlyContains(int t, const Eigen::Vector2d& p) const {
    const double area = double_areas_[t];
    const Eigen::Vector3d sub = SubAreas(t, p);
    return area > 0 ? sub.minCoeff() > 0 : area < 0 && sub.maxCoeff() < 0;
  }

  double Distance(int t, const Eigen::Vector2d& p) const {
    const double area = double_areas_[t];
    const Eigen::Vector3d sub = SubAreas(t, p);
    if ((area > 0 && sub.minCoeff() >= 0) || (area < 0 && sub.maxCoeff() <= 0)) return 0;
    const auto& [a, b, c] = corners_[t];
    return std::min({SegmentDistance(p, a, b), SegmentDistance(p, b, c), SegmentDistance(p, c, a)});
  }

  // The smallest distance from p to a triangle; degenerate triangles count
  // only when `with_degenerate`.
  double MinDistance(const Eigen::Vector2d& p, bool with_degenerate = false) const {
    double best = std::numeric_limits<double>::infinity();
    for (int t = 0; t < size(); ++t) {
      if (with_degenerate || !IsDegenerate(t)) best = std::min(best, Distance(t, p));
    }
    return best;
  }

  int LowestStrictContainer(const Eigen::Vector2d& p) const {
    for (int t = 0; t < size(); ++t) {
      if (StrictlyContains(t, p)) return t;
    }
    return INT_MAX;
  }

  Eigen::Vector2d Reconstruct(const PointLocation& location) const {
    Eigen::Vector2d point = Eigen::Vector2d::Zero();
    for (int k = 0; k < 3; ++k) {
      point += location.barycentric[k] * corners_[location.triangle][k];
    }
    return point;
  }

 private:
  std::vector<std::array<Eigen::Vector2d, 3>> corners_;
  std::vector<double> double_areas_;  // signed, positive when counter-clockwise
};

void ExpectValidBarycentric(const PointLocation& location) {
  EXPECT_GE(location.barycentric.minCoeff(), 0.0);
  EXPECT_NEAR(location.barycentric.sum(), 1.0, 1e-14);
}

// Round-off scales with the coordinates: 1e-12 for a unit-sized mesh.
double Slack(const Eigen::Vector2d& p, double distance = 0) {
  return 1e-12 * std::max({1.0, distance, p.cwiseAbs().maxCoeff()});
}

// A point inside the mesh: located in a triangle that holds it (the lowest
// index when several hold it strictly), at distance 0, reconstructed to 1e-12.
void ExpectInsideAgreement(const BruteForce& brute, const PointLocator& locator,
                           const Eigen::Vector2d& p) {
  const PointLocation location = locator.Locate(p);
  ASSERT_GE(location.triangle, 0);
  ASSERT_LT(location.triangle, brute.size());
  EXPECT_EQ(location.distance, 0.0);
  ExpectValidBarycentric(location);
  EXPECT_LE((brute.Reconstruct(location) - p).norm(), Slack(p)) << p.transpose();
  EXPECT_FALSE(brute.IsDegenerate(location.triangle));
  EXPECT_LE(brute.Distance(location.triangle, p), 0.1 * Slack(p)) << p.transpose();
  EXPECT_LE(location.triangle, brute.LowestStrictContainer(p)) << p.transpose();
}

// Any point: its distance is the brute-force one, the reported triangle is at
// that distance, no lower-index triangle is nearer, and the barycentric point
// is the closest point.
void ExpectNearestAgreement(const BruteForce& brute, const PointLocator& locator,
                            const Eigen::Vector2d& p, bool with_degenerate = false) {
  const PointLocation location = locator.Locate(p);
  ASSERT_GE(location.triangle, 0);
  ASSERT_LT(location.triangle, brute.size());
  ExpectValidBarycentric(location);
  if (!with_degenerate) {
    EXPECT_FALSE(brute.IsDegenerate(location.triangle));
  }
  const double slack = Slack(p, location.distance);
  double best = std::numeric_limits<double>::infinity();
  for (int t = 0; t < brute.size(); ++t) {
    if (!with_degenerate && brute.IsDegenerate(t)) continue;
    const double distance = brute.Distance(t, p);
    best = std::min(best, distance);
    if (t < location.triangle) {
      EXPECT_GE(distance, location.distance - slack) << "triangle " << t << " at " << p.transpose();
    }
  }
  EXPECT_NEAR(location.distance, best, slack) << p.transpose();
  EXPECT_NEAR(brute.Distance(location.triangle, p), best, slack) << p.transpose();
  EXPECT_NEAR((brute.Reconstruct(location) - p).norm(), location.distance, slack) << p.transpose();
}

// Renumbers the triangles randomly and flips the winding of about half.
void ShuffleTriangles(std::mt19937* random, Mesh* mesh) {
  std::vector<int> order(mesh->F.rows());
  for (int t = 0; t < static_cast<int>(order.size()); ++t) order[t] = t;
  std::shuffle(order.begin(), order.end(), *random);
  Eigen::MatrixXi shuffled(mesh->F.rows(), 3);
  for (int t = 0; t < shuffled.rows(); ++t) {
    shuffled.row(t) = mesh->F.row(order[t]);
    if ((*random)() % 2) std::swap(shuffled(t, 1), shuffled(t, 2));
  }
  mesh->F = shuffled;
}

// The unit square cut into cells by cells, interior vertices jittered by up to
// 0.3 of a cell, each cell split along a random diagonal; boundary vertices stay
// on the square, so the mesh covers it exactly.
Mesh JitteredGrid(int cells, unsigned seed) {
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> jitter(-0.3, 0.3);
  const int side = cells + 1;
  Mesh mesh;
  mesh.UV.resize(side * side, 2);
  for (int j = 0; j < side; ++j) {
    for (int i = 0; i < side; ++i) {
      const bool interior = i > 0 && i < cells && j > 0 && j < cells;
      const double x = (i + (interior ? jitter(random) : 0)) / cells;
      const double y = (j + (interior ? jitter(random) : 0)) / cells;
      mesh.UV.row(j * side + i) << x, y;
    }
  }
  mesh.F.resize(2 * cells * cells, 3);
  int t = 0;
  for (int j = 0; j < cells; ++j) {
    for (int i = 0; i < cells; ++i) {
      const int v00 = j * side + i, v10 = v00 + 1, v01 = v00 + side, v11 = v01 + 1;
      if (random() % 2) {
        mesh.F.row(t++) << v00, v10, v11;
        mesh.F.row(t++) << v00, v11, v01;
      } else {
        mesh.F.row(t++) << v00, v10, v01;
        mesh.F.row(t++) << v10, v11, v01;
      }
    }
  }
  ShuffleTriangles(&random, &mesh);
  return mesh;
}

// A star-shaped polygon around an off-center point, fanned from it: angular
// gaps spread over five decades and radii from 0.05 to 1 give triangles of
// very different sizes, many of them slivers.
Mesh Fan(int triangles, unsigned seed) {
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> log_gap(std::log(1e-5), 0.0);
  std::uniform_real_distribution<double> radius(0.05, 1.0);
  std::vector<double> gaps(triangles);
  double total = 0;
  for (double& gap : gaps) total += gap = std::exp(log_gap(random));
  Mesh mesh;
  mesh.UV.resize(triangles + 1, 2);
  const Eigen::Vector2d center(0.3, -0.2);
  mesh.UV.row(0) = center.transpose();
  double angle = 0;
  for (int k = 0; k < triangles; ++k) {
    const double r = radius(random);
    mesh.UV.row(k + 1) << center.x() + r * std::cos(angle), center.y() + r * std::sin(angle);
    angle += gaps[k] * 2 * kPi / total;
  }
  mesh.F.resize(triangles, 3);
  for (int k = 0; k < triangles; ++k) mesh.F.row(k) << 0, k + 1, (k + 1) % triangles + 1;
  ShuffleTriangles(&random, &mesh);
  return mesh;
}

// A point uniformly inside triangle t.
Eigen::Vector2d RandomPointIn(const Mesh& mesh, int t, std::mt19937* random) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  double u = unit(*random), v = unit(*random);
  if (u + v > 1) {
    u = 1 - u;
    v = 1 - v;
  }
  return Corner(mesh, t, 0) + u * (Corner(mesh, t, 1) - Corner(mesh, t, 0)) +
         v * (Corner(mesh, t, 2) - Corner(mesh, t, 0));
}

// The triangles around each undirected edge.
std::map<std::pair<int, int>, std::vector<int>> EdgeTriangles(const Mesh& mesh) {
  std::map<std::pair<int, int>, std::vector<int>> edges;
  for (int t = 0; t < mesh.F.rows(); ++t) {
    for (int k = 0; k < 3; ++k) {
      const int a = mesh.F(t, k), b = mesh.F(t, (k + 1) % 3);
      edges[{std::min(a, b), std::max(a, b)}].push_back(t);
    }
  }
  return edges;
}

TEST(LocatePointsTest, EmptyMeshFindsNoTriangle) {
  const PointLocator empty(Eigen::MatrixXd(0, 2), Eigen::MatrixXi(0, 3));
  EXPECT_EQ(empty.Locate(Eigen::Vector2d(0.5, 0.5)).triangle, -1);

  Eigen::MatrixXd UV(3, 2);
  UV << 0, 0, 1, 0, 0, 1;
  Eigen::MatrixXi out_of_range(2, 3);
  out_of_range << 0, 1, 3, -1, 1, 2;
  const PointLocation location = PointLocator(UV, out_of_range).Locate(Eigen::Vector2d(0.2, 0.2));
  EXPECT_EQ(location.triangle, -1);
  EXPECT_EQ(location.distance, 0.0);
}

TEST(LocatePointsTest, InsidePointsAgreeWithBruteForceOnJitteredGrid) {
  for (const double offset : {0.0, 1000.0}) {
    Mesh mesh = JitteredGrid(30, 1);
    mesh.UV.array() += offset;
    const PointLocator locator(mesh.UV, mesh.F);
    const BruteForce brute(mesh);
    std::mt19937 random(2);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    for (int i = 0; i < 2500; ++i) {
      ExpectInsideAgreement(brute, locator,
                            Eigen::Vector2d(unit(random), unit(random)).array() + offset);
    }
  }
}

TEST(LocatePointsTest, InsidePointsAgreeWithBruteForceOnFan) {
  const Mesh mesh = Fan(400, 3);
  const PointLocator locator(mesh.UV, mesh.F);
  const BruteForce brute(mesh);
  std::mt19937 random(4);
  std::uniform_int_distribution<int> triangle(0, static_cast<int>(mesh.F.rows()) - 1);
  // Uniform over triangles, so that the tiny ones get as many points as the big.
  for (int i = 0; i < 2500; ++i) {
    ExpectInsideAgreement(brute, locator, RandomPointIn(mesh, triangle(random), &random));
  }
  // Uniform over the box, keeping the points inside the polygon.
  std::uniform_real_distribution<double> x(-0.7, 1.3), y(-1.2, 0.8);
  int inside = 0;
  for (int i = 0; i < 2500; ++i) {
    const Eigen::Vector2d p(x(random), y(random));
    if (brute.MinDistance(p) > 0) continue;
    ExpectInsideAgreement(brute, locator, p);
    ++inside;
  }
  EXPECT_GT(inside, 300);
}

TEST(LocatePointsTest, VerticesGetTheLowestIncidentTriangle) {
  for (const Mesh& mesh : {JitteredGrid(20, 5), Fan(300, 6)}) {
    std::vector<int> lowest(mesh.UV.rows(), INT_MAX);
    for (int t = 0; t < mesh.F.rows(); ++t) {
      for (int k = 0; k < 3; ++k) lowest[mesh.F(t, k)] = std::min(lowest[mesh.F(t, k)], t);
    }
    const PointLocator locator(mesh.UV, mesh.F);
    const BruteForce brute(mesh);
    for (int v = 0; v < mesh.UV.rows(); ++v) {
      const Eigen::Vector2d p = mesh.UV.row(v).transpose();
      const PointLocation location = locator.Locate(p);
      EXPECT_EQ(location.triangle, lowest[v]) << "vertex " << v;
      EXPECT_EQ(location.distance, 0.0);
      ExpectValidBarycentric(location);
      EXPECT_LE((brute.Reconstruct(location) - p).norm(), 1e-15);
    }
  }
}

TEST(LocatePointsTest, EdgePointsGetTheLowestIncidentTriangle) {
  for (const Mesh& mesh : {JitteredGrid(20, 7), Fan(300, 8)}) {
    const PointLocator locator(mesh.UV, mesh.F);
    const BruteForce brute(mesh);
    for (const auto& [edge, triangles] : EdgeTriangles(mesh)) {
      const Eigen::Vector2d a = mesh.UV.row(edge.first).transpose();
      const Eigen::Vector2d b = mesh.UV.row(edge.second).transpose();
      for (const double t : {0.001, 0.25, 0.5, 0.999}) {
        const Eigen::Vector2d p = a + t * (b - a);
        const PointLocation location = locator.Locate(p);
        EXPECT_EQ(location.triangle, *std::min_element(triangles.begin(), triangles.end()))
            << "edge " << edge.first << "-" << edge.second << " at " << t;
        EXPECT_EQ(location.distance, 0.0);
        ExpectValidBarycentric(location);
        EXPECT_LE((brute.Reconstruct(location) - p).norm(), 1e-12);
      }
    }
  }
}

TEST(LocatePointsTest, PointsAHairOutsideGetTheBoundaryTriangle) {
  for (const Mesh& mesh : {JitteredGrid(20, 9), Fan(300, 10)}) {
    const PointLocator locator(mesh.UV, mesh.F);
    const BruteForce brute(mesh);
    int boundary_edges = 0;
    for (const auto& [edge, triangles] : EdgeTriangles(mesh)) {
      if (triangles.size() != 1) continue;
      ++boundary_edges;
      const int owner = triangles[0];
      const Eigen::Vector2d a = mesh.UV.row(edge.first).transpose();
      const Eigen::Vector2d b = mesh.UV.row(edge.second).transpose();
      Eigen::Vector2d normal(b.y() - a.y(), a.x() - b.x());
      normal.normalize();
      // Make the normal point away from the owner's third corner.
      const Eigen::Vector2d centroid =
          (Corner(mesh, owner, 0) + Corner(mesh, owner, 1) + Corner(mesh, owner, 2)) / 3;
      if (normal.dot(centroid - a) > 0) normal = -normal;
      for (const double t : {0.25, 0.5, 0.75}) {
        const Eigen::Vector2d p = a + t * (b - a) + 1e-12 * normal;
        const PointLocation location = locator.Locate(p);
        EXPECT_EQ(location.triangle, owner);
        EXPECT_NEAR(location.distance, 1e-12, 1e-14);
        ExpectValidBarycentric(location);
        EXPECT_NEAR((brute.Reconstruct(location) - p).norm(), location.distance, 1e-15);
      }
    }
    EXPECT_GT(boundary_edges, 50);
  }
}

TEST(LocatePointsTest, FarPointsGetTheNearestTriangle) {
  for (const Mesh& mesh : {JitteredGrid(20, 11), Fan(300, 12)}) {
    const PointLocator locator(mesh.UV, mesh.F);
    const BruteForce brute(mesh);
    std::mt19937 random(13);
    std::uniform_real_distribution<double> nearby(-5.0, 6.0), distant(-1e6, 1e6);
    for (int i = 0; i < 1000; ++i) {
      const Eigen::Vector2d p(nearby(random), nearby(random));
      if (brute.MinDistance(p) == 0) continue;
      ExpectNearestAgreement(brute, locator, p);
      EXPECT_GT(locator.Locate(p).distance, 0.0);
    }
    for (int i = 0; i < 100; ++i) {
      ExpectNearestAgreement(brute, locator, Eigen::Vector2d(distant(random), distant(random)));
    }
    // Straight out from a side and a corner, where many triangles nearly tie.
    for (const Eigen::Vector2d& p : {Eigen::Vector2d(1e5, 0.37), Eigen::Vector2d(-0.6, 1e7),
                                     Eigen::Vector2d(-1e8, -1e8), Eigen::Vector2d(1e9, 1e9)}) {
      ExpectNearestAgreement(brute, locator, p);
    }
  }
}

TEST(LocatePointsTest, NearestTiesGoToTheLowerIndex) {
  // Mirror images across x = 0 with a gap between them: points on the mirror
  // line are exactly as far from both, whichever is listed first.
  Mesh mirrored;
  mirrored.UV.resize(6, 2);
  mirrored.UV << 0.1, 0, 1, 0, 0.1, 1, -0.1, 0, -1, 0, -0.1, 1;
  for (const bool right_first : {true, false}) {
    mirrored.F.resize(2, 3);
    mirrored.F << 0, 1, 2, 3, 5, 4;
    if (!right_first) mirrored.F.row(0).swap(mirrored.F.row(1));
    const PointLocator locator(mirrored.UV, mirrored.F);
    for (const double y : {-3.0, -0.5, 0.0, 0.25, 0.5, 1.0, 7.0}) {
      EXPECT_EQ(locator.Locate(Eigen::Vector2d(0, y)).triangle, 0) << y;
    }
  }
  // A fan around the origin spanning angles 0.3 to pi - 0.3, shuffled: below
  // the origin, every triangle is nearest at the shared center.
  std::mt19937 random(23);
  std::uniform_real_distribution<double> radius(0.5, 1.0);
  const int rim = 40;
  Mesh fan;
  fan.UV.resize(rim + 1, 2);
  fan.UV.row(0).setZero();
  for (int k = 0; k < rim; ++k) {
    const double angle = 0.3 + (kPi - 0.6) * k / (rim - 1), r = radius(random);
    fan.UV.row(k + 1) << r * std::cos(angle), r * std::sin(angle);
  }
  fan.F.resize(rim - 1, 3);
  for (int k = 0; k + 1 < rim; ++k) fan.F.row(k) << 0, k + 1, k + 2;
  ShuffleTriangles(&random, &fan);
  const PointLocator locator(fan.UV, fan.F);
  for (const Eigen::Vector2d& p : {Eigen::Vector2d(0, -1e-9), Eigen::Vector2d(0, -5),
                                   Eigen::Vector2d(0.2, -3), Eigen::Vector2d(-1e4, -1e5)}) {
    const PointLocation location = locator.Locate(p);
    EXPECT_EQ(location.triangle, 0) << p.transpose();
    EXPECT_EQ(location.distance, p.norm());
  }
}

TEST(LocatePointsTest, GapsBetweenTrianglesGetTheNearestTriangle) {
  // Every triangle of a grid shrunk towards its centroid on its own corners,
  // and a hole cut out: cracks everywhere, and an empty region of many cells.
  const Mesh grid = JitteredGrid(24, 14);
  Mesh mesh;
  std::vector<int> kept;
  for (int t = 0; t < grid.F.rows(); ++t) {
    const Eigen::Vector2d centroid =
        (Corner(grid, t, 0) + Corner(grid, t, 1) + Corner(grid, t, 2)) / 3;
    if ((centroid - Eigen::Vector2d(0.6, 0.4)).norm() > 0.2) kept.push_back(t);
  }
  mesh.UV.resize(3 * kept.size(), 2);
  mesh.F.resize(kept.size(), 3);
  for (int t = 0; t < static_cast<int>(kept.size()); ++t) {
    const Eigen::Vector2d centroid =
        (Corner(grid, kept[t], 0) + Corner(grid, kept[t], 1) + Corner(grid, kept[t], 2)) / 3;
    for (int k = 0; k < 3; ++k) {
      mesh.UV.row(3 * t + k) =
          (centroid + 0.97 * (Corner(grid, kept[t], k) - centroid)).transpose();
      mesh.F(t, k) = 3 * t + k;
    }
  }
  const PointLocator locator(mesh.UV, mesh.F);
  const BruteForce brute(mesh);
  std::mt19937 random(15);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int in_gaps = 0;
  for (int i = 0; i < 3000; ++i) {
    const Eigen::Vector2d p(unit(random), unit(random));
    if (brute.MinDistance(p) == 0) {
      ExpectInsideAgreement(brute, locator, p);
    } else {
      ExpectNearestAgreement(brute, locator, p);
      ++in_gaps;
    }
  }
  EXPECT_GT(in_gaps, 300);
}

TEST(LocatePointsTest, DegenerateTrianglesAreNeverReturned) {
  Mesh mesh = JitteredGrid(16, 16);
  const int side = 17;
  // Two far vertices for zero-area spikes out of the mesh: (0, 2) is collinear
  // with the left side, (3, 3) sits off the mesh.
  const int above = static_cast<int>(mesh.UV.rows());
  mesh.UV.conservativeResize(above + 2, 2);
  mesh.UV.row(above) << 0, 2;
  mesh.UV.row(above + 1) << 3, 3;
  const int left_bottom = 0, left_middle = 8 * side, left_top = 16 * side, center = 8 * side + 8;
  const std::vector<Eigen::Vector3i> degenerate = {{center, center, center},
                                                   {center, center, center + 1},
                                                   {left_bottom, left_middle, left_top},
                                                   {left_top, left_middle, left_bottom},
                                                   {left_middle, above, left_top},
                                                   {center, above + 1, above + 1},
                                                   {left_top, above + 1, above + 1}};
  // Interleave them at low indices so that they would win any tie.
  Eigen::MatrixXi F(mesh.F.rows() + static_cast<int>(degenerate.size()), 3);
  int row = 0, next_grid = 0;
  for (const Eigen::Vector3i& triangle : degenerate) {
    F.row(row++) = triangle.transpose();
    for (int k = 0; k < 3; ++k) F.row(row++) = mesh.F.row(next_grid++);
  }
  while (next_grid < mesh.F.rows()) F.row(row++) = mesh.F.row(next_grid++);
  mesh.F = F;
  for (const Eigen::Vector3i& triangle : degenerate) {
    ASSERT_EQ(Cross(mesh.UV.row(triangle[1]) - mesh.UV.row(triangle[0]),
                    mesh.UV.row(triangle[2]) - mesh.UV.row(triangle[0])),
              0.0);
  }

  const PointLocator locator(mesh.UV, mesh.F);
  const BruteForce brute(mesh);
  std::mt19937 random(17);
  std::uniform_real_distribution<double> unit(0.0, 1.0), around(-1.0, 4.0);
  for (int i = 0; i < 2000; ++i) {
    ExpectInsideAgreement(brute, locator, Eigen::Vector2d(unit(random), unit(random)));
  }
  for (int v = 0; v < side * side; ++v) {
    ExpectInsideAgreement(brute, locator, mesh.UV.row(v).transpose());
  }
  for (int i = 0; i < 1000; ++i) {
    const Eigen::Vector2d p(around(random), around(random));
    if (brute.MinDistance(p) > 0) ExpectNearestAgreement(brute, locator, p);
  }
  // Points on the spikes, outside the proper triangles.
  for (const double t : {0.1, 0.5, 1.0}) {
    ExpectNearestAgreement(brute, locator, Eigen::Vector2d(0, 1 + t));
    ExpectNearestAgreement(brute, locator, Eigen::Vector2d(1 + 2 * t, 1 + 2 * t));
  }
}

TEST(LocatePointsTest, OnlyDegenerateTrianglesReportTheNearestOne) {
  Mesh mesh;
  mesh.UV.resize(5, 2);
  mesh.UV << 0, 0, 1, 1, 2, 2, 3, 0, 3, 5;
  mesh.F.resize(3, 3);
  mesh.F << 0, 1, 2, 3, 3, 4, 4, 4, 4;
  const PointLocator locator(mesh.UV, mesh.F);
  const BruteForce brute(mesh);
  std::mt19937 random(18);
  std::uniform_real_distribution<double> around(-2.0, 6.0);
  for (int i = 0; i < 500; ++i) {
    ExpectNearestAgreement(brute, locator, Eigen::Vector2d(around(random), around(random)), true);
  }
  const PointLocation on_segment = locator.Locate(Eigen::Vector2d(1.5, 1.5));
  EXPECT_EQ(on_segment.triangle, 0);
  EXPECT_EQ(on_segment.distance, 0.0);
}

TEST(LocatePointsTest, HugeTriangleAmongTinyOnes) {
  // A 1e4-wide triangle beside a 1e-2-wide grid of 800 triangles: the tiny ones
  // share a cell or two, the huge one crosses about half the grid.
  Mesh mesh = JitteredGrid(20, 19);
  mesh.UV = (mesh.UV * 1e-2).eval();
  mesh.UV.col(0).array() -= 1e-2;
  const int first = static_cast<int>(mesh.UV.rows());
  mesh.UV.conservativeResize(first + 3, 2);
  mesh.UV.bottomRows(3) << 0, 0, 1e4, 0, 0, 1e4;
  mesh.F.conservativeResize(mesh.F.rows() + 1, 3);
  mesh.F.bottomRows(1) << first, first + 1, first + 2;
  const int huge = static_cast<int>(mesh.F.rows()) - 1;
  const PointLocator locator(mesh.UV, mesh.F);
  const BruteForce brute(mesh);
  std::mt19937 random(20);
  std::uniform_real_distribution<double> tiny(0.0, 1e-2), big(0.0, 1e4), around(-2e4, 3e4);
  for (int i = 0; i < 1000; ++i) {
    ExpectInsideAgreement(brute, locator, Eigen::Vector2d(tiny(random) - 1e-2, tiny(random)));
    const Eigen::Vector2d p(big(random), big(random));
    if (p.sum() < 1e4) {
      ExpectInsideAgreement(brute, locator, p);
      EXPECT_EQ(locator.Locate(p).triangle, huge);
    }
    ExpectNearestAgreement(brute, locator, Eigen::Vector2d(around(random), around(random)));
  }
}

TEST(LocatePointsTest, OverlappingGiantTrianglesStayWithinTheEntryBudget) {
  // 100k overlapping triangles, each covering about half the box: a grid of
  // one cell per triangle would need about 4.5e9 entries (18 GB, past int).
  const int count = 100000;
  std::mt19937 random(21);
  std::uniform_real_distribution<double> jitter(0.0, 0.05);
  Mesh mesh;
  mesh.UV.resize(3 * count, 2);
  mesh.F.resize(count, 3);
  for (int t = 0; t < count; ++t) {
    mesh.UV.row(3 * t) << jitter(random), jitter(random);
    mesh.UV.row(3 * t + 1) << 1 - jitter(random), jitter(random);
    mesh.UV.row(3 * t + 2) << jitter(random), 1 - jitter(random);
    mesh.F.row(t) << 3 * t, 3 * t + 1, 3 * t + 2;
  }
  const PointLocator locator(mesh.UV, mesh.F);
  const BruteForce brute(mesh);
  // Outside points scan most of the 100k triangles in each of the few cells:
  // only a handful.
  std::uniform_real_distribution<double> unit(0.0, 0.6), around(-0.5, 1.5);
  for (int i = 0; i < 20; ++i) {
    ExpectInsideAgreement(brute, locator, Eigen::Vector2d(unit(random), unit(random)));
  }
  for (int i = 0; i < 4; ++i) {
    ExpectNearestAgreement(brute, locator, Eigen::Vector2d(around(random), around(random)));
  }
}

TEST(LocatePointsTest, NonFinitePointsGetInfiniteDistance) {
  const Mesh mesh = JitteredGrid(4, 22);
  const PointLocator locator(mesh.UV, mesh.F);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double infinity = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector2d& p : {Eigen::Vector2d(nan, 0.5), Eigen::Vector2d(0.5, infinity),
                                   Eigen::Vector2d(-infinity, -infinity)}) {
    const PointLocation location = locator.Locate(p);
    EXPECT_GE(location.triangle, 0);
    EXPECT_LT(location.triangle, mesh.F.rows());
    EXPECT_EQ(location.distance, infinity);
    ExpectValidBarycentric(location);
  }
}

}  // namespace
}  // namespace rigcook::clone
