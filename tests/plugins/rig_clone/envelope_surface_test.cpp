#include "geometry/envelope_surface.h"

#include <cmath>
#include <map>
#include <utility>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

namespace rigcook::clone {
namespace {

// The faces of a UV sphere of radius r whose centroids' heights pass keep.
template <typename Keep>
void AppendSphereBand(double radius, Keep keep, std::vector<Eigen::Vector3d>* V, std::vector<Eigen::Vector3i>* F) {
  constexpr int kRings = 24, kSegments = 48;
  const int base = static_cast<int>(V->size());
  for (int r = 0; r <= kRings; ++r) {
    const double polar = M_PI * r / kRings;
    for (int s = 0; s < kSegments; ++s) {
      const double azimuth = 2 * M_PI * s / kSegments;
      V->emplace_back(radius * std::sin(polar) * std::cos(azimuth), radius * std::cos(polar), radius * std::sin(polar) * std::sin(azimuth));
    }
  }
  auto at = [&](int r, int s) { return base + r * kSegments + (s % kSegments); };
  for (int r = 0; r < kRings; ++r) {
    for (int s = 0; s < kSegments; ++s) {
      for (const Eigen::Vector3i& f : {Eigen::Vector3i(at(r, s), at(r, s + 1), at(r + 1, s + 1)),
                                       Eigen::Vector3i(at(r, s), at(r + 1, s + 1), at(r + 1, s))}) {
        const double height = ((*V)[static_cast<size_t>(f[0])].y() + (*V)[static_cast<size_t>(f[1])].y() + (*V)[static_cast<size_t>(f[2])].y()) / 3;
        if (keep(height)) F->push_back(f);
      }
    }
  }
}

constexpr double kCell = 0.04;

void ToMatrices(const std::vector<Eigen::Vector3d>& V, const std::vector<Eigen::Vector3i>& F, Eigen::MatrixXd* out_V, Eigen::MatrixXi* out_F) {
  out_V->resize(static_cast<Eigen::Index>(V.size()), 3);
  out_F->resize(static_cast<Eigen::Index>(F.size()), 3);
  for (size_t v = 0; v < V.size(); ++v) out_V->row(static_cast<Eigen::Index>(v)) = V[v].transpose();
  for (size_t f = 0; f < F.size(); ++f) out_F->row(static_cast<Eigen::Index>(f)) = F[f].transpose();
}

// The envelope of the pieces at 4 cm cells; fails the test when there is none.
std::optional<Envelope> Enclose(const std::vector<Eigen::Vector3d>& points, const std::vector<Eigen::Vector3i>& faces,
                                double min_component_fraction = 0) {
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  ToMatrices(points, faces, &V, &F);
  EnvelopeOptions options;
  options.cell_size = kCell;
  options.min_component_fraction = min_component_fraction;
  std::string error;
  std::optional<Envelope> envelope = EnvelopeOfPieces(V, F, options, &error);
  EXPECT_TRUE(envelope.has_value()) << error;
  return envelope;
}

// Every edge in exactly two faces, once in each direction: closed and consistently oriented.
bool ClosedAndOriented(const Eigen::MatrixXi& F) {
  std::map<std::pair<int, int>, int> directed;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) ++directed[{F(f, k), F(f, (k + 1) % 3)}];
  }
  for (const auto& [edge, count] : directed) {
    if (count != 1) return false;
    const auto opposite = directed.find({edge.second, edge.first});
    if (opposite == directed.end() || opposite->second != 1) return false;
  }
  return true;
}

// Two open shells overlapping 0.2 around the equator, 5 mm apart: one closed
// sphere on the outer shell.
TEST(EnvelopeOfPieces, EnclosesOverlappingOpenShellsInOneSphere) {
  std::vector<Eigen::Vector3d> points;
  std::vector<Eigen::Vector3i> faces;
  AppendSphereBand(1.0, [](double y) { return y > -0.1; }, &points, &faces);
  AppendSphereBand(0.995, [](double y) { return y < 0.1; }, &points, &faces);
  const std::optional<Envelope> envelope = Enclose(points, faces);
  ASSERT_TRUE(envelope.has_value());
  EXPECT_EQ(envelope->components, 1);
  EXPECT_EQ(envelope->euler_characteristic, 2);
  EXPECT_TRUE(ClosedAndOriented(envelope->F));
  double outward = 0;
  for (Eigen::Index f = 0; f < envelope->F.rows(); ++f) {
    const Eigen::Vector3d a = envelope->V.row(envelope->F(f, 0)), b = envelope->V.row(envelope->F(f, 1)), c = envelope->V.row(envelope->F(f, 2));
    outward += (b - a).cross(c - a).dot(a + b + c);
  }
  EXPECT_GT(outward, 0) << "faces turn outwards";
  for (Eigen::Index v = 0; v < envelope->V.rows(); ++v) {
    EXPECT_NEAR(envelope->V.row(v).norm(), 1.0, kCell) << "vertex " << v;
  }
}

// Pieces farther apart than a few cells are not joined.
TEST(EnvelopeOfPieces, LeavesDistantPiecesApart) {
  std::vector<Eigen::Vector3d> points;
  std::vector<Eigen::Vector3i> faces;
  AppendSphereBand(0.5, [](double) { return true; }, &points, &faces);
  const size_t first = points.size();
  AppendSphereBand(0.5, [](double) { return true; }, &points, &faces);
  for (size_t v = first; v < points.size(); ++v) points[v].x() += 1.3;
  const std::optional<Envelope> envelope = Enclose(points, faces);
  ASSERT_TRUE(envelope.has_value());
  EXPECT_EQ(envelope->components, 2);
  EXPECT_EQ(envelope->euler_characteristic, 4);
}

// A small part (an eye beside the head) is left out below the fraction asked for.
TEST(EnvelopeOfPieces, LeavesOutSmallParts) {
  std::vector<Eigen::Vector3d> points;
  std::vector<Eigen::Vector3i> faces;
  AppendSphereBand(0.5, [](double) { return true; }, &points, &faces);
  const size_t first = points.size();
  AppendSphereBand(0.1, [](double) { return true; }, &points, &faces);
  for (size_t v = first; v < points.size(); ++v) points[v].x() += 1.0;
  const std::optional<Envelope> all = Enclose(points, faces);
  const std::optional<Envelope> large = Enclose(points, faces, 0.2);
  ASSERT_TRUE(all.has_value() && large.has_value());
  EXPECT_EQ(all->components, 2);
  EXPECT_EQ(large->components, 1);
  EXPECT_EQ(large->euler_characteristic, 2);
  EXPECT_LT(large->V.col(0).maxCoeff(), 0.5 + kCell) << "only the large sphere is kept";
  EXPECT_TRUE(ClosedAndOriented(large->F));
}

TEST(EnvelopeOfPieces, RefusesNothingToEnclose) {
  std::string error;
  EXPECT_FALSE(EnvelopeOfPieces(Eigen::MatrixXd(0, 3), Eigen::MatrixXi(0, 3), EnvelopeOptions{}, &error).has_value());
  EXPECT_FALSE(error.empty());
}

}  // namespace
}  // namespace rigcook::clone
