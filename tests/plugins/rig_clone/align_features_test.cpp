// Tests of AlignFeatures on jittered triangulated unit disks (boundary fixed on
// the circle): single and many features, consistent warps, long trips, targets
// that cannot be reached, the identity, every invalid input, and the speed on a
// 20k-vertex disk.
#include "geometry/align_features.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace rigcook::clone {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct Disk {
  Eigen::MatrixXd uv;       // V by 2
  Eigen::MatrixXi F;        // F by 3, counter-clockwise
  std::vector<bool> fixed;  // the outer ring
  double diameter = 2;      // of the domain
};

double TwiceSignedArea(const Eigen::MatrixXd& uv, const Eigen::MatrixXi& F, int triangle) {
  const Eigen::Vector2d a = uv.row(F(triangle, 0)), b = uv.row(F(triangle, 1)),
                        c = uv.row(F(triangle, 2));
  return (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
}

int CountFlipped(const Eigen::MatrixXi& F, const Eigen::MatrixXd& uv) {
  int flipped = 0;
  for (int triangle = 0; triangle < F.rows(); ++triangle) {
    flipped += TwiceSignedArea(uv, F, triangle) <= 0;
  }
  return flipped;
}

// The unit disk as `rings` concentric rings of 6 i vertices (ring i at radius
// i / rings) around a centre vertex, neighbouring rings zipped together by angle;
// interior vertices are then moved by up to `jitter` ring spacings. The outer
// ring stays on the circle and is fixed. 1 + 3 rings (rings + 1) vertices.
Disk MakeJitteredDisk(int rings, double jitter, unsigned seed) {
  std::vector<int> ring_start(rings + 2, 0);
  ring_start[1] = 1;
  for (int ring = 1; ring <= rings; ++ring) ring_start[ring + 1] = ring_start[ring] + 6 * ring;
  const int vertex_count = ring_start[rings + 1];
  Disk disk;
  disk.uv.setZero(vertex_count, 2);
  disk.fixed.assign(vertex_count, false);
  for (int ring = 1; ring <= rings; ++ring) {
    for (int j = 0; j < 6 * ring; ++j) {
      const double angle = 2 * kPi * j / (6 * ring), radius = double(ring) / rings;
      disk.uv.row(ring_start[ring] + j) << radius * std::cos(angle), radius * std::sin(angle);
      disk.fixed[ring_start[ring] + j] = ring == rings;
    }
  }
  std::vector<Eigen::Vector3i> triangles;
  for (int j = 0; j < 6; ++j) triangles.emplace_back(0, 1 + j, 1 + (j + 1) % 6);
  for (int ring = 1; ring < rings; ++ring) {
    const int inner_count = 6 * ring, outer_count = 6 * (ring + 1);
    const int inner = ring_start[ring], outer = ring_start[ring + 1];
    for (int a = 0, b = 0; a < inner_count || b < outer_count;) {
      const bool advance_inner =
          b == outer_count ||
          (a < inner_count && double(a + 1) / inner_count <= double(b + 1) / outer_count);
      if (advance_inner) {
        triangles.emplace_back(inner + a, outer + b % outer_count, inner + (a + 1) % inner_count);
        ++a;
      } else {
        triangles.emplace_back(inner + a % inner_count, outer + b, outer + (b + 1) % outer_count);
        ++b;
      }
    }
  }
  disk.F.resize(static_cast<Eigen::Index>(triangles.size()), 3);
  for (size_t t = 0; t < triangles.size(); ++t) {
    disk.F.row(static_cast<Eigen::Index>(t)) = triangles[t].transpose();
  }
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> unit(-1, 1);
  const double spacing = 1.0 / rings;
  for (int vertex = 0; vertex < vertex_count; ++vertex) {
    if (disk.fixed[vertex]) continue;
    disk.uv(vertex, 0) += jitter * spacing * unit(random);
    disk.uv(vertex, 1) += jitter * spacing * unit(random);
  }
  return disk;
}

// The same disk pushed out radially onto the square [-1, 1]^2, a convex domain
// with corners (rings must be a multiple of 4 for the corners to be vertices).
Disk MakeJitteredSquare(int rings, double jitter, unsigned seed) {
  Disk square = MakeJitteredDisk(rings, jitter, seed);
  for (int vertex = 0; vertex < square.uv.rows(); ++vertex) {
    const Eigen::Vector2d point = square.uv.row(vertex);
    const double chebyshev = std::max(std::abs(point.x()), std::abs(point.y()));
    if (chebyshev > 0) square.uv.row(vertex) *= point.norm() / chebyshev;
  }
  square.diameter = 2 * std::sqrt(2.0);
  return square;
}

int NearestFreeVertex(const Disk& disk, const Eigen::Vector2d& point) {
  int best = -1;
  double best_distance = 1e300;
  for (int vertex = 0; vertex < disk.uv.rows(); ++vertex) {
    const double distance = (Eigen::Vector2d(disk.uv.row(vertex)) - point).norm();
    if (!disk.fixed[vertex] && distance < best_distance) {
      best = vertex;
      best_distance = distance;
    }
  }
  return best;
}

// A free vertex sharing an edge with `vertex`.
int FreeNeighbour(const Disk& disk, int vertex) {
  for (int triangle = 0; triangle < disk.F.rows(); ++triangle) {
    for (int corner = 0; corner < 3; ++corner) {
      const int next = disk.F(triangle, (corner + 1) % 3);
      if (disk.F(triangle, corner) == vertex && !disk.fixed[next]) return next;
    }
  }
  return -1;
}

// Up to `count` free vertices inside radius `max_radius`, at least `spacing`
// apart, picked at random.
std::vector<int> SpreadFeatures(const Disk& disk, int count, double max_radius, double spacing,
                                unsigned seed) {
  std::mt19937 random(seed);
  std::uniform_int_distribution<int> pick(0, static_cast<int>(disk.uv.rows()) - 1);
  std::vector<int> features;
  for (int attempt = 0; attempt < 100000 && static_cast<int>(features.size()) < count; ++attempt) {
    const int vertex = pick(random);
    const Eigen::Vector2d position = disk.uv.row(vertex);
    if (disk.fixed[vertex] || position.norm() > max_radius) continue;
    bool far_enough = true;
    for (int other : features) {
      far_enough &= (Eigen::Vector2d(disk.uv.row(other)) - position).norm() >= spacing;
    }
    if (far_enough) features.push_back(vertex);
  }
  return features;
}

// Rotation of the inner region by 30 degrees plus a shear: smooth and injective.
Eigen::Vector2d RotateAndShear(const Eigen::Vector2d& point) {
  const double angle = kPi / 6;
  const Eigen::Vector2d rotated(std::cos(angle) * point.x() - std::sin(angle) * point.y(),
                                std::sin(angle) * point.x() + std::cos(angle) * point.y());
  return rotated + Eigen::Vector2d(0.2 * rotated.y(), 0);
}

Eigen::MatrixXd TargetsOf(const Disk& disk, const std::vector<int>& features,
                          Eigen::Vector2d (*warp)(const Eigen::Vector2d&)) {
  Eigen::MatrixXd targets(static_cast<Eigen::Index>(features.size()), 2);
  for (size_t k = 0; k < features.size(); ++k) {
    targets.row(static_cast<Eigen::Index>(k)) = warp(disk.uv.row(features[k])).transpose();
  }
  return targets;
}

double MeasuredResidual(const Disk& disk, const Eigen::MatrixXd& uv,
                        const std::vector<int>& features, const Eigen::MatrixXd& targets) {
  double residual = 0;
  for (size_t k = 0; k < features.size(); ++k) {
    residual = std::max(residual,
                        (uv.row(features[k]) - targets.row(static_cast<Eigen::Index>(k))).norm());
  }
  return residual / disk.diameter;
}

void ExpectFixedUnchanged(const Disk& before, const Eigen::MatrixXd& after) {
  for (int vertex = 0; vertex < before.uv.rows(); ++vertex) {
    if (!before.fixed[vertex]) continue;
    EXPECT_EQ(before.uv(vertex, 0), after(vertex, 0)) << "fixed vertex " << vertex;
    EXPECT_EQ(before.uv(vertex, 1), after(vertex, 1)) << "fixed vertex " << vertex;
  }
}

// Runs AlignFeatures and checks what holds for every input: success, no
// flipped triangle (counted here too), the fixed set untouched and the residual
// reported as measured. Returns the result.
AlignmentResult AlignAndCheck(const Disk& disk, const std::vector<int>& features,
                              const Eigen::MatrixXd& targets, Eigen::MatrixXd* uv,
                              const AlignmentOptions& options = {}) {
  *uv = disk.uv;
  StatusOr<AlignmentResult> result =
      AlignFeatures(disk.F, disk.fixed, features, targets, options, uv);
  EXPECT_TRUE(result.ok()) << result.status().message();
  if (!result.ok()) return {};
  EXPECT_EQ(result->foldovers, 0);
  EXPECT_EQ(CountFlipped(disk.F, *uv), 0);
  EXPECT_NEAR(result->max_residual, MeasuredResidual(disk, *uv, features, targets), 1e-15);
  ExpectFixedUnchanged(disk, *uv);
  return *result;
}

TEST(AlignFeaturesTest, TestDiskIsValid) {
  const Disk disk = MakeJitteredDisk(20, 0.3, 1);
  EXPECT_EQ(disk.uv.rows(), 1 + 3 * 20 * 21);
  EXPECT_EQ(CountFlipped(disk.F, disk.uv), 0);
}

TEST(AlignFeaturesTest, OneFeatureMovesAFifthOfTheDiameter) {
  const Disk disk = MakeJitteredDisk(30, 0.3, 2);
  const std::vector<int> features = {NearestFreeVertex(disk, {0.1, -0.05})};
  Eigen::MatrixXd targets(1, 2);
  targets.row(0) = disk.uv.row(features[0]) + Eigen::RowVector2d(0.6, 0.8) * 0.2 * disk.diameter;
  Eigen::MatrixXd uv;
  const AlignmentResult result = AlignAndCheck(disk, features, targets, &uv);
  EXPECT_LT(result.max_residual, 1e-7);
}

TEST(AlignFeaturesTest, ManyFeaturesFollowARotationAndShear) {
  const Disk disk = MakeJitteredDisk(30, 0.3, 3);
  const std::vector<int> features = SpreadFeatures(disk, 16, 0.6, 0.15, 4);
  ASSERT_EQ(features.size(), 16u);
  const Eigen::MatrixXd targets = TargetsOf(disk, features, RotateAndShear);
  Eigen::MatrixXd uv;
  const AlignmentResult result = AlignAndCheck(disk, features, targets, &uv);
  EXPECT_LT(result.max_residual, 1e-7);
}

TEST(AlignFeaturesTest, FortyFeaturesFollowARotationAndShear) {
  const Disk disk = MakeJitteredDisk(40, 0.3, 5);
  const std::vector<int> features = SpreadFeatures(disk, 40, 0.65, 0.08, 6);
  ASSERT_EQ(features.size(), 40u);
  const Eigen::MatrixXd targets = TargetsOf(disk, features, RotateAndShear);
  Eigen::MatrixXd uv;
  const AlignmentResult result = AlignAndCheck(disk, features, targets, &uv);
  EXPECT_LT(result.max_residual, 1e-7);
}

TEST(AlignFeaturesTest, FeaturesInASquareFollowARotationAndShear) {
  const Disk square = MakeJitteredSquare(32, 0.3, 26);
  ASSERT_EQ(CountFlipped(square.F, square.uv), 0);
  const std::vector<int> features = SpreadFeatures(square, 12, 0.7, 0.2, 27);
  ASSERT_EQ(features.size(), 12u);
  const Eigen::MatrixXd targets = TargetsOf(square, features, RotateAndShear);
  Eigen::MatrixXd uv;
  const AlignmentResult result = AlignAndCheck(square, features, targets, &uv);
  EXPECT_LT(result.max_residual, 1e-7);
}

TEST(AlignFeaturesTest, RandomSmallDisplacementsAreReached) {
  const Disk disk = MakeJitteredDisk(30, 0.3, 7);
  const std::vector<int> features = SpreadFeatures(disk, 12, 0.8, 0.2, 8);
  std::mt19937 random(9);
  std::uniform_real_distribution<double> offset(-0.04, 0.04);
  Eigen::MatrixXd targets(static_cast<Eigen::Index>(features.size()), 2);
  for (size_t k = 0; k < features.size(); ++k) {
    targets.row(static_cast<Eigen::Index>(k)) =
        disk.uv.row(features[k]) + Eigen::RowVector2d(offset(random), offset(random));
  }
  Eigen::MatrixXd uv;
  const AlignmentResult result = AlignAndCheck(disk, features, targets, &uv);
  EXPECT_LT(result.max_residual, 1e-7);
}

// One feature crosses most of the disk between neighbours that barely move.
TEST(AlignFeaturesTest, FeatureCrossesManyTrianglesBetweenStillNeighbours) {
  const Disk disk = MakeJitteredDisk(30, 0.3, 10);
  const std::vector<int> features = {
      NearestFreeVertex(disk, {-0.6, 0.05}), NearestFreeVertex(disk, {0.0, 0.3}),
      NearestFreeVertex(disk, {0.0, -0.3}),  NearestFreeVertex(disk, {-0.3, 0.4}),
      NearestFreeVertex(disk, {0.3, -0.4}),  NearestFreeVertex(disk, {0.5, 0.4})};
  Eigen::MatrixXd targets(6, 2);
  targets.row(0) << 0.6, -0.05;
  for (int k = 1; k < 6; ++k) {
    targets.row(k) = disk.uv.row(features[k]) + Eigen::RowVector2d(0.01 * k, -0.01);
  }
  Eigen::MatrixXd uv;
  const AlignmentResult result = AlignAndCheck(disk, features, targets, &uv);
  EXPECT_LT(result.max_residual, 1e-7);
}

// A still feature sits right on the straight way (the target is the mover's
// mirror image through it): the mover has to go round it.
TEST(AlignFeaturesTest, FeatureGoesRoundAStillFeatureInItsWay) {
  const Disk disk = MakeJitteredDisk(30, 0.3, 25);
  const int still = NearestFreeVertex(disk, {0.0, 0.0});
  const int mover = NearestFreeVertex(disk, {-0.6, disk.uv(still, 1)});
  const std::vector<int> features = {mover, still};
  Eigen::MatrixXd targets(2, 2);
  targets.row(0) = 2 * disk.uv.row(still) - disk.uv.row(mover);
  targets.row(1) = disk.uv.row(still);
  Eigen::MatrixXd uv;
  const AlignmentResult result = AlignAndCheck(disk, features, targets, &uv);
  EXPECT_LT(result.max_residual, 1e-7);
}

TEST(AlignFeaturesTest, MeshNeighboursMoveTogether) {
  const Disk disk = MakeJitteredDisk(30, 0.3, 11);
  const int first = NearestFreeVertex(disk, {-0.2, 0.0});
  const int second = FreeNeighbour(disk, first);
  const std::vector<int> features = {first, second};
  Eigen::MatrixXd targets(2, 2);
  for (int k = 0; k < 2; ++k) {
    targets.row(k) = disk.uv.row(features[k]) + Eigen::RowVector2d(0.5, 0.2);
  }
  Eigen::MatrixXd uv;
  const AlignmentResult result = AlignAndCheck(disk, features, targets, &uv);
  EXPECT_LT(result.max_residual, 1e-7);
}

TEST(AlignFeaturesTest, MeshNeighboursMoveApart) {
  const Disk disk = MakeJitteredDisk(30, 0.3, 12);
  const int first = NearestFreeVertex(disk, {0.1, 0.1});
  const int second = FreeNeighbour(disk, first);
  const std::vector<int> features = {first, second};
  const Eigen::RowVector2d apart = (disk.uv.row(second) - disk.uv.row(first)).normalized();
  Eigen::MatrixXd targets(2, 2);
  targets.row(0) = disk.uv.row(first) - 0.2 * apart;
  targets.row(1) = disk.uv.row(second) + 0.2 * apart;
  Eigen::MatrixXd uv;
  const AlignmentResult result = AlignAndCheck(disk, features, targets, &uv);
  EXPECT_LT(result.max_residual, 1e-7);
}

TEST(AlignFeaturesTest, FeatureNearTheBoundaryMovesAlongIt) {
  const Disk disk = MakeJitteredDisk(30, 0.3, 13);
  const std::vector<int> features = {NearestFreeVertex(disk, {0.9, 0.0})};
  Eigen::MatrixXd targets(1, 2);
  targets.row(0) << 0.9 * std::cos(0.6), 0.9 * std::sin(0.6);
  Eigen::MatrixXd uv;
  const AlignmentResult result = AlignAndCheck(disk, features, targets, &uv);
  EXPECT_LT(result.max_residual, 1e-7);
}

TEST(AlignFeaturesTest, TargetOutsideTheDomainIsReportedHonestly) {
  const Disk disk = MakeJitteredDisk(30, 0.3, 14);
  const std::vector<int> features = {NearestFreeVertex(disk, {0.5, 0.0}),
                                     NearestFreeVertex(disk, {-0.3, 0.3})};
  Eigen::MatrixXd targets(2, 2);
  targets.row(0) << 1.3, 0.1;
  targets.row(1) = disk.uv.row(features[1]) + Eigen::RowVector2d(0.1, -0.1);
  Eigen::MatrixXd uv;
  const auto start = std::chrono::steady_clock::now();
  const AlignmentResult result = AlignAndCheck(disk, features, targets, &uv);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_GT(result.max_residual, AlignmentOptions().tolerance);
  EXPECT_LT(result.iterations, AlignmentOptions().max_iterations);  // gave up, did not spin
  EXPECT_LT(seconds, 2.0);
  // The reachable feature still arrives; the other ends near the circle.
  EXPECT_EQ(uv(features[1], 0), targets(1, 0));
  EXPECT_EQ(uv(features[1], 1), targets(1, 1));
  EXPECT_GT(Eigen::Vector2d(uv.row(features[0])).norm(), 0.9);
}

TEST(AlignFeaturesTest, SwappingFeaturesIsReportedHonestly) {
  const Disk disk = MakeJitteredDisk(30, 0.3, 15);
  const std::vector<int> features = {NearestFreeVertex(disk, {-0.2, 0.0}),
                                     NearestFreeVertex(disk, {0.2, 0.0})};
  Eigen::MatrixXd targets(2, 2);
  targets.row(0) = disk.uv.row(features[1]);
  targets.row(1) = disk.uv.row(features[0]);
  Eigen::MatrixXd uv;
  const AlignmentResult result = AlignAndCheck(disk, features, targets, &uv);
  EXPECT_GT(result.max_residual, AlignmentOptions().tolerance);
  EXPECT_LT(result.iterations, AlignmentOptions().max_iterations);
}

TEST(AlignFeaturesTest, IterationLimitIsRespected) {
  const Disk disk = MakeJitteredDisk(20, 0.3, 16);
  const std::vector<int> features = {NearestFreeVertex(disk, {0.0, 0.0})};
  Eigen::MatrixXd targets(1, 2);
  targets.row(0) << 0.7, 0.0;
  AlignmentOptions options;
  options.max_iterations = 1;
  Eigen::MatrixXd uv;
  const AlignmentResult result = AlignAndCheck(disk, features, targets, &uv, options);
  EXPECT_EQ(result.iterations, 1);
  EXPECT_GT(result.max_residual, options.tolerance);
}

TEST(AlignFeaturesTest, TargetsAtTheFeaturesChangeNothing) {
  const Disk disk = MakeJitteredDisk(20, 0.3, 17);
  const std::vector<int> features = SpreadFeatures(disk, 10, 0.8, 0.1, 18);
  const Eigen::MatrixXd targets =
      TargetsOf(disk, features, [](const Eigen::Vector2d& point) { return point; });
  Eigen::MatrixXd uv;
  const AlignmentResult result = AlignAndCheck(disk, features, targets, &uv);
  EXPECT_EQ(result.max_residual, 0);
  EXPECT_EQ(result.iterations, 0);
  EXPECT_TRUE(uv == disk.uv);
}

TEST(AlignFeaturesTest, NoFeaturesChangeNothing) {
  const Disk disk = MakeJitteredDisk(10, 0.3, 19);
  Eigen::MatrixXd uv;
  const AlignmentResult result = AlignAndCheck(disk, {}, Eigen::MatrixXd(0, 2), &uv);
  EXPECT_EQ(result.max_residual, 0);
  EXPECT_TRUE(uv == disk.uv);
}

TEST(AlignFeaturesTest, SameInputGivesTheSameOutput) {
  const Disk disk = MakeJitteredDisk(20, 0.3, 20);
  const std::vector<int> features = SpreadFeatures(disk, 8, 0.6, 0.2, 21);
  const Eigen::MatrixXd targets = TargetsOf(disk, features, RotateAndShear);
  Eigen::MatrixXd first, second;
  AlignAndCheck(disk, features, targets, &first);
  AlignAndCheck(disk, features, targets, &second);
  EXPECT_TRUE(first == second);
}

// Expects AlignFeatures to refuse the input with kInvalidArgument, a message
// containing `words`, and UV untouched.
void ExpectRefused(const Eigen::MatrixXi& F, const std::vector<bool>& fixed,
                   const std::vector<int>& features, const Eigen::MatrixXd& targets,
                   const Eigen::MatrixXd& uv, const std::string& words,
                   const AlignmentOptions& options = {}) {
  Eigen::MatrixXd copy = uv;
  StatusOr<AlignmentResult> result = AlignFeatures(F, fixed, features, targets, options, &copy);
  ASSERT_FALSE(result.ok());
  EXPECT_EQ(result.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(result.status().message().find(words), std::string::npos) << result.status().message();
  EXPECT_TRUE(copy == uv);
}

TEST(AlignFeaturesTest, RefusesBadInput) {
  const Disk disk = MakeJitteredDisk(10, 0.3, 22);
  const int free_vertex = NearestFreeVertex(disk, {0.1, 0.1});
  const int fixed_vertex = static_cast<int>(disk.uv.rows()) - 1;
  ASSERT_TRUE(disk.fixed[fixed_vertex]);
  const Eigen::MatrixXd one_target = Eigen::MatrixXd::Zero(1, 2);
  const Eigen::MatrixXd two_targets = Eigen::MatrixXd::Zero(2, 2);

  ExpectRefused(disk.F, disk.fixed, {fixed_vertex}, one_target, disk.uv, "is fixed");
  ExpectRefused(disk.F, disk.fixed, {free_vertex, free_vertex}, two_targets, disk.uv,
                "repeats feature 0");
  ExpectRefused(disk.F, disk.fixed, {free_vertex}, two_targets, disk.uv, "one row per feature");
  ExpectRefused(disk.F, disk.fixed, {free_vertex}, Eigen::MatrixXd::Zero(1, 3), disk.uv,
                "one row per feature");
  ExpectRefused(disk.F, disk.fixed, {-1}, one_target, disk.uv, "is not a vertex");
  ExpectRefused(disk.F, disk.fixed, {static_cast<int>(disk.uv.rows())}, one_target, disk.uv,
                "is not a vertex");
  ExpectRefused(disk.F, std::vector<bool>(3, false), {free_vertex}, one_target, disk.uv,
                "one flag per UV row");
  ExpectRefused(disk.F, disk.fixed, {free_vertex}, one_target,
                Eigen::MatrixXd::Zero(disk.uv.rows(), 3), "V by 2");
  ExpectRefused(Eigen::MatrixXi::Zero(1, 4), disk.fixed, {free_vertex}, one_target, disk.uv,
                "F by 3");
  Eigen::MatrixXi out_of_range = disk.F;
  out_of_range(3, 1) = static_cast<int>(disk.uv.rows());
  ExpectRefused(out_of_range, disk.fixed, {free_vertex}, one_target, disk.uv,
                "triangle 3 refers to vertex");
  Eigen::MatrixXd nan_target = one_target;
  nan_target(0, 1) = std::nan("");
  ExpectRefused(disk.F, disk.fixed, {free_vertex}, nan_target, disk.uv, "NaN");
  AlignmentOptions negative;
  negative.tolerance = -1;
  ExpectRefused(disk.F, disk.fixed, {free_vertex}, one_target, disk.uv, "tolerance", negative);
  AlignmentOptions no_iterations;
  no_iterations.max_iterations = -1;
  ExpectRefused(disk.F, disk.fixed, {free_vertex}, one_target, disk.uv, "max_iterations",
                no_iterations);

  Eigen::MatrixXd folded = disk.uv;
  folded.row(free_vertex) = disk.uv.row(fixed_vertex) * 1.5;  // outside: flips its triangles
  ExpectRefused(disk.F, disk.fixed, {free_vertex}, one_target, folded, "flipped or degenerate");

  Eigen::MatrixXd null_target = one_target;
  StatusOr<AlignmentResult> null_uv =
      AlignFeatures(disk.F, disk.fixed, {free_vertex}, null_target, {}, nullptr);
  ASSERT_FALSE(null_uv.ok());
  EXPECT_NE(null_uv.status().message().find("UV is null"), std::string::npos);
}

// 20k vertices, 20 features following a consistent warp. The time is printed
// and, in optimized builds, bounded.
TEST(AlignFeaturesTest, TwentyThousandVerticesTwentyFeaturesIsFast) {
  const Disk disk = MakeJitteredDisk(81, 0.3, 23);
  ASSERT_GT(disk.uv.rows(), 19900);
  const std::vector<int> features = SpreadFeatures(disk, 20, 0.6, 0.12, 24);
  ASSERT_EQ(features.size(), 20u);
  const Eigen::MatrixXd targets = TargetsOf(disk, features, RotateAndShear);
  Eigen::MatrixXd uv = disk.uv;
  const auto start = std::chrono::steady_clock::now();
  StatusOr<AlignmentResult> result =
      AlignFeatures(disk.F, disk.fixed, features, targets, AlignmentOptions(), &uv);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_TRUE(result.ok()) << result.status().message();
  EXPECT_EQ(CountFlipped(disk.F, uv), 0);
  ExpectFixedUnchanged(disk, uv);
  std::printf("[ timing   ] %lld vertices, %zu features: %.3f s, %d iterations\n",
              static_cast<long long>(disk.uv.rows()), features.size(), seconds, result->iterations);
  EXPECT_LT(result->max_residual, 1e-7);
#ifdef NDEBUG
  EXPECT_LT(seconds, 1.0);
#endif
}

}  // namespace
}  // namespace rigcook::clone
