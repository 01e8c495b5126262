// Tests of LandmarkWarp: it interpolates the landmarks, reproduces a
// similarity everywhere, stays close to an affine map between well-spread
// landmarks, keeps a sane depth when the landmarks are nearly planar, and
// refuses sets that cannot define it.
#include "geometry/landmark_warp.h"

#include <gtest/gtest.h>

#include <random>

#include <Eigen/Geometry>

namespace rigcook::clone {
namespace {

Eigen::MatrixXd RandomPoints(int count, std::mt19937& random, double depth = 1.0) {
  std::uniform_real_distribution<double> coordinate(-1, 1);
  Eigen::MatrixXd points(count, 3);
  for (int i = 0; i < count; ++i) points.row(i) << coordinate(random), 2 * coordinate(random), depth * coordinate(random);
  return points;
}

Eigen::MatrixXd Map(const Eigen::MatrixXd& points, const Eigen::Matrix3d& linear, const Eigen::Vector3d& shift) {
  return (points * linear.transpose()).rowwise() + shift.transpose();
}

TEST(LandmarkWarp, InterpolatesEveryLandmark) {
  std::mt19937 random(3);
  const Eigen::MatrixXd from = RandomPoints(20, random);
  Eigen::MatrixXd to = from + 0.1 * RandomPoints(20, random);
  const std::optional<LandmarkWarp> warp = LandmarkWarp::Fit(from, to);
  ASSERT_TRUE(warp.has_value());
  for (Eigen::Index i = 0; i < from.rows(); ++i) {
    EXPECT_LE((warp->Apply(Eigen::Vector3d(from.row(i).transpose())) - to.row(i).transpose()).norm(), 1e-9) << i;
  }
}

TEST(LandmarkWarp, ReproducesASimilarityEverywhere) {
  std::mt19937 random(5);
  const Eigen::MatrixXd from = RandomPoints(12, random);
  const Eigen::Matrix3d linear = 1.3 * Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Eigen::Vector3d shift(0.5, -2, 3);
  const std::optional<LandmarkWarp> warp = LandmarkWarp::Fit(from, Map(from, linear, shift));
  ASSERT_TRUE(warp.has_value());
  const Eigen::MatrixXd elsewhere = 3 * RandomPoints(100, random);
  const Eigen::MatrixXd expected = Map(elsewhere, linear, shift);
  EXPECT_LE((warp->Apply(elsewhere) - expected).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(LandmarkWarp, StaysCloseToAnAffineMapBetweenSpreadLandmarks) {
  std::mt19937 random(9);
  const Eigen::MatrixXd from = RandomPoints(30, random);
  Eigen::Matrix3d linear;
  linear << 0.85, 0.05, 0, 0, 1.12, 0, 0.02, 0, 0.9;  // taller, thinner, a little sheared
  const Eigen::Vector3d shift(0, 0.1, 0);
  const std::optional<LandmarkWarp> warp = LandmarkWarp::Fit(from, Map(from, linear, shift));
  ASSERT_TRUE(warp.has_value());
  // Inside the landmarks' box: within 0.5% of its size (2 by 4 by 2).
  const Eigen::MatrixXd inside = 0.8 * RandomPoints(200, random);
  EXPECT_LE((warp->Apply(inside) - Map(inside, linear, shift)).rowwise().norm().maxCoeff(), 0.005 * 4);
}

TEST(LandmarkWarp, NearlyPlanarLandmarksKeepTheSimilaritysDepthScale) {
  std::mt19937 random(13);
  // A silhouette loop: every landmark within 1 mm of the plane z = 0.
  const Eigen::MatrixXd from = RandomPoints(8, random, 0.001);
  Eigen::Matrix3d linear = Eigen::Matrix3d::Identity() * 1.2;
  linear(1, 1) = 1.3;  // and a stretch in the plane
  Eigen::MatrixXd to = Map(from, linear, Eigen::Vector3d::Zero());
  to.col(2) += 0.002 * RandomPoints(8, random).col(2);  // depth noise of the same size as the spread
  const std::optional<LandmarkWarp> warp = LandmarkWarp::Fit(from, to);
  ASSERT_TRUE(warp.has_value());
  // A point 0.3 in front of the plane stays in front, scaled about like the
  // in-plane size (1.2 to 1.3), not by whatever the noise suggests.
  const Eigen::Vector3d front = warp->Apply(Eigen::Vector3d(0, 0, 0.3));
  EXPECT_GT(front.z(), 0.3 * 1.0);
  EXPECT_LT(front.z(), 0.3 * 1.5);
}

TEST(LandmarkWarp, RefusesTooFewOrCoplanarLandmarks) {
  std::mt19937 random(17);
  const Eigen::MatrixXd three = RandomPoints(3, random);
  EXPECT_FALSE(LandmarkWarp::Fit(three, three).has_value());
  Eigen::MatrixXd flat = RandomPoints(10, random);
  flat.col(2).setZero();
  EXPECT_FALSE(LandmarkWarp::Fit(flat, flat).has_value());
  EXPECT_FALSE(LandmarkWarp::Fit(RandomPoints(10, random), RandomPoints(9, random)).has_value());
}

}  // namespace
}  // namespace rigcook::clone
