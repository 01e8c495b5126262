// Tests of the procedural humanoid (rigcook/procedural/humanoid.h): the implicit
// body and its skeleton, skin weights and landmarks; surface-nets meshes of the
// reference and of every body variant (closed genus-0 manifolds on the exact
// surface); the body warps (exact inverses, C1, preset proportions); the ground
// truth of the variants; and the written files (valid glTF that tinygltf loads
// back, deterministic bytes).
#include "rigcook/procedural/humanoid.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "support/test_support.h"

namespace {

namespace hp = rigcook::procedural;
using Eigen::Vector3d;
using Json = nlohmann::json;

// A fixed-seed generator of our own, so the test points are the same everywhere.
class Random {
 public:
  explicit Random(uint64_t seed) : state_(seed) {}
  double Uniform(double low, double high) {
    state_ = state_ * 6364136223846793005ull + 1442695040888963407ull;
    return low + (high - low) * static_cast<double>(state_ >> 11) * 0x1.0p-53;
  }
  Vector3d InBox(const Vector3d& low, const Vector3d& high) {
    return {Uniform(low.x(), high.x()), Uniform(low.y(), high.y()), Uniform(low.z(), high.z())};
  }

 private:
  uint64_t state_;
};

const hp::HumanoidCharacter& DefaultReference() {
  static const hp::HumanoidCharacter reference = hp::MakeHumanoidReference({});
  return reference;
}

const hp::HumanoidCharacter& DefaultVariant(const std::string& name) {
  static std::map<std::string, hp::HumanoidCharacter> variants;
  auto found = variants.find(name);
  if (found == variants.end()) {
    const std::optional<hp::BodyWarp> warp = hp::MakeBodyWarp(name);
    EXPECT_TRUE(warp.has_value()) << name;
    found = variants
                .emplace(name, hp::MakeHumanoidVariant(*warp, {hp::kDefaultVariantCellSize_m,
                                                               hp::kDefaultVariantGridOffset_m}))
                .first;
  }
  return found->second;
}

Vector3d Row(const Eigen::MatrixXd& matrix, Eigen::Index row) {
  return matrix.row(row).transpose();
}

// ------------------------------------------------------------- mesh checks

struct TopologyReport {
  size_t vertices = 0, edges = 0, faces = 0;
  size_t non_manifold_edges = 0;     // used other than once in each direction
  size_t non_manifold_vertices = 0;  // whose triangle fan is not one disk
  size_t unused_vertices = 0;
  size_t components = 0;
  double volume_m3 = 0;
  double smallest_area_m2 = 1e9;
  long euler() const {
    return static_cast<long>(vertices) - static_cast<long>(edges) + static_cast<long>(faces);
  }
};

TopologyReport Inspect(const hp::SurfaceMesh& mesh) {
  TopologyReport report;
  report.vertices = static_cast<size_t>(mesh.V.rows());
  report.faces = static_cast<size_t>(mesh.F.rows());
  std::map<std::pair<int, int>, int> directed;
  std::vector<std::vector<std::pair<int, int>>> wedges(report.vertices);  // (next, previous)
  std::vector<int> component(report.vertices);
  for (size_t v = 0; v < report.vertices; ++v) component[v] = static_cast<int>(v);
  const auto find = [&component](int v) {
    while (component[v] != v) v = component[v] = component[component[v]];
    return v;
  };
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    const std::array<int, 3> t = {mesh.F(f, 0), mesh.F(f, 1), mesh.F(f, 2)};
    for (int corner = 0; corner < 3; ++corner) {
      const int a = t[corner], b = t[(corner + 1) % 3], c = t[(corner + 2) % 3];
      ++directed[{a, b}];
      wedges[a].push_back({b, c});
      component[find(a)] = find(b);
    }
    const Vector3d pa = Row(mesh.V, t[0]), pb = Row(mesh.V, t[1]), pc = Row(mesh.V, t[2]);
    report.volume_m3 += pa.dot(pb.cross(pc)) / 6;
    report.smallest_area_m2 =
        std::min(report.smallest_area_m2, 0.5 * (pb - pa).cross(pc - pa).norm());
  }
  for (const auto& [edge, count] : directed) {
    const auto reverse = directed.find({edge.second, edge.first});
    if (count != 1 || reverse == directed.end() || reverse->second != 1)
      ++report.non_manifold_edges;
  }
  report.edges = directed.size() / 2;
  std::set<int> roots;
  for (size_t v = 0; v < report.vertices; ++v) {
    const std::vector<std::pair<int, int>>& fan = wedges[v];
    if (fan.empty()) {
      ++report.unused_vertices;
      continue;
    }
    roots.insert(find(static_cast<int>(v)));
    // One cycle: from each wedge's `next` vertex continue with the wedge whose
    // `previous` it is, and come back after visiting every wedge.
    std::map<int, int> by_previous;
    for (const auto& [next, previous] : fan) by_previous[previous] = next;
    int steps = 0;
    int current = fan.front().first;
    while (steps <= static_cast<int>(fan.size())) {
      const auto step = by_previous.find(current);
      if (step == by_previous.end()) break;
      current = step->second;
      ++steps;
      if (current == fan.front().first) break;
    }
    if (by_previous.size() != fan.size() || steps != static_cast<int>(fan.size()) ||
        current != fan.front().first) {
      ++report.non_manifold_vertices;
    }
  }
  report.components = roots.size();
  return report;
}

void ExpectClosedGenusZero(const hp::SurfaceMesh& mesh, const std::string& what) {
  const TopologyReport report = Inspect(mesh);
  EXPECT_GT(report.faces, 0u) << what;
  EXPECT_EQ(report.non_manifold_edges, 0u)
      << what << ": every edge in exactly two triangles, once each way";
  EXPECT_EQ(report.non_manifold_vertices, 0u) << what;
  EXPECT_EQ(report.unused_vertices, 0u) << what;
  EXPECT_EQ(report.components, 1u) << what;
  EXPECT_EQ(report.euler(), 2) << what << ": V - E + F (genus 0)";
  EXPECT_GT(report.volume_m3, 0.0) << what << ": counter-clockwise from outside";
  EXPECT_EQ(report.faces, 2 * report.vertices - 4) << what;
  EXPECT_GT(report.smallest_area_m2, 1e-9) << what << ": degenerate triangle";
}

// Fraction of triangles whose geometric normal points against the surface
// normal at their corners.
double FlippedTriangleFraction(const hp::SurfaceMesh& mesh) {
  size_t flipped = 0;
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    const Vector3d a = Row(mesh.V, mesh.F(f, 0)), b = Row(mesh.V, mesh.F(f, 1)),
                   c = Row(mesh.V, mesh.F(f, 2));
    const Vector3d normal =
        Row(mesh.N, mesh.F(f, 0)) + Row(mesh.N, mesh.F(f, 1)) + Row(mesh.N, mesh.F(f, 2));
    if ((b - a).cross(c - a).dot(normal) <= 0) ++flipped;
  }
  return static_cast<double>(flipped) / static_cast<double>(mesh.F.rows());
}

// Generalized winding number of a point with respect to a closed mesh (1 inside).
double WindingNumber(const hp::SurfaceMesh& mesh, const Vector3d& point) {
  double solid_angle = 0;
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    const Vector3d a = Row(mesh.V, mesh.F(f, 0)) - point, b = Row(mesh.V, mesh.F(f, 1)) - point,
                   c = Row(mesh.V, mesh.F(f, 2)) - point;
    const double la = a.norm(), lb = b.norm(), lc = c.norm();
    solid_angle += 2 * std::atan2(a.dot(b.cross(c)),
                                  la * lb * lc + a.dot(b) * lc + b.dot(c) * la + c.dot(a) * lb);
  }
  return solid_angle / (4 * M_PI);
}

double NearestVertexDistance(const hp::SurfaceMesh& mesh, const Vector3d& point) {
  return std::sqrt((mesh.V.rowwise() - point.transpose()).rowwise().squaredNorm().minCoeff());
}

// 0.5 * L1 distance of two weight vectors.
double WeightDistance(const hp::SkinWeights& a, const hp::SkinWeights& b) {
  std::array<double, hp::kHumanoidJointCount> difference{};
  for (const hp::JointWeight& w : a) difference[static_cast<size_t>(w.joint)] += w.weight;
  for (const hp::JointWeight& w : b) difference[static_cast<size_t>(w.joint)] -= w.weight;
  double sum = 0;
  for (double d : difference) sum += std::abs(d);
  return 0.5 * sum;
}

double WeightOf(const hp::SkinWeights& weights, int joint) {
  for (const hp::JointWeight& w : weights) {
    if (w.joint == joint) return w.weight;
  }
  return 0;
}

int LandmarkIndex(const std::vector<hp::Landmark>& landmarks, const std::string& name) {
  for (size_t i = 0; i < landmarks.size(); ++i) {
    if (landmarks[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

Vector3d LandmarkPosition(const std::vector<hp::Landmark>& landmarks, const std::string& name) {
  const int index = LandmarkIndex(landmarks, name);
  EXPECT_GE(index, 0) << name;
  return index < 0 ? Vector3d::Zero() : landmarks[static_cast<size_t>(index)].position_m;
}

// ---------------------------------------------------------------- skeleton

TEST(HumanoidSkeleton, NamesAndParentsBeforeChildren) {
  const std::vector<std::string> expected = {
      "hips",       "spine",   "chest",   "neck",    "head",       "l_clavicle",
      "l_shoulder", "l_elbow", "l_wrist", "l_hand",  "r_clavicle", "r_shoulder",
      "r_elbow",    "r_wrist", "r_hand",  "l_hip",   "l_knee",     "l_ankle",
      "l_toe",      "r_hip",   "r_knee",  "r_ankle", "r_toe"};
  EXPECT_EQ(hp::HumanoidJointNames(), expected);
  const std::vector<int>& parents = hp::HumanoidJointParents();
  ASSERT_EQ(parents.size(), expected.size());
  EXPECT_EQ(parents[hp::kHips], -1);
  for (size_t joint = 1; joint < parents.size(); ++joint) {
    EXPECT_GE(parents[joint], 0) << expected[joint];
    EXPECT_LT(parents[joint], static_cast<int>(joint)) << expected[joint];
  }
  EXPECT_EQ(hp::HumanoidJointPositions().rows(), hp::kHumanoidJointCount);
}

TEST(HumanoidSkeleton, JointsInsideAndMirrored) {
  const Eigen::MatrixXd& joints = hp::HumanoidJointPositions();
  for (int joint = 0; joint < hp::kHumanoidJointCount; ++joint) {
    EXPECT_LT(hp::HumanoidField(Row(joints, joint)).value_m, -0.015)
        << hp::HumanoidJointNames()[static_cast<size_t>(joint)] << " is not well inside the body";
  }
  for (int offset = 0; offset < 5; ++offset) {
    const Vector3d left = Row(joints, hp::kLeftClavicle + offset);
    const Vector3d right = Row(joints, hp::kRightClavicle + offset);
    EXPECT_EQ(right, Vector3d(-left.x(), left.y(), left.z()));
  }
}

// Distance from a point to the surface along a direction (bisection).
double DistanceToSurface(const Vector3d& inside, const Vector3d& direction) {
  double low = 0, high = 0.005;
  while (hp::HumanoidField(inside + high * direction).value_m < 0) {
    low = high;
    high += 0.005;
  }
  for (int i = 0; i < 60; ++i) {
    const double middle = 0.5 * (low + high);
    (hp::HumanoidField(inside + middle * direction).value_m < 0 ? low : high) = middle;
  }
  return low;
}

// Elbows, wrists, knees and ankles sit at the centres of their limb's cross-section.
TEST(HumanoidSkeleton, LimbJointsCentredInTheirCrossSection) {
  const Eigen::MatrixXd& joints = hp::HumanoidJointPositions();
  const std::vector<std::pair<int, std::array<Vector3d, 2>>> cases = {
      {hp::kLeftElbow, {Vector3d::UnitY(), Vector3d::UnitZ()}},
      {hp::kLeftWrist, {Vector3d::UnitY(), Vector3d::UnitZ()}},
      {hp::kRightElbow, {Vector3d::UnitY(), Vector3d::UnitZ()}},
      {hp::kLeftKnee, {Vector3d::UnitX(), Vector3d::UnitZ()}},
      {hp::kRightKnee, {Vector3d::UnitX(), Vector3d::UnitZ()}},
      {hp::kLeftShoulder, {Vector3d::UnitY(), Vector3d::UnitZ()}},
  };
  for (const auto& [joint, axes] : cases) {
    for (const Vector3d& axis : axes) {
      const double forward = DistanceToSurface(Row(joints, joint), axis);
      const double backward = DistanceToSurface(Row(joints, joint), -axis);
      EXPECT_NEAR(forward, backward, 0.15 * (forward + backward))
          << hp::HumanoidJointNames()[static_cast<size_t>(joint)] << " along " << axis.transpose();
    }
  }
}

// ------------------------------------------------------------------- field

TEST(HumanoidField, GradientMatchesFiniteDifferences) {
  Vector3d box_min, box_max;
  hp::HumanoidBounds(box_min, box_max);
  Random random(7);
  int checked = 0;
  while (checked < 2000) {
    const Vector3d p = random.InBox(box_min, box_max);
    const hp::FieldSample sample = hp::HumanoidField(p);
    if (std::abs(sample.value_m) > 0.02) continue;
    ++checked;
    constexpr double kStep = 1e-6;
    Vector3d numeric;
    for (int axis = 0; axis < 3; ++axis) {
      const Vector3d step = kStep * Vector3d::Unit(axis);
      numeric[axis] =
          (hp::HumanoidField(p + step).value_m - hp::HumanoidField(p - step).value_m) / (2 * kStep);
    }
    EXPECT_LT((numeric - sample.gradient).norm(), 1e-5) << "at " << p.transpose();
    EXPECT_GT(sample.gradient.norm(), 0.3) << "at " << p.transpose();
  }
}

TEST(HumanoidField, ValueAloneAndBoxBoundsAgree) {
  Vector3d box_min, box_max;
  hp::HumanoidBounds(box_min, box_max);
  Random random(13);
  for (int i = 0; i < 20000; ++i) {
    const Vector3d p = random.InBox(box_min, box_max);
    EXPECT_EQ(hp::HumanoidFieldValue(p), hp::HumanoidField(p).value_m);
  }
  // A box's lower bound holds at every point in it.
  for (int box = 0; box < 300; ++box) {
    const Vector3d corner = random.InBox(box_min - Vector3d::Constant(0.3), box_max);
    const Vector3d size = random.InBox(Vector3d::Zero(), Vector3d::Constant(0.3));
    const double bound = hp::HumanoidFieldLowerBound(corner, corner + size);
    for (int i = 0; i < 50; ++i) {
      const Vector3d p = random.InBox(corner, corner + size);
      EXPECT_LE(bound, hp::HumanoidFieldValue(p)) << p.transpose();
    }
  }
  // Outside the bounds the body is far.
  EXPECT_GT(hp::HumanoidFieldValue(box_max + Vector3d::Constant(0.001)), 0.02);
  EXPECT_GT(hp::HumanoidFieldValue(box_min - Vector3d::Constant(0.001)), 0.02);
}

TEST(HumanoidField, MirrorSymmetricInX) {
  Vector3d box_min, box_max;
  hp::HumanoidBounds(box_min, box_max);
  Random random(11);
  for (int i = 0; i < 1000; ++i) {
    const Vector3d p = random.InBox(box_min, box_max);
    EXPECT_EQ(hp::HumanoidField(p).value_m,
              hp::HumanoidField(Vector3d(-p.x(), p.y(), p.z())).value_m);
  }
}

TEST(HumanoidField, ProportionsOfTheReference) {
  Vector3d box_min, box_max;
  hp::HumanoidBounds(box_min, box_max);
  EXPECT_LT(hp::HumanoidField({0, 1.749, 0.012}).value_m, 0);  // head top at 1.75 m
  EXPECT_GT(hp::HumanoidField({0, 1.751, 0.012}).value_m, 0);
  EXPECT_LT(hp::HumanoidField({0.12, 0.001, 0.045}).value_m, 0);  // soles on y = 0
  EXPECT_GT(hp::HumanoidField({0.12, -0.001, 0.045}).value_m, 0);
  // The legs never touch: the gap between the thighs below the crotch.
  for (double y = 0.1; y < 0.78; y += 0.01) {
    EXPECT_GT(hp::HumanoidField({0, y, 0}).value_m, 0.02) << "between the legs at y = " << y;
  }
  // Nor do the arms touch the torso below the armpits.
  for (double y = 0.9; y < 1.30; y += 0.01) {
    EXPECT_GT(hp::HumanoidField({0.22, y, 0}).value_m, 0.02) << "beside the torso at y = " << y;
  }
}

// --------------------------------------------------------------- reference

TEST(HumanoidReference, ClosedGenusZeroManifoldAtManyResolutions) {
  // 3.5 cm at that offset has faces with four crossings (saddles at the shoulder
  // and the instep): one vertex per patch keeps them manifold.
  const std::vector<hp::MeshingOptions> cases = {
      {0.04, {0, 0, 0}},
      {0.04, {0.013, 0.027, 0.009}},
      {0.035, {0.011, 0.003, 0.017}},
      {0.03, {0.011, 0.002, 0.017}},
      {0.025, {0.0061, 0.0093, 0.0037}},
      {0.02, {0.0071, 0.0033, 0.0129}},
      {0.012, {0.004, 0.008, 0.001}},
      {0.008, {0.0031, 0.0017, 0.0063}},
  };
  for (const hp::MeshingOptions& options : cases) {
    std::ostringstream what;
    what << "cell " << options.cell_size_m << " m, offset " << options.grid_offset_m.transpose();
    const hp::HumanoidCharacter reference = hp::MakeHumanoidReference(options);
    ExpectClosedGenusZero(reference.mesh, what.str());
  }
  ExpectClosedGenusZero(DefaultReference().mesh, "default reference");
}

TEST(HumanoidReference, VertexCountSpansTheBenchmarkRange) {
  EXPECT_LT(hp::MakeHumanoidReference({0.04, {0, 0, 0}}).mesh.V.rows(), 2500);
  const Eigen::Index vertices = DefaultReference().mesh.V.rows();
  EXPECT_GT(vertices, 8000);
  EXPECT_LT(vertices, 14000);
}

TEST(HumanoidReference, VerticesOnTheSurfaceWithItsNormals) {
  const hp::HumanoidCharacter& reference = DefaultReference();
  const hp::SurfaceMesh& mesh = reference.mesh;
  ASSERT_EQ(mesh.N.rows(), mesh.V.rows());
  double worst = 0;
  for (Eigen::Index v = 0; v < mesh.V.rows(); ++v) {
    const hp::FieldSample sample = hp::HumanoidField(Row(mesh.V, v));
    worst = std::max(worst, std::abs(sample.value_m));
    EXPECT_NEAR(Row(mesh.N, v).norm(), 1.0, 1e-12);
    EXPECT_GT(Row(mesh.N, v).dot(sample.gradient.normalized()), 1 - 1e-12);
  }
  EXPECT_LT(worst, 1e-9);
  EXPECT_EQ(reference.reference_points_m, mesh.V);
  EXPECT_EQ(FlippedTriangleFraction(mesh), 0.0);
  EXPECT_NEAR(reference.height_m, 1.75, 0.002);
}

TEST(HumanoidReference, DifferentOffsetsGiveDifferentTopology) {
  const hp::HumanoidCharacter a = hp::MakeHumanoidReference({0.02, {0, 0, 0}});
  const hp::HumanoidCharacter b = hp::MakeHumanoidReference({0.02, {0.007, 0.011, 0.003}});
  EXPECT_TRUE(a.mesh.V.rows() != b.mesh.V.rows() || a.mesh.V != b.mesh.V);
  EXPECT_NE(DefaultReference().mesh.V.rows(), DefaultVariant("remesh").mesh.V.rows());
}

// ----------------------------------------------------------- skin weights

TEST(HumanoidSkinWeights, NormalizedAtMostFourHeaviestFirst) {
  const hp::HumanoidCharacter& reference = DefaultReference();
  ASSERT_EQ(reference.vertex_weights.size(), static_cast<size_t>(reference.mesh.V.rows()));
  for (size_t v = 0; v < reference.vertex_weights.size(); ++v) {
    const hp::SkinWeights& weights = reference.vertex_weights[v];
    ASSERT_GE(weights.size(), 1u);
    ASSERT_LE(weights.size(), 4u);
    double sum = 0;
    std::set<int> joints;
    for (size_t i = 0; i < weights.size(); ++i) {
      EXPECT_GT(weights[i].weight, 0);
      if (i > 0) {
        EXPECT_GE(weights[i - 1].weight, weights[i].weight);
      }
      EXPECT_GE(weights[i].joint, 0);
      EXPECT_LT(weights[i].joint, hp::kHumanoidJointCount);
      joints.insert(weights[i].joint);
      sum += weights[i].weight;
    }
    EXPECT_EQ(joints.size(), weights.size());
    EXPECT_NEAR(sum, 1.0, 1e-12);
  }
}

TEST(HumanoidSkinWeights, SmoothAcrossTheMesh) {
  const hp::HumanoidCharacter& reference = DefaultReference();
  const hp::SurfaceMesh& mesh = reference.mesh;
  double worst = 0, worst_rate = 0;
  std::vector<double> per_edge;
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    for (int corner = 0; corner < 3; ++corner) {
      const int a = mesh.F(f, corner), b = mesh.F(f, (corner + 1) % 3);
      const double distance = WeightDistance(reference.vertex_weights[static_cast<size_t>(a)],
                                             reference.vertex_weights[static_cast<size_t>(b)]);
      per_edge.push_back(distance);
      worst = std::max(worst, distance);
      worst_rate = std::max(worst_rate, distance / (Row(mesh.V, a) - Row(mesh.V, b)).norm());
    }
  }
  std::sort(per_edge.begin(), per_edge.end());
  // 0.5 * L1 change between vertices about 1.5 cm apart, and per metre.
  EXPECT_LT(worst, 0.35);
  EXPECT_LT(per_edge[per_edge.size() * 99 / 100], 0.25);
  EXPECT_LT(worst_rate, 30.0);
  // Continuity of the function itself: tiny moves change weights a little.
  Random random(3);
  for (int i = 0; i < 2000; ++i) {
    const Vector3d p =
        Row(mesh.V, static_cast<Eigen::Index>(random.Uniform(0, 0.999) * mesh.V.rows()));
    const Vector3d moved = p + 1e-6 * random.InBox(Vector3d::Constant(-1), Vector3d::Constant(1));
    EXPECT_LT(WeightDistance(hp::HumanoidSkinWeights(p), hp::HumanoidSkinWeights(moved)), 1e-3);
  }
}

TEST(HumanoidSkinWeights, FollowTheAnatomy) {
  const std::vector<hp::Landmark>& landmarks = hp::HumanoidLandmarks();
  const auto dominant = [](const Vector3d& p) { return hp::HumanoidSkinWeights(p).front().joint; };
  EXPECT_EQ(dominant(LandmarkPosition(landmarks, "head_top")), hp::kHead);
  EXPECT_EQ(dominant(LandmarkPosition(landmarks, "l_hand_tip")), hp::kLeftHand);
  EXPECT_EQ(dominant(LandmarkPosition(landmarks, "r_hand_tip")), hp::kRightHand);
  EXPECT_EQ(dominant(LandmarkPosition(landmarks, "l_toe")), hp::kLeftToe);
  EXPECT_EQ(dominant(LandmarkPosition(landmarks, "l_calf")), hp::kLeftKnee);
  EXPECT_EQ(dominant(LandmarkPosition(landmarks, "nose")), hp::kHead);
  EXPECT_EQ(dominant(LandmarkPosition(landmarks, "crotch")), hp::kHips);
  // Across the elbow and the knee the upper and lower bones share the weight.
  const hp::SkinWeights elbow =
      hp::HumanoidSkinWeights(LandmarkPosition(landmarks, "l_elbow_front"));
  EXPECT_NEAR(WeightOf(elbow, hp::kLeftShoulder), 0.5, 0.1);
  EXPECT_NEAR(WeightOf(elbow, hp::kLeftElbow), 0.5, 0.1);
  const hp::SkinWeights knee = hp::HumanoidSkinWeights(LandmarkPosition(landmarks, "l_knee_front"));
  EXPECT_NEAR(WeightOf(knee, hp::kLeftHip), 0.5, 0.1);
  EXPECT_NEAR(WeightOf(knee, hp::kLeftKnee), 0.5, 0.1);
  // The head and the shoulders do not pull on each other.
  EXPECT_LT(WeightOf(hp::HumanoidSkinWeights(LandmarkPosition(landmarks, "nose")), hp::kNeck),
            0.05);
  EXPECT_LT(
      WeightOf(hp::HumanoidSkinWeights(LandmarkPosition(landmarks, "l_shoulder_top")), hp::kHead),
      0.02);
  // No vertex of one leg (below the crotch) or arm is weighted to the other side.
  const hp::HumanoidCharacter& reference = DefaultReference();
  const std::set<int> right_side = {hp::kRightClavicle, hp::kRightShoulder, hp::kRightElbow,
                                    hp::kRightWrist,    hp::kRightHand,     hp::kRightHip,
                                    hp::kRightKnee,     hp::kRightAnkle,    hp::kRightToe};
  for (Eigen::Index v = 0; v < reference.mesh.V.rows(); ++v) {
    const Vector3d p = Row(reference.mesh.V, v);
    if (!((p.x() > 0.03 && p.y() < 0.78) || p.x() > 0.25)) continue;
    for (const hp::JointWeight& w : reference.vertex_weights[static_cast<size_t>(v)]) {
      EXPECT_EQ(right_side.count(w.joint), 0u) << "vertex " << v << " at " << p.transpose();
    }
  }
}

// ------------------------------------------------------------- landmarks

TEST(HumanoidLandmarks, OnTheSurfaceAndWhereTheyBelong) {
  const std::vector<hp::Landmark>& landmarks = hp::HumanoidLandmarks();
  EXPECT_GE(landmarks.size(), 30u);
  std::set<std::string> names;
  for (const hp::Landmark& landmark : landmarks) {
    EXPECT_TRUE(names.insert(landmark.name).second) << landmark.name << " is listed twice";
    EXPECT_LT(std::abs(hp::HumanoidField(landmark.position_m).value_m), 1e-10) << landmark.name;
  }
  ASSERT_EQ(hp::HumanoidCuts().size(), 1u);
  const std::vector<std::string>& loop = hp::HumanoidCuts()[0];
  // SPEC.md's example loop, in order, within the cut.
  const std::vector<std::string> spec = {"head_top", "l_hand_tip", "l_toe",
                                         "crotch",   "r_toe",      "r_hand_tip"};
  size_t matched = 0;
  for (const std::string& name : loop) {
    EXPECT_EQ(names.count(name), 1u) << name;
    if (matched < spec.size() && name == spec[matched]) ++matched;
  }
  EXPECT_EQ(matched, spec.size());
  EXPECT_GE(loop.size() - spec.size(), 6u);
  EXPECT_LE(loop.size() - spec.size(), 12u);
  // The loop runs on the front-view silhouette (normal perpendicular to Z),
  // except at the front tips of the feet.
  for (const std::string& name : loop) {
    if (name == "l_toe" || name == "r_toe") continue;
    const Vector3d normal =
        hp::HumanoidField(LandmarkPosition(landmarks, name)).gradient.normalized();
    EXPECT_LT(std::abs(normal.z()), 1e-6) << name;
  }
  for (const char* name : {"nose", "chest", "navel", "l_elbow_front", "r_elbow_front",
                           "l_knee_front", "r_knee_front", "l_toe", "r_toe"}) {
    EXPECT_GT(hp::HumanoidField(LandmarkPosition(landmarks, name)).gradient.normalized().z(), 0.5)
        << name;
  }
  for (const char* name :
       {"head_back", "back_center", "lower_back", "l_calf", "r_calf", "l_heel", "r_heel"}) {
    EXPECT_LT(hp::HumanoidField(LandmarkPosition(landmarks, name)).gradient.normalized().z(), -0.5)
        << name;
  }
  // Where they are.
  EXPECT_NEAR(LandmarkPosition(landmarks, "head_top").y(), 1.75, 1e-6);
  EXPECT_GT(LandmarkPosition(landmarks, "l_hand_tip").x(), 0.85);
  EXPECT_LT(LandmarkPosition(landmarks, "r_hand_tip").x(), -0.85);
  EXPECT_GT(LandmarkPosition(landmarks, "l_toe").z(), 0.15);
  EXPECT_NEAR(LandmarkPosition(landmarks, "crotch").x(), 0.0, 1e-9);
  EXPECT_LT(LandmarkPosition(landmarks, "crotch").y(), 0.85);
  // Mirror pairs.
  for (const hp::Landmark& landmark : landmarks) {
    if (landmark.name.rfind("l_", 0) != 0) continue;
    const Vector3d right = LandmarkPosition(landmarks, "r_" + landmark.name.substr(2));
    EXPECT_LT((right -
               Vector3d(-landmark.position_m.x(), landmark.position_m.y(), landmark.position_m.z()))
                  .norm(),
              1e-6)
        << landmark.name;
  }
}

// -------------------------------------------------------------- body warps

TEST(MonotoneSpline, ProfileValuesAndInverse) {
  const hp::MonotoneSpline spline =
      hp::MonotoneSpline::FromSlopeProfile({{0.0, 1.0}, {1.0, 2.0}, {2.0, 0.5}}, 0.0, 3.0);
  ASSERT_TRUE(spline.Validate(nullptr));
  EXPECT_NEAR(spline.Value(0), 3.0, 1e-15);
  EXPECT_NEAR(spline.Value(1), 4.5, 1e-15);   // + (1 + 2) / 2
  EXPECT_NEAR(spline.Value(2), 5.75, 1e-15);  // + (2 + 0.5) / 2
  EXPECT_NEAR(spline.Value(-1), 2.0, 1e-15);  // slope 1 beyond the first knot
  EXPECT_NEAR(spline.Value(4), 6.75, 1e-15);  // slope 0.5 beyond the last
  EXPECT_NEAR(spline.Slope(0.5), 1.5, 1e-14);
  for (double t = -2; t < 5; t += 0.0137) EXPECT_NEAR(spline.Inverse(spline.Value(t)), t, 1e-12);
  const hp::MonotoneSpline odd =
      hp::MonotoneSpline::OddFromSlopeProfile({{0, 0.8}, {0.2, 0.8}, {0.3, 1.4}});
  for (double t = 0; t < 1; t += 0.01) EXPECT_NEAR(odd.Value(-t), -odd.Value(t), 1e-15);
  std::string error;
  EXPECT_FALSE((hp::MonotoneSpline{{0, 1}, {0, -1}, {1, 1}}.Validate(&error)));
  EXPECT_NE(error.find("not increasing"), std::string::npos) << error;
  EXPECT_FALSE((hp::MonotoneSpline{{0, 1}, {0, 1}, {1, 4}}.Validate(&error)));  // slope > 3 secant
  EXPECT_FALSE((hp::MonotoneSpline{{0}, {0}, {0}}.Validate(&error)));
}

TEST(BodyWarp, PresetsExistAndValidate) {
  EXPECT_EQ(hp::BodyWarpNames(), (std::vector<std::string>{"remesh", "tall_thin", "heavy", "child",
                                                           "long_arms", "short_legs"}));
  for (const std::string& name : hp::BodyWarpNames()) {
    const std::optional<hp::BodyWarp> warp = hp::MakeBodyWarp(name);
    ASSERT_TRUE(warp.has_value()) << name;
    EXPECT_EQ(warp->name, name);
    std::string error;
    EXPECT_TRUE(warp->Validate(&error)) << error;
  }
  EXPECT_FALSE(hp::MakeBodyWarp("giant").has_value());
  EXPECT_TRUE(hp::MakeBodyWarp("remesh")->stages.empty());
}

TEST(BodyWarp, InverseIsExact) {
  Random random(5);
  for (const std::string& name : hp::BodyWarpNames()) {
    const hp::BodyWarp warp = *hp::MakeBodyWarp(name);
    double worst = 0;
    for (int i = 0; i < 20000; ++i) {
      const Vector3d p = random.InBox({-1.2, -0.3, -0.6}, {1.2, 2.3, 0.6});
      worst = std::max(worst, (warp.Inverse(warp.Apply(p)) - p).norm());
      worst = std::max(worst, (warp.Apply(warp.Inverse(p)) - p).norm());
    }
    EXPECT_LT(worst, 1e-9) << name;
  }
}

TEST(BodyWarp, JacobianMatchesFiniteDifferencesPositiveAndContinuous) {
  Random random(9);
  for (const std::string& name : hp::BodyWarpNames()) {
    const hp::BodyWarp warp = *hp::MakeBodyWarp(name);
    for (int i = 0; i < 3000; ++i) {
      const Vector3d p = random.InBox({-1.0, -0.1, -0.4}, {1.0, 2.1, 0.4});
      const Eigen::Matrix3d jacobian = warp.Jacobian(p);
      Eigen::Matrix3d numeric;
      constexpr double kStep = 1e-6;
      for (int axis = 0; axis < 3; ++axis) {
        const Vector3d step = kStep * Vector3d::Unit(axis);
        numeric.col(axis) = (warp.Apply(p + step) - warp.Apply(p - step)) / (2 * kStep);
      }
      EXPECT_LT((numeric - jacobian).norm(), 1e-6) << name << " at " << p.transpose();
      EXPECT_GT(jacobian.determinant(), 0.1) << name;
    }
    // C1: the Jacobian does not jump across the knots and band edges.
    for (double edge : {0.17, 0.20, 0.22, 0.26}) {
      for (const Vector3d& p : {Vector3d(edge, 1.42, 0.03), Vector3d(-edge, 1.40, -0.02)}) {
        const Vector3d across = 1e-9 * Vector3d::UnitX();
        EXPECT_LT((warp.Jacobian(p + across) - warp.Jacobian(p - across)).norm(), 1e-6) << name;
      }
    }
    for (double edge : {0.07, 0.10, 0.13, 0.16, 0.80, 0.82, 0.92, 1.50, 1.58}) {
      const Vector3d p(0.13, edge, 0.05);
      const Vector3d across = 1e-9 * Vector3d::UnitY();
      EXPECT_LT((warp.Jacobian(p + across) - warp.Jacobian(p - across)).norm(), 1e-6) << name;
    }
  }
}

TEST(BodyWarp, PresetProportions) {
  const Eigen::MatrixXd& joints = hp::HumanoidJointPositions();
  const std::vector<hp::Landmark>& landmarks = hp::HumanoidLandmarks();
  const auto mapped = [](const std::string& warp_name, const Vector3d& p) {
    return hp::MakeBodyWarp(warp_name)->Apply(p);
  };
  const Vector3d head_top = LandmarkPosition(landmarks, "head_top");
  const Vector3d hand_tip = LandmarkPosition(landmarks, "l_hand_tip");
  const Vector3d shoulder = Row(joints, hp::kLeftShoulder);
  const Vector3d hip = Row(joints, hp::kLeftHip), ankle = Row(joints, hp::kLeftAnkle);
  const auto height_ratio = [&](const std::string& name) {
    return mapped(name, head_top).y() / head_top.y();
  };
  const auto arm_ratio = [&](const std::string& name) {
    return (mapped(name, hand_tip) - mapped(name, shoulder)).norm() / (hand_tip - shoulder).norm();
  };
  const auto leg_ratio = [&](const std::string& name) {
    return (mapped(name, hip) - mapped(name, ankle)).norm() / (hip - ankle).norm();
  };
  // Girth: the elbow's depth and the thigh's width.
  const Vector3d elbow_front = LandmarkPosition(landmarks, "l_elbow_front");
  const Vector3d elbow = Row(joints, hp::kLeftElbow);
  const auto arm_girth_ratio = [&](const std::string& name) {
    return (mapped(name, elbow_front) - mapped(name, elbow)).norm() / (elbow_front - elbow).norm();
  };
  const Vector3d knee_inner = LandmarkPosition(landmarks, "l_knee_inner");
  const Vector3d knee = Row(joints, hp::kLeftKnee);
  const auto leg_girth_ratio = [&](const std::string& name) {
    return (mapped(name, knee_inner) - mapped(name, knee)).norm() / (knee_inner - knee).norm();
  };
  EXPECT_DOUBLE_EQ(height_ratio("remesh"), 1.0);
  EXPECT_NEAR(height_ratio("tall_thin"), 1.12, 0.005);
  EXPECT_NEAR(arm_ratio("tall_thin"), 1.12, 0.03);
  EXPECT_NEAR(arm_girth_ratio("tall_thin"), 0.85, 0.01);
  EXPECT_NEAR(leg_girth_ratio("tall_thin"), 0.85, 0.01);
  EXPECT_NEAR(height_ratio("heavy"), 1.0, 0.005);
  EXPECT_NEAR(arm_girth_ratio("heavy"), 1.3, 0.01);
  EXPECT_NEAR(leg_girth_ratio("heavy"), 1.3, 0.01);
  EXPECT_NEAR(arm_ratio("heavy"), 1.0, 0.03);
  EXPECT_NEAR(height_ratio("child"), 0.65, 0.01);
  EXPECT_LT(arm_ratio("child"), 0.62);
  EXPECT_LT(leg_ratio("child") / height_ratio("child"), 0.97);  // legs relatively shorter
  const Vector3d nose = LandmarkPosition(landmarks, "nose"),
                 head_back = LandmarkPosition(landmarks, "head_back");
  const double child_head =
      (mapped("child", nose) - mapped("child", head_back)).norm() / (nose - head_back).norm();
  EXPECT_GT(child_head / height_ratio("child"), 1.2);  // head relatively bigger
  EXPECT_NEAR(arm_ratio("long_arms"), 1.2, 0.02);
  EXPECT_NEAR(height_ratio("long_arms"), 1.0, 1e-12);
  EXPECT_NEAR(leg_ratio("short_legs"), 0.85, 0.01);
  EXPECT_NEAR(arm_ratio("short_legs"), 1.0, 1e-9);
}

// ---------------------------------------------------------------- variants

TEST(HumanoidVariants, ClosedGenusZeroManifoldsOnTheWarpedSurface) {
  for (const std::string& name : hp::BodyWarpNames()) {
    const hp::HumanoidCharacter& variant = DefaultVariant(name);
    const hp::BodyWarp warp = *hp::MakeBodyWarp(name);
    EXPECT_EQ(variant.map_name, name);
    ExpectClosedGenusZero(variant.mesh, name);
    EXPECT_LT(FlippedTriangleFraction(variant.mesh), 1e-3) << name;
    const hp::SurfaceMesh& mesh = variant.mesh;
    ASSERT_EQ(variant.reference_points_m.rows(), mesh.V.rows());
    double worst_on_surface = 0, worst_preimage = 0;
    for (Eigen::Index v = 0; v < mesh.V.rows(); ++v) {
      const Vector3d preimage = Row(variant.reference_points_m, v);
      worst_on_surface = std::max(worst_on_surface, std::abs(hp::HumanoidField(preimage).value_m));
      worst_preimage = std::max(worst_preimage, (warp.Apply(preimage) - Row(mesh.V, v)).norm());
      EXPECT_NEAR(Row(mesh.N, v).norm(), 1.0, 1e-12);
    }
    EXPECT_LT(worst_on_surface, 1e-9) << name;
    EXPECT_LT(worst_preimage, 1e-9) << name;
    EXPECT_NEAR(variant.height_m, mesh.V.col(1).maxCoeff() - mesh.V.col(1).minCoeff(), 1e-12);
  }
}

TEST(HumanoidVariants, CoarseVariantsStayClosedGenusZero) {
  for (const std::string& name : hp::BodyWarpNames()) {
    for (const Vector3d& offset : {Vector3d(0, 0, 0), Vector3d(0.011, 0.003, 0.017)}) {
      ExpectClosedGenusZero(hp::MakeHumanoidVariant(*hp::MakeBodyWarp(name), {0.03, offset}).mesh,
                            name + " at 3 cm");
    }
  }
}

TEST(HumanoidVariants, GroundTruthMapsTheReference) {
  const Eigen::MatrixXd& reference_joints = hp::HumanoidJointPositions();
  for (const std::string& name : hp::BodyWarpNames()) {
    const hp::HumanoidCharacter& variant = DefaultVariant(name);
    const hp::BodyWarp warp = *hp::MakeBodyWarp(name);
    const double cell = variant.meshing.cell_size_m;
    // Joints: phi(J_ref), inside the variant's field and its mesh.
    ASSERT_EQ(variant.joint_positions_m.rows(), hp::kHumanoidJointCount);
    for (int joint = 0; joint < hp::kHumanoidJointCount; ++joint) {
      const Vector3d position = Row(variant.joint_positions_m, joint);
      EXPECT_LT((position - warp.Apply(Row(reference_joints, joint))).norm(), 1e-15);
      EXPECT_LT(hp::HumanoidField(warp.Inverse(position)).value_m, 0) << name;
      EXPECT_NEAR(WindingNumber(variant.mesh, position), 1.0, 1e-6)
          << name << ": " << hp::HumanoidJointNames()[static_cast<size_t>(joint)]
          << " is not inside the mesh";
    }
    // Landmarks: phi(L_ref), on the variant surface and at a mesh vertex.
    ASSERT_EQ(variant.landmarks.size(), hp::HumanoidLandmarks().size());
    for (size_t i = 0; i < variant.landmarks.size(); ++i) {
      const hp::Landmark& landmark = variant.landmarks[i];
      EXPECT_EQ(landmark.name, hp::HumanoidLandmarks()[i].name);
      EXPECT_LT(std::abs(hp::HumanoidField(warp.Inverse(landmark.position_m)).value_m), 1e-9);
      EXPECT_LT(NearestVertexDistance(variant.mesh, landmark.position_m), cell)
          << name << ": " << landmark.name;
    }
    // Weights: w(phi^-1(q)).
    ASSERT_EQ(variant.vertex_weights.size(), static_cast<size_t>(variant.mesh.V.rows()));
    for (size_t v = 0; v < variant.vertex_weights.size(); ++v) {
      const hp::SkinWeights expected =
          hp::HumanoidSkinWeights(warp.Inverse(Row(variant.mesh.V, static_cast<Eigen::Index>(v))));
      EXPECT_LT(WeightDistance(variant.vertex_weights[v], expected), 1e-9)
          << name << " vertex " << v;
    }
  }
}

TEST(HumanoidVariants, ReferenceLandmarksSnapToTheReferenceMesh) {
  for (const hp::Landmark& landmark : DefaultReference().landmarks) {
    EXPECT_LT(NearestVertexDistance(DefaultReference().mesh, landmark.position_m),
              hp::kDefaultReferenceCellSize_m)
        << landmark.name;
  }
}

// ------------------------------------------------------------------- files

// Every element of an accessor as doubles.
std::vector<double> ReadAccessor(const tinygltf::Model& model, int accessor_index) {
  const tinygltf::Accessor& accessor = model.accessors.at(static_cast<size_t>(accessor_index));
  const tinygltf::BufferView& view = model.bufferViews.at(static_cast<size_t>(accessor.bufferView));
  const std::vector<unsigned char>& bytes = model.buffers.at(static_cast<size_t>(view.buffer)).data;
  const size_t components =
      static_cast<size_t>(tinygltf::GetNumComponentsInType(static_cast<uint32_t>(accessor.type)));
  std::vector<double> values;
  const unsigned char* data = bytes.data() + view.byteOffset + accessor.byteOffset;
  for (size_t i = 0; i < accessor.count * components; ++i) {
    switch (accessor.componentType) {
      case TINYGLTF_COMPONENT_TYPE_FLOAT: {
        float value;
        std::memcpy(&value, data + 4 * i, 4);
        values.push_back(value);
        break;
      }
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
        values.push_back(data[i]);
        break;
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
        uint16_t value;
        std::memcpy(&value, data + 2 * i, 2);
        values.push_back(value);
        break;
      }
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
        uint32_t value;
        std::memcpy(&value, data + 4 * i, 4);
        values.push_back(value);
        break;
      }
      default:
        ADD_FAILURE() << "unexpected component type " << accessor.componentType;
    }
  }
  return values;
}

size_t CountLines(const std::string& text, const std::string& prefix) {
  size_t count = 0;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) count += line.rfind(prefix, 0) == 0;
  return count;
}

TEST(HumanoidFiles, WritesAValidatableReferenceAndVariantFiles) {
  const std::string gltf_path = rigcook::testing::OutputPath("reference.gltf");
  const std::string folder = std::filesystem::path(gltf_path).parent_path().string();
  hp::HumanoidFilesOptions options;
  options.variants = {"tall_thin", "child"};
  std::string error;
  ASSERT_TRUE(hp::WriteHumanoidFiles(options, folder, &error)) << error;

  tinygltf::Model model;
  tinygltf::TinyGLTF loader;
  std::string warning;
  ASSERT_TRUE(loader.LoadASCIIFromFile(&model, &error, &warning, gltf_path)) << error;
  const hp::HumanoidCharacter& reference = DefaultReference();
  ASSERT_EQ(model.meshes.size(), 1u);
  ASSERT_EQ(model.meshes[0].primitives.size(), 1u);
  const tinygltf::Primitive& primitive = model.meshes[0].primitives[0];
  for (const char* attribute : {"POSITION", "NORMAL", "JOINTS_0", "WEIGHTS_0"}) {
    ASSERT_EQ(primitive.attributes.count(attribute), 1u) << attribute;
  }
  const tinygltf::Accessor& positions =
      model.accessors[static_cast<size_t>(primitive.attributes.at("POSITION"))];
  EXPECT_EQ(positions.count, static_cast<size_t>(reference.mesh.V.rows()));
  EXPECT_EQ(positions.minValues.size(), 3u);
  EXPECT_EQ(positions.maxValues.size(), 3u);
  EXPECT_EQ(model.accessors[static_cast<size_t>(primitive.indices)].count,
            static_cast<size_t>(3 * reference.mesh.F.rows()));
  EXPECT_EQ(primitive.material, 0);
  ASSERT_EQ(model.materials.size(), 1u);
  const std::vector<double> weights = ReadAccessor(model, primitive.attributes.at("WEIGHTS_0"));
  for (size_t v = 0; v < weights.size(); v += 4) {
    EXPECT_NEAR(weights[v] + weights[v + 1] + weights[v + 2] + weights[v + 3], 1.0, 1e-6);
  }
  ASSERT_EQ(model.skins.size(), 1u);
  ASSERT_EQ(model.skins[0].joints.size(), static_cast<size_t>(hp::kHumanoidJointCount));
  for (int joint = 0; joint < hp::kHumanoidJointCount; ++joint) {
    EXPECT_EQ(
        model.nodes[static_cast<size_t>(model.skins[0].joints[static_cast<size_t>(joint)])].name,
        hp::HumanoidJointNames()[static_cast<size_t>(joint)]);
  }
  // Clips: names, durations, interpolations, unit quaternion keys.
  ASSERT_EQ(model.animations.size(), 2u);
  std::map<std::string, std::set<std::string>> interpolations;
  std::map<std::string, double> durations;
  for (const tinygltf::Animation& animation : model.animations) {
    for (const tinygltf::AnimationChannel& channel : animation.channels) {
      const tinygltf::AnimationSampler& sampler =
          animation.samplers[static_cast<size_t>(channel.sampler)];
      interpolations[animation.name].insert(sampler.interpolation);
      const std::vector<double> times = ReadAccessor(model, sampler.input);
      durations[animation.name] = std::max(durations[animation.name], times.back());
      if (channel.target_path != "rotation") continue;
      const std::vector<double> values = ReadAccessor(model, sampler.output);
      const size_t stride = sampler.interpolation == "CUBICSPLINE" ? 12 : 4;
      const size_t offset = sampler.interpolation == "CUBICSPLINE" ? 4 : 0;
      for (size_t key = offset; key < values.size(); key += stride) {
        const double norm =
            std::sqrt(values[key] * values[key] + values[key + 1] * values[key + 1] +
                      values[key + 2] * values[key + 2] + values[key + 3] * values[key + 3]);
        EXPECT_NEAR(norm, 1.0, 1e-6) << animation.name;
      }
    }
  }
  EXPECT_EQ(interpolations["walk"], (std::set<std::string>{"LINEAR"}));
  EXPECT_EQ(durations["walk"], 1.0);
  EXPECT_EQ(interpolations["dance"], (std::set<std::string>{"LINEAR", "STEP", "CUBICSPLINE"}));
  EXPECT_EQ(durations["dance"], 2.0);

  // Landmarks files and the variants' OBJ and truth files.
  const Json reference_landmarks =
      Json::parse(rigcook::testing::ReadFileBytes(folder + "/reference.landmarks.json"));
  EXPECT_EQ(reference_landmarks["landmarks"].size(), hp::HumanoidLandmarks().size());
  EXPECT_EQ(reference_landmarks["cuts"], Json(hp::HumanoidCuts()));
  for (const std::string& name : options.variants) {
    const std::string obj = rigcook::testing::ReadFileBytes(folder + "/" + name + ".obj");
    const Json truth =
        Json::parse(rigcook::testing::ReadFileBytes(folder + "/" + name + ".truth.json"));
    const Json landmarks =
        Json::parse(rigcook::testing::ReadFileBytes(folder + "/" + name + ".landmarks.json"));
    const size_t vertex_count = CountLines(obj, "v ");
    EXPECT_EQ(CountLines(obj, "vn "), vertex_count);
    EXPECT_EQ(CountLines(obj, "f "), 2 * vertex_count - 4);
    EXPECT_EQ(truth["map"], name);
    EXPECT_EQ(truth["vertex_weights"].size(), vertex_count);
    EXPECT_EQ(truth["joint_names"], Json(hp::HumanoidJointNames()));
    EXPECT_EQ(truth["joints"].size(), static_cast<size_t>(hp::kHumanoidJointCount));
    EXPECT_GT(truth["height_m"].get<double>(), 1.0);
    for (const Json& row : truth["vertex_weights"]) {
      double sum = 0;
      for (const Json& influence : row) sum += influence[1].get<double>();
      ASSERT_NEAR(sum, 1.0, 1e-12);
      ASSERT_LE(row.size(), 4u);
    }
    EXPECT_EQ(landmarks["landmarks"].size(), hp::HumanoidLandmarks().size());
    const hp::HumanoidCharacter& variant = DefaultVariant(name);
    EXPECT_EQ(obj, hp::HumanoidObjText(variant));
    EXPECT_EQ(truth, Json::parse(hp::HumanoidTruthJson(variant)));
  }
  // Nothing half-written is left behind.
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    EXPECT_EQ(entry.path().string().find(".partial"), std::string::npos) << entry.path();
  }
}

TEST(HumanoidFiles, SameOptionsSameBytes) {
  const std::string first = rigcook::testing::ScratchPath("first");
  const std::string second = rigcook::testing::ScratchPath("second");
  std::string error;
  ASSERT_TRUE(hp::WriteHumanoidFiles({}, first, &error)) << error;
  ASSERT_TRUE(hp::WriteHumanoidFiles({}, second, &error)) << error;
  size_t files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(first)) {
    const std::string name = entry.path().filename().string();
    EXPECT_EQ(rigcook::testing::ReadFileBytes(entry.path().string()),
              rigcook::testing::ReadFileBytes(second + "/" + name))
        << name;
    ++files;
  }
  EXPECT_EQ(files, 2 + 3 * hp::BodyWarpNames().size());
}

TEST(HumanoidFiles, RejectsBadOptionsWithoutWriting) {
  const std::string folder = rigcook::testing::ScratchPath("rejected");
  std::string error;
  hp::HumanoidFilesOptions options;
  options.variants = {"tall_thin", "giant"};
  EXPECT_FALSE(hp::WriteHumanoidFiles(options, folder, &error));
  EXPECT_NE(error.find("'giant'"), std::string::npos) << error;
  options.variants = {};
  options.reference_meshing.cell_size_m = 0.5;
  EXPECT_FALSE(hp::WriteHumanoidFiles(options, folder, &error));
  EXPECT_NE(error.find("reference cell size"), std::string::npos) << error;
  EXPECT_FALSE(std::filesystem::exists(folder));
}

}  // namespace
