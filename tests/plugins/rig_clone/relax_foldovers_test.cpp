#include "geometry/relax_foldovers.h"

#include <gtest/gtest.h>

#include <random>

#include "geometry/conformal_map.h"
#include "test_patches.h"

namespace rigcook::clone {
namespace {

using testing::LiftToHemisphere;
using testing::MakeDisk;
using testing::Patch;

std::vector<bool> BoundaryFlags(const Patch& patch) {
  std::vector<bool> fixed(patch.V.rows(), false);
  for (Eigen::Index slot = 0; slot < patch.boundary.size(); ++slot)
    fixed[patch.boundary[slot]] = true;
  return fixed;
}

int NearestVertex(const Eigen::MatrixXd& UV, const Eigen::RowVector2d& point) {
  Eigen::Index nearest = 0;
  (UV.rowwise() - point).rowwise().squaredNorm().minCoeff(&nearest);
  return static_cast<int>(nearest);
}

// Some vertex sharing a triangle with vertex.
int ANeighbour(const Eigen::MatrixXi& F, int vertex) {
  for (Eigen::Index t = 0; t < F.rows(); ++t) {
    for (int corner = 0; corner < 3; ++corner) {
      if (F(t, corner) == vertex) return F(t, (corner + 1) % 3);
    }
  }
  return -1;
}

// A valid embedding (the disk itself) with two interior vertices dragged across
// a neighbour, well past it. Returns the dragged vertices' old and new positions.
struct SeededFlips {
  Patch patch;
  Eigen::MatrixXd UV;
  std::vector<Eigen::RowVector2d> disturbed_points;
};

SeededFlips MakeSeededFlips() {
  SeededFlips seeded{MakeDisk(20, 0.2), {}, {}};
  seeded.UV = seeded.patch.V.leftCols(2);
  for (const Eigen::RowVector2d& target :
       {Eigen::RowVector2d(0.4, 0.1), Eigen::RowVector2d(-0.3, -0.35)}) {
    const int vertex = NearestVertex(seeded.UV, target);
    const int neighbour = ANeighbour(seeded.patch.F, vertex);
    const Eigen::RowVector2d from = seeded.UV.row(vertex);
    const Eigen::RowVector2d to = from + 2.2 * (seeded.UV.row(neighbour) - from);
    seeded.UV.row(vertex) = to;
    seeded.disturbed_points.push_back(from);
    seeded.disturbed_points.push_back(to);
  }
  return seeded;
}

// Vertices farther than distance from every disturbed point must not move.
void ExpectFarVerticesUnmoved(const SeededFlips& seeded, const Eigen::MatrixXd& UV,
                              double distance) {
  int checked = 0;
  for (Eigen::Index v = 0; v < UV.rows(); ++v) {
    bool far = true;
    for (const Eigen::RowVector2d& point : seeded.disturbed_points) {
      far = far && (seeded.UV.row(v) - point).norm() > distance;
    }
    if (!far) continue;
    ++checked;
    EXPECT_EQ(UV.row(v), seeded.UV.row(v)) << "vertex " << v;
  }
  EXPECT_GT(checked, UV.rows() / 2);
}

void ExpectBoundaryUnmoved(const Patch& patch, const Eigen::MatrixXd& before,
                           const Eigen::MatrixXd& after) {
  for (Eigen::Index slot = 0; slot < patch.boundary.size(); ++slot) {
    EXPECT_EQ(after.row(patch.boundary[slot]), before.row(patch.boundary[slot])) << slot;
  }
}

TEST(RelaxFoldovers, SpringsRemoveSeededFoldoversLocally) {
  const SeededFlips seeded = MakeSeededFlips();
  ASSERT_GT(CountFoldovers(seeded.UV, seeded.patch.F), 0);
  Eigen::MatrixXd UV = seeded.UV;
  const RelaxationResult result =
      RelaxFoldovers(seeded.patch.V, seeded.patch.F, BoundaryFlags(seeded.patch), {}, &UV);
  EXPECT_EQ(result.initial_foldovers, CountFoldovers(seeded.UV, seeded.patch.F));
  EXPECT_EQ(result.remaining_foldovers, 0);
  EXPECT_EQ(CountFoldovers(UV, seeded.patch.F), 0);
  EXPECT_FALSE(result.used_fallback);
  EXPECT_GE(result.sweeps, 1);
  EXPECT_GT(result.relaxed_vertices, 0);
  ExpectBoundaryUnmoved(seeded.patch, seeded.UV, UV);
  ExpectFarVerticesUnmoved(seeded, UV, 0.4);
}

TEST(RelaxFoldovers, OtherSpringExponentsWorkToo) {
  const SeededFlips seeded = MakeSeededFlips();
  for (const double exponent : {1.0, 3.0}) {
    Eigen::MatrixXd UV = seeded.UV;
    RelaxationOptions options;
    options.spring_exponent = exponent;
    const RelaxationResult result =
        RelaxFoldovers(seeded.patch.V, seeded.patch.F, BoundaryFlags(seeded.patch), options, &UV);
    EXPECT_FALSE(result.used_fallback) << exponent;
    EXPECT_EQ(result.remaining_foldovers, 0) << exponent;
    EXPECT_EQ(CountFoldovers(UV, seeded.patch.F), 0) << exponent;
    ExpectBoundaryUnmoved(seeded.patch, seeded.UV, UV);
  }
}

TEST(RelaxFoldovers, LeavesAValidEmbeddingAlone) {
  const Patch disk = MakeDisk(8, 0.2);
  Eigen::MatrixXd UV = disk.V.leftCols(2);
  const RelaxationResult result = RelaxFoldovers(disk.V, disk.F, BoundaryFlags(disk), {}, &UV);
  EXPECT_EQ(result.initial_foldovers, 0);
  EXPECT_EQ(result.remaining_foldovers, 0);
  EXPECT_EQ(result.sweeps, 0);
  EXPECT_EQ(result.relaxed_vertices, 0);
  EXPECT_FALSE(result.used_fallback);
  EXPECT_EQ(UV, disk.V.leftCols(2));
}

TEST(RelaxFoldovers, FallbackReembedsOnlyAroundTheFoldoversWhenThatSuffices) {
  const SeededFlips seeded = MakeSeededFlips();
  Eigen::MatrixXd UV = seeded.UV;
  RelaxationOptions options;
  options.max_sweeps = 0;  // no springs at all: straight to the fallback
  const RelaxationResult result =
      RelaxFoldovers(seeded.patch.V, seeded.patch.F, BoundaryFlags(seeded.patch), options, &UV);
  EXPECT_TRUE(result.used_fallback);
  EXPECT_EQ(result.sweeps, 0);
  EXPECT_EQ(result.remaining_foldovers, 0);
  EXPECT_EQ(CountFoldovers(UV, seeded.patch.F), 0);
  ExpectBoundaryUnmoved(seeded.patch, seeded.UV, UV);
  ExpectFarVerticesUnmoved(seeded, UV, 0.4);
}

TEST(RelaxFoldovers, FallbackUntanglesAHopelessInterior) {
  const Patch disk = MakeDisk(12, 0.2);
  const Eigen::MatrixXd hemisphere = LiftToHemisphere(disk.V);
  const std::vector<bool> fixed = BoundaryFlags(disk);
  // Every interior vertex thrown to a random point of the disk.
  Eigen::MatrixXd tangled = disk.V.leftCols(2);
  std::mt19937 random(11);
  std::uniform_real_distribution<double> coordinate(-0.65, 0.65);
  for (Eigen::Index v = 0; v < tangled.rows(); ++v) {
    if (!fixed[v]) tangled.row(v) << coordinate(random), coordinate(random);
  }
  ASSERT_GT(CountFoldovers(tangled, disk.F), disk.F.rows() / 4);
  Eigen::MatrixXd UV = tangled;
  RelaxationOptions options;
  options.effect_radius = 0.01;
  options.max_sweeps = 3;
  const RelaxationResult result = RelaxFoldovers(hemisphere, disk.F, fixed, options, &UV);
  EXPECT_TRUE(result.used_fallback);
  EXPECT_EQ(result.sweeps, 3);
  EXPECT_EQ(result.remaining_foldovers, 0);
  EXPECT_EQ(CountFoldovers(UV, disk.F), 0);
  ExpectBoundaryUnmoved(disk, tangled, UV);
}

TEST(RelaxFoldovers, ReportsAFlippedTriangleOfFixedVerticesAsRemaining) {
  Eigen::MatrixXd V(3, 3);
  V << 0, 0, 0, 1, 0, 0, 0, 1, 0;
  Eigen::MatrixXi F(1, 3);
  F << 0, 2, 1;  // clockwise in the plane
  Eigen::MatrixXd UV = V.leftCols(2);
  const RelaxationResult result = RelaxFoldovers(V, F, {true, true, true}, {}, &UV);
  EXPECT_EQ(result.initial_foldovers, 1);
  EXPECT_EQ(result.remaining_foldovers, 1);
  EXPECT_EQ(result.relaxed_vertices, 0);
  EXPECT_EQ(UV, V.leftCols(2));
}

}  // namespace
}  // namespace rigcook::clone
