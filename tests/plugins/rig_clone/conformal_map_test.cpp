#include "geometry/conformal_map.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "test_patches.h"

namespace rigcook::clone {
namespace {

using testing::kPi;
using testing::LiftToHemisphere;
using testing::LiftToWaves;
using testing::MakeDisk;
using testing::Patch;

Eigen::MatrixXd BoundaryRows(const Eigen::MatrixXd& positions, const Eigen::VectorXi& boundary) {
  Eigen::MatrixXd rows(boundary.size(), 2);
  for (Eigen::Index slot = 0; slot < boundary.size(); ++slot) {
    rows.row(slot) = positions.row(boundary[slot]).head<2>();
  }
  return rows;
}

double CornerAngle(const Eigen::VectorXd& at, const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  const Eigen::VectorXd u = a - at, w = b - at;
  return std::acos(std::clamp(u.dot(w) / (u.norm() * w.norm()), -1.0, 1.0));
}

// Largest |angle in UV - angle in 3-D| over every triangle corner, radians.
double MaxAngleDistortion(const Eigen::MatrixXd& V, const Eigen::MatrixXd& UV,
                          const Eigen::MatrixXi& F) {
  double worst = 0;
  for (Eigen::Index t = 0; t < F.rows(); ++t) {
    for (int corner = 0; corner < 3; ++corner) {
      const int at = F(t, corner), a = F(t, (corner + 1) % 3), b = F(t, (corner + 2) % 3);
      const double surface =
          CornerAngle(V.row(at).transpose(), V.row(a).transpose(), V.row(b).transpose());
      const double plane =
          CornerAngle(UV.row(at).transpose(), UV.row(a).transpose(), UV.row(b).transpose());
      worst = std::max(worst, std::abs(surface - plane));
    }
  }
  return worst;
}

std::unique_ptr<ConformalMapSolver> CreateOrDie(const Eigen::MatrixXd& V, const Patch& patch,
                                                const ConformalMapOptions& options = {}) {
  StatusOr<std::unique_ptr<ConformalMapSolver>> solver =
      ConformalMapSolver::Create(V, patch.F, patch.boundary, options);
  EXPECT_TRUE(solver.ok()) << solver.status().message();
  return solver.ok() ? std::move(solver).value() : nullptr;
}

TEST(MakeDisk, IsAValidCounterClockwiseTriangulation) {
  const Patch disk = MakeDisk(8, 0.3);
  EXPECT_EQ(CountFoldovers(disk.V.leftCols(2), disk.F), 0);
  EXPECT_NEAR(SignedDoubleAreas(disk.V.leftCols(2), disk.F).sum() / 2, kPi, 0.1);
}

TEST(ConformalMapSolver, ReproducesAPlanarDiskFromItsOwnBoundary) {
  const Patch disk = MakeDisk(8, 0.3);
  const std::unique_ptr<ConformalMapSolver> solver = CreateOrDie(disk.V, disk);
  ASSERT_NE(solver, nullptr);
  Eigen::MatrixXd UV;
  ASSERT_TRUE(solver->Solve(BoundaryRows(disk.V, disk.boundary), &UV).ok());
  ASSERT_EQ(UV.rows(), disk.V.rows());
  EXPECT_EQ(CountFoldovers(UV, disk.F), 0);
  EXPECT_LT((UV - disk.V.leftCols(2)).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_LT(MaxAngleDistortion(disk.V, UV, disk.F), 1e-6);
}

TEST(ConformalMapSolver, MapsAHemisphereOntoTheCircleWithoutFoldovers) {
  const Patch disk = MakeDisk(12, 0.25);
  const Eigen::MatrixXd hemisphere = LiftToHemisphere(disk.V);
  const std::unique_ptr<ConformalMapSolver> solver = CreateOrDie(hemisphere, disk);
  ASSERT_NE(solver, nullptr);
  Eigen::MatrixXd UV;
  ASSERT_TRUE(solver->Solve(PlaceBoundaryOnCircle(hemisphere, disk.boundary, {}, {}), &UV).ok());
  EXPECT_EQ(CountFoldovers(UV, disk.F), 0);
  EXPECT_LE(UV.rowwise().norm().maxCoeff(), 1 + 1e-12);
}

TEST(ConformalMapSolver, MapsAWavyHeightFieldWithoutFoldovers) {
  const Patch disk = MakeDisk(16, 0.25);
  const Eigen::MatrixXd waves = LiftToWaves(disk.V, 0.4);
  const std::unique_ptr<ConformalMapSolver> solver = CreateOrDie(waves, disk);
  ASSERT_NE(solver, nullptr);
  const int quarter = static_cast<int>(disk.boundary.size()) / 4;
  Eigen::MatrixXd UV;
  ASSERT_TRUE(solver
                  ->Solve(PlaceBoundaryOnCircle(waves, disk.boundary, {0, quarter, 3 * quarter},
                                                {0.0, 1.2, 4.0}),
                          &UV)
                  .ok());
  EXPECT_EQ(CountFoldovers(UV, disk.F), 0);
}

TEST(ConformalMapSolver, ReusesItsFactorizationForAnyBoundary) {
  const Patch disk = MakeDisk(8, 0.3);
  const std::unique_ptr<ConformalMapSolver> solver = CreateOrDie(disk.V, disk);
  ASSERT_NE(solver, nullptr);
  // The cotangent map of a planar mesh reproduces any affine image of it.
  Eigen::Matrix2d linear;
  linear << 2.0, 0.5, -0.3, 1.5;
  const Eigen::RowVector2d shift(0.7, -1.1);
  const Eigen::MatrixXd planar = disk.V.leftCols(2);
  const Eigen::MatrixXd affine = (planar * linear.transpose()).rowwise() + shift;
  Eigen::MatrixXd identity_uv, affine_uv;
  ASSERT_TRUE(solver->Solve(BoundaryRows(planar, disk.boundary), &identity_uv).ok());
  ASSERT_TRUE(solver->Solve(BoundaryRows(affine, disk.boundary), &affine_uv).ok());
  EXPECT_LT((identity_uv - planar).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_LT((affine_uv - affine).cwiseAbs().maxCoeff(), 1e-10);
}

TEST(ConformalMapSolver, IsLinearInTheBoundary) {
  const Patch disk = MakeDisk(10, 0.25);
  const Eigen::MatrixXd hemisphere = LiftToHemisphere(disk.V);
  const std::unique_ptr<ConformalMapSolver> solver = CreateOrDie(hemisphere, disk);
  ASSERT_NE(solver, nullptr);
  const Eigen::MatrixXd circle = PlaceBoundaryOnCircle(hemisphere, disk.boundary, {}, {});
  Eigen::MatrixXd ellipse = circle;
  ellipse.col(0) *= 3.0;
  ellipse.col(1) = ellipse.col(1) * 0.5 + ellipse.col(0) * 0.2;
  const double a = 0.3;
  Eigen::MatrixXd circle_uv, ellipse_uv, mixed_uv;
  ASSERT_TRUE(solver->Solve(circle, &circle_uv).ok());
  ASSERT_TRUE(solver->Solve(ellipse, &ellipse_uv).ok());
  ASSERT_TRUE(solver->Solve(a * circle + (1 - a) * ellipse, &mixed_uv).ok());
  EXPECT_GT((circle_uv - ellipse_uv).cwiseAbs().maxCoeff(), 0.1);  // really two answers
  EXPECT_LT((mixed_uv - (a * circle_uv + (1 - a) * ellipse_uv)).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(ConformalMapSolver, AuthalicWeightsReproduceAPlanarDiskToo) {
  const Patch disk = MakeDisk(8, 0.3);
  for (const ConformalMapOptions options :
       {ConformalMapOptions{1.0, 0.5}, ConformalMapOptions{0.0, 1.0}}) {
    const std::unique_ptr<ConformalMapSolver> solver = CreateOrDie(disk.V, disk, options);
    ASSERT_NE(solver, nullptr);
    Eigen::MatrixXd UV;
    ASSERT_TRUE(solver->Solve(BoundaryRows(disk.V, disk.boundary), &UV).ok());
    EXPECT_LT((UV - disk.V.leftCols(2)).cwiseAbs().maxCoeff(), 1e-10);
  }
}

TEST(ConformalMapSolver, AuthalicWeightsMapAHemisphereWithoutFoldovers) {
  const Patch disk = MakeDisk(12, 0.25);
  const Eigen::MatrixXd hemisphere = LiftToHemisphere(disk.V);
  const Eigen::MatrixXd circle = PlaceBoundaryOnCircle(hemisphere, disk.boundary, {}, {});
  const std::unique_ptr<ConformalMapSolver> conformal = CreateOrDie(hemisphere, disk);
  const std::unique_ptr<ConformalMapSolver> mixed = CreateOrDie(hemisphere, disk, {1.0, 1.0});
  ASSERT_NE(conformal, nullptr);
  ASSERT_NE(mixed, nullptr);
  Eigen::MatrixXd conformal_uv, mixed_uv;
  ASSERT_TRUE(conformal->Solve(circle, &conformal_uv).ok());
  ASSERT_TRUE(mixed->Solve(circle, &mixed_uv).ok());
  EXPECT_EQ(CountFoldovers(mixed_uv, disk.F), 0);
  // The authalic term pulls the crowded rim apart: it really changes the map.
  EXPECT_GT((mixed_uv - conformal_uv).cwiseAbs().maxCoeff(), 1e-3);
}

TEST(ConformalMapSolver, PlacesUnreferencedVerticesAtTheBoundaryCentroid) {
  const Patch disk = MakeDisk(6, 0.3);
  Patch with_extra = disk;
  with_extra.V.conservativeResize(disk.V.rows() + 1, 3);
  with_extra.V.row(disk.V.rows()) << 5, 5, 5;
  const std::unique_ptr<ConformalMapSolver> plain = CreateOrDie(disk.V, disk);
  const std::unique_ptr<ConformalMapSolver> extra = CreateOrDie(with_extra.V, with_extra);
  ASSERT_NE(plain, nullptr);
  ASSERT_NE(extra, nullptr);
  const Eigen::MatrixXd boundary_uv = BoundaryRows(disk.V, disk.boundary);
  Eigen::MatrixXd plain_uv, extra_uv;
  ASSERT_TRUE(plain->Solve(boundary_uv, &plain_uv).ok());
  ASSERT_TRUE(extra->Solve(boundary_uv, &extra_uv).ok());
  ASSERT_EQ(extra_uv.rows(), plain_uv.rows() + 1);
  EXPECT_LT((extra_uv.topRows(plain_uv.rows()) - plain_uv).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((extra_uv.bottomRows(1) - boundary_uv.colwise().mean()).norm(), 1e-12);
}

TEST(ConformalMapSolver, SurvivesSliverTriangles) {
  Patch disk = MakeDisk(6, 0.0);
  // Ring-1 vertex 1 moves to within 1e-9 of the middle of the edge from the
  // centre to its ring neighbour 2: triangle (0, 1, 2) becomes a sliver whose
  // cotangents are near 1e8 before the clamp.
  const Eigen::RowVector3d middle = 0.5 * (disk.V.row(0) + disk.V.row(2));
  const Eigen::RowVector3d clockwise(std::sin(kPi / 3), -std::cos(kPi / 3), 0);
  disk.V.row(1) = middle + 1e-9 * clockwise;
  ASSERT_EQ(CountFoldovers(disk.V.leftCols(2), disk.F), 0);
  const std::unique_ptr<ConformalMapSolver> solver = CreateOrDie(disk.V, disk);
  ASSERT_NE(solver, nullptr);
  Eigen::MatrixXd UV;
  ASSERT_TRUE(solver->Solve(BoundaryRows(disk.V, disk.boundary), &UV).ok());
  EXPECT_TRUE(UV.allFinite());
  EXPECT_LT((UV - disk.V.leftCols(2)).rowwise().norm().maxCoeff(), 0.05);
}

TEST(ConformalMapSolver, RejectsAPatchOfDegenerateTriangles) {
  Patch disk = MakeDisk(5, 0.2);
  disk.V.col(1).setZero();  // everything collapses onto the x axis
  StatusOr<std::unique_ptr<ConformalMapSolver>> solver =
      ConformalMapSolver::Create(disk.V, disk.F, disk.boundary, {});
  ASSERT_FALSE(solver.ok());
  EXPECT_EQ(solver.status().code(), StatusCode::kInvalidInput);
  EXPECT_NE(solver.status().message().find("degenerate"), std::string::npos)
      << solver.status().message();
}

TEST(ConformalMapSolver, RejectsAnInteriorCutOffByDegenerateTriangles) {
  Patch disk = MakeDisk(5, 0.2);
  // Collapse the six centre triangles: vertex 0 keeps only zero-area triangles.
  for (int v = 1; v <= 6; ++v) disk.V.row(v) = disk.V.row(0);
  StatusOr<std::unique_ptr<ConformalMapSolver>> solver =
      ConformalMapSolver::Create(disk.V, disk.F, disk.boundary, {});
  ASSERT_FALSE(solver.ok());
  EXPECT_NE(solver.status().message().find("vertex 0"), std::string::npos)
      << solver.status().message();
}

TEST(ConformalMapSolver, RejectsMalformedInputs) {
  const Patch disk = MakeDisk(4, 0.2);
  Eigen::MatrixXi bad_faces = disk.F;
  bad_faces(3, 1) = static_cast<int>(disk.V.rows());
  EXPECT_FALSE(ConformalMapSolver::Create(disk.V, bad_faces, disk.boundary, {}).ok());
  EXPECT_FALSE(ConformalMapSolver::Create(disk.V.leftCols(2), disk.F, disk.boundary, {}).ok());
  Eigen::VectorXi repeated = disk.boundary;
  repeated[1] = repeated[0];
  EXPECT_FALSE(ConformalMapSolver::Create(disk.V, disk.F, repeated, {}).ok());
  EXPECT_FALSE(ConformalMapSolver::Create(disk.V, disk.F, disk.boundary.head(2), {}).ok());
  EXPECT_FALSE(ConformalMapSolver::Create(disk.V, disk.F, disk.boundary, {0.0, 0.0}).ok());
  EXPECT_FALSE(ConformalMapSolver::Create(disk.V, disk.F, disk.boundary, {1.0, -1.0}).ok());
}

TEST(ConformalMapSolver, RejectsABoundaryOfTheWrongSize) {
  const Patch disk = MakeDisk(4, 0.2);
  const std::unique_ptr<ConformalMapSolver> solver = CreateOrDie(disk.V, disk);
  ASSERT_NE(solver, nullptr);
  const Eigen::MatrixXd boundary_uv = BoundaryRows(disk.V, disk.boundary);
  Eigen::MatrixXd UV;
  const Status short_rows = solver->Solve(boundary_uv.topRows(boundary_uv.rows() - 1), &UV);
  EXPECT_FALSE(short_rows.ok());
  EXPECT_NE(short_rows.message().find("expected 24 by 2"), std::string::npos)
      << short_rows.message();
  EXPECT_FALSE(solver->Solve(Eigen::MatrixXd::Zero(boundary_uv.rows(), 3), &UV).ok());
  EXPECT_FALSE(solver->Solve(boundary_uv, nullptr).ok());
  Eigen::MatrixXd not_finite = boundary_uv;
  not_finite(2, 1) = std::nan("");
  EXPECT_FALSE(solver->Solve(not_finite, &UV).ok());
}

// A 3 by 1 rectangle loop: sides of length 3, 1, 3, 1 (total 8).
Eigen::MatrixXd RectangleLoop() {
  Eigen::MatrixXd V(4, 3);
  V << 0, 0, 0, 3, 0, 0, 3, 1, 0, 0, 1, 0;
  return V;
}

double AngleOf(const Eigen::MatrixXd& placed, int slot) {
  return std::atan2(placed(slot, 1), placed(slot, 0));
}

double Wrap(double angle) { return std::remainder(angle, 2 * kPi); }

TEST(PlaceBoundaryOnCircle, SpreadsAnUnanchoredLoopByArcLengthFromAngleZero) {
  const Eigen::VectorXi loop = (Eigen::VectorXi(4) << 0, 1, 2, 3).finished();
  const Eigen::MatrixXd placed = PlaceBoundaryOnCircle(RectangleLoop(), loop, {}, {});
  ASSERT_EQ(placed.rows(), 4);
  ASSERT_EQ(placed.cols(), 2);
  const double expected[4] = {0, 2 * kPi * 3 / 8, 2 * kPi * 4 / 8, 2 * kPi * 7 / 8};
  for (int slot = 0; slot < 4; ++slot) {
    EXPECT_NEAR(placed.row(slot).norm(), 1, 1e-15);
    EXPECT_NEAR(Wrap(AngleOf(placed, slot) - expected[slot]), 0, 1e-12) << slot;
  }
}

TEST(PlaceBoundaryOnCircle, PutsAnchorsExactlyAndSpreadsTheRestBetweenThem) {
  const Eigen::VectorXi loop = (Eigen::VectorXi(4) << 0, 1, 2, 3).finished();
  const Eigen::MatrixXd placed = PlaceBoundaryOnCircle(RectangleLoop(), loop, {1, 3}, {0.5, 3.0});
  EXPECT_EQ(placed(1, 0), std::cos(0.5));
  EXPECT_EQ(placed(1, 1), std::sin(0.5));
  EXPECT_EQ(placed(3, 0), std::cos(3.0));
  EXPECT_EQ(placed(3, 1), std::sin(3.0));
  // Slot 2 is 1 of the 4 length units from anchor 1 to anchor 3.
  EXPECT_NEAR(Wrap(AngleOf(placed, 2) - (0.5 + (3.0 - 0.5) / 4)), 0, 1e-12);
  // Slot 0 is 1 of the 4 units on the wrap-around from anchor 3 back to anchor 1.
  EXPECT_NEAR(Wrap(AngleOf(placed, 0) - (3.0 + (0.5 + 2 * kPi - 3.0) / 4)), 0, 1e-12);
}

TEST(PlaceBoundaryOnCircle, ASingleAnchorSpansTheWholeLoop) {
  const Eigen::VectorXi loop = (Eigen::VectorXi(4) << 0, 1, 2, 3).finished();
  const Eigen::MatrixXd placed = PlaceBoundaryOnCircle(RectangleLoop(), loop, {2}, {1.0});
  EXPECT_EQ(placed(2, 0), std::cos(1.0));
  EXPECT_EQ(placed(2, 1), std::sin(1.0));
  // From slot 2: 3 units to slot 3, 4 to slot 0, 7 to slot 1, of 8.
  EXPECT_NEAR(Wrap(AngleOf(placed, 3) - (1.0 + 2 * kPi * 3 / 8)), 0, 1e-12);
  EXPECT_NEAR(Wrap(AngleOf(placed, 0) - (1.0 + 2 * kPi * 4 / 8)), 0, 1e-12);
  EXPECT_NEAR(Wrap(AngleOf(placed, 1) - (1.0 + 2 * kPi * 7 / 8)), 0, 1e-12);
}

TEST(CountFoldovers, CountsFlippedAndDegenerateTriangles) {
  Eigen::MatrixXd UV(4, 2);
  UV << 0, 0, 1, 0, 0, 1, 2, 0;
  Eigen::MatrixXi F(3, 3);
  F << 0, 1, 2,  // counter-clockwise
      0, 2, 1,   // clockwise
      0, 1, 3;   // collinear
  const Eigen::VectorXd areas = SignedDoubleAreas(UV, F);
  EXPECT_DOUBLE_EQ(areas[0], 1);
  EXPECT_DOUBLE_EQ(areas[1], -1);
  EXPECT_DOUBLE_EQ(areas[2], 0);
  EXPECT_EQ(CountFoldovers(UV, F), 2);
}

}  // namespace
}  // namespace rigcook::clone
