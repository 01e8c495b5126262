// Automatic landmarks (humanoid_landmarks.h): on the procedural humanoid's
// rig, on its static variants against their true joints, in other
// orientations, scales and rest poses, and refusals of shapes that are not
// humanoids.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <optional>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "clone_rig.h"
#include "humanoid_landmarks.h"
#include "pose_reference.h"
#include "rig_math.h"
#include "rigcook/file_io.h"
#include "rigcook/pipeline.h"
#include "rigcook/procedural/humanoid.h"
#include "support/humanoid_files.h"
#include "support/test_support.h"

namespace rigcook::clone {
namespace {

// The procedural humanoid's files, written once for the whole suite.
class HumanoidLandmarks : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    procedural::HumanoidFilesOptions files;
    files.variants = {"tall_thin", "heavy", "child", "long_arms", "short_legs"};
    folder_ = &testing::HumanoidFiles("humanoid_landmarks", files);
    ASSERT_FALSE(folder_->empty());
  }

  Scene Read(const std::string& name) {
    StatusOr<Scene> scene = ReadScene(registry_, *folder_ + "/" + name, {}, reporter_);
    EXPECT_TRUE(scene.ok()) << scene.status().message();
    return scene.ok() ? std::move(scene).value() : Scene();
  }
  nlohmann::json Truth(const std::string& variant) {
    StatusOr<std::vector<uint8_t>> bytes = ReadFileBytes(*folder_ + "/" + variant + ".truth.json");
    EXPECT_TRUE(bytes.ok());
    return nlohmann::json::parse(bytes->begin(), bytes->end());
  }

  static const std::string* folder_;
  PluginRegistry registry_ = PluginRegistry::Discover({testing::PluginDirectory()});
  Reporter reporter_;
};
const std::string* HumanoidLandmarks::folder_ = nullptr;

HumanoidJoints JointsNamed(const std::map<std::string, Eigen::Vector3d>& at) {
  HumanoidJoints joints;
  joints.hips = at.at("hips"), joints.spine = at.at("spine"), joints.chest = at.at("chest");
  joints.neck = at.at("neck"), joints.head = at.at("head");
  for (int side = 0; side < 2; ++side) {
    const std::string prefix = side == 0 ? "l_" : "r_";
    joints.shoulder[side] = at.at(prefix + "shoulder"), joints.elbow[side] = at.at(prefix + "elbow");
    joints.wrist[side] = at.at(prefix + "wrist"), joints.upper_leg[side] = at.at(prefix + "hip");
    joints.knee[side] = at.at(prefix + "knee"), joints.ankle[side] = at.at(prefix + "ankle");
  }
  return joints;
}

std::map<std::string, Eigen::Vector3d> TruthJoints(const nlohmann::json& truth) {
  std::map<std::string, Eigen::Vector3d> at;
  for (const auto& [name, p] : truth["joints"].items()) at[name] = Eigen::Vector3d(p[0], p[1], p[2]);
  return at;
}

struct Distances {
  double median = 0, max = 0;
  std::string worst;
};

// Per landmark, % of height.
Distances Compare(const LandmarkSet& placed, const LandmarkSet& truth, double height) {
  std::vector<double> all;
  Distances d;
  for (const Landmark& t : truth.landmarks) {
    const int i = placed.IndexOf(t.name);
    EXPECT_GE(i, 0) << t.name;
    if (i < 0) continue;
    const double distance = 100 * (placed.landmarks[i].position - t.position).norm() / height;
    all.push_back(distance);
    if (distance > d.max) d.max = distance, d.worst = t.name;
  }
  std::sort(all.begin(), all.end());
  d.median = all.empty() ? 0 : all[all.size() / 2];
  return d;
}

// A static scene of one mesh.
Scene StaticScene(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, const std::string& path) {
  Scene scene;
  scene.source.path = path;
  Primitive primitive;
  for (Eigen::Index v = 0; v < V.rows(); ++v) {
    primitive.positions.push_back({static_cast<float>(V(v, 0)), static_cast<float>(V(v, 1)), static_cast<float>(V(v, 2))});
  }
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) primitive.indices.push_back(static_cast<uint32_t>(F(f, k)));
  }
  Mesh mesh;
  mesh.primitives.push_back(std::move(primitive));
  scene.meshes.push_back(std::move(mesh));
  Node node;
  node.mesh = 0;
  scene.nodes.push_back(node);
  scene.roots = {0};
  return scene;
}

void Positions(const Scene& scene, Eigen::MatrixXd* V, Eigen::MatrixXi* F) {
  const Primitive& p = scene.meshes[0].primitives[0];
  V->resize(static_cast<Eigen::Index>(p.vertex_count()), 3);
  for (size_t v = 0; v < p.vertex_count(); ++v) {
    for (int k = 0; k < 3; ++k) (*V)(static_cast<Eigen::Index>(v), k) = p.positions[v][k];
  }
  F->resize(static_cast<Eigen::Index>(p.triangle_count()), 3);
  for (size_t t = 0; t < p.triangle_count(); ++t) {
    for (int k = 0; k < 3; ++k) (*F)(static_cast<Eigen::Index>(t), k) = static_cast<int>(p.indices[3 * t + k]);
  }
}

TEST_F(HumanoidLandmarks, ARiggedCharacterTakesThemFromItsSkeleton) {
  const Scene reference = Read("reference.gltf");
  StatusOr<int> skin = ChooseSkin(reference);
  ASSERT_TRUE(skin.ok());
  StatusOr<PlacedLandmarks> placed = PlaceLandmarks(reference, *skin, nullptr);
  ASSERT_TRUE(placed.ok()) << placed.status().message();
  EXPECT_EQ(placed->landmarks.landmarks.size(), StandardLandmarkNames().size());
  for (size_t i = 0; i < StandardLandmarkNames().size(); ++i) {
    EXPECT_EQ(placed->landmarks.landmarks[i].name, StandardLandmarkNames()[i]);
  }
  ASSERT_EQ(placed->landmarks.cuts.size(), 1u);
  EXPECT_LT((placed->frame.up - Eigen::Vector3d::UnitY()).norm(), 1e-12);
  EXPECT_LT((placed->frame.forward - Eigen::Vector3d::UnitZ()).norm(), 1e-12);
  // The joints found by topology are the named ones: the same landmarks.
  std::map<std::string, Eigen::Vector3d> at;
  const Skin& s = reference.skins[*skin];
  for (size_t j = 0; j < s.joints.size(); ++j) {
    at[reference.nodes[s.joints[j]].name] = ToEigen(s.inverse_bind_matrices[j]).inverse().block<3, 1>(0, 3);
  }
  StatusOr<LandmarkSet> named = PlaceStandardLandmarks(placed->V, placed->F, JointsNamed(at), BodyFrame{},
                                                       kStandardLayerDepth * placed->height, true, "named");
  ASSERT_TRUE(named.ok()) << named.status().message();
  const Distances d = Compare(placed->landmarks, *named, placed->height);
  EXPECT_LT(d.max, 1e-9) << d.worst;
}

// The static variants, with the reference's proportions, against the same
// rules on their true joints. The target is 2% at worst; the figures
// printed are what the benchmark reports.
TEST_F(HumanoidLandmarks, StaticVariantsLieNearTheirTrueLandmarks) {
  const Scene reference = Read("reference.gltf");
  StatusOr<PlacedLandmarks> placed_reference = PlaceLandmarks(reference, *ChooseSkin(reference), nullptr);
  ASSERT_TRUE(placed_reference.ok()) << placed_reference.status().message();
  for (const std::string variant : {"tall_thin", "heavy", "child", "long_arms", "short_legs"}) {
    const Scene target = Read(variant + ".obj");
    StatusOr<PlacedLandmarks> placed = PlaceLandmarks(target, -1, &placed_reference->proportions);
    ASSERT_TRUE(placed.ok()) << variant << ": " << placed.status().message();
    StatusOr<LandmarkSet> truth = PlaceStandardLandmarks(placed->V, placed->F, JointsNamed(TruthJoints(Truth(variant))),
                                                         BodyFrame{}, kStandardLayerDepth * placed->height, true, "truth");
    ASSERT_TRUE(truth.ok()) << truth.status().message();
    const Distances d = Compare(placed->landmarks, *truth, placed->height);
    std::printf("%-10s median %.2f%% max %.2f%% (%s)\n", variant.c_str(), d.median, d.max, d.worst.c_str());
    EXPECT_LE(d.median, 0.5) << variant;
    EXPECT_LE(d.max, 2.0) << variant << ": " << d.worst;
  }
}

// Turned to Z up (and to an oblique axis), and scaled: the same landmarks,
// turned and scaled.
TEST_F(HumanoidLandmarks, AnyOrientationAndScale) {
  const Scene reference = Read("reference.gltf");
  StatusOr<PlacedLandmarks> placed_reference = PlaceLandmarks(reference, *ChooseSkin(reference), nullptr);
  ASSERT_TRUE(placed_reference.ok());
  const Scene target = Read("heavy.obj");
  StatusOr<PlacedLandmarks> upright = PlaceLandmarks(target, -1, &placed_reference->proportions);
  ASSERT_TRUE(upright.ok()) << upright.status().message();
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  Positions(target, &V, &F);
  struct Turn {
    const char* name;
    Eigen::Matrix3d rotation;
    double scale;
    double tolerance;  // % of height
  };
  const Turn turns[] = {
      {"Z up, centimetres", Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix(), 100, 0.05},
      {"facing -X, inches", Eigen::AngleAxisd(-M_PI / 2, Eigen::Vector3d::UnitY()).toRotationMatrix(), 39.37, 0.05},
      {"oblique, half size",
       Eigen::AngleAxisd(0.6, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix(), 0.5, 1.0},
  };
  for (const Turn& turn : turns) {
    const Eigen::MatrixXd turned = (turn.scale * (turn.rotation * V.transpose())).transpose();
    StatusOr<PlacedLandmarks> placed = PlaceLandmarks(StaticScene(turned, F, "turned.obj"), -1, &placed_reference->proportions);
    ASSERT_TRUE(placed.ok()) << turn.name << ": " << placed.status().message();
    EXPECT_NEAR(placed->height, turn.scale * upright->height, 0.01 * turn.scale * upright->height) << turn.name;
    LandmarkSet expected = upright->landmarks;
    for (Landmark& landmark : expected.landmarks) landmark.position = turn.scale * (turn.rotation * landmark.position);
    const Distances d = Compare(placed->landmarks, expected, placed->height);
    EXPECT_LE(d.max, turn.tolerance) << turn.name << ": " << d.worst;
  }
}

// The reference posed by its own skin weights: arms lowered (A-pose and arms
// down), against its posed true joints.
TEST_F(HumanoidLandmarks, OtherRestPoses) {
  const Scene reference = Read("reference.gltf");
  StatusOr<PlacedLandmarks> placed_reference = PlaceLandmarks(reference, *ChooseSkin(reference), nullptr);
  ASSERT_TRUE(placed_reference.ok());
  const SkeletonBind skeleton = SkeletonBind::Of(reference, 0);
  Eigen::MatrixXi F;
  Eigen::MatrixXd unused;
  Positions(reference, &unused, &F);
  auto joint_named = [&](const std::string& name) {
    const std::vector<int>& joints = reference.skins[0].joints;
    for (size_t j = 0; j < joints.size(); ++j) {
      if (reference.nodes[joints[j]].name == name) return static_cast<int>(j);
    }
    ADD_FAILURE() << "no joint " << name;
    return 0;
  };
  for (const double degrees : {45.0, 75.0}) {
    // Each arm turns down about its shoulder, about the facing axis, and the
    // body is skinned so.
    JointRotations pose(skeleton.bind.size(), Eigen::Matrix3d::Identity());
    for (int side = 0; side < 2; ++side) {
      const int j = joint_named(side == 0 ? "l_shoulder" : "r_shoulder");
      const double angle = (side == 0 ? -1 : 1) * degrees * M_PI / 180;
      pose[j] = TurnedInBindSpace(pose[j], PosedBind(skeleton, pose)[j],
                                  Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()).toRotationMatrix());
    }
    const std::vector<Eigen::Matrix4d> posed_bind = PosedBind(skeleton, pose);
    std::map<std::string, Eigen::Vector3d> posed;
    for (size_t j = 0; j < posed_bind.size(); ++j) {
      posed[reference.nodes[reference.skins[0].joints[j]].name] = posed_bind[j].block<3, 1>(0, 3);
    }
    const Scene posed_scene = PoseScene(reference, 0, skeleton, pose);
    const Primitive& body = posed_scene.meshes[0].primitives[0];
    Eigen::MatrixXd V(static_cast<Eigen::Index>(body.vertex_count()), 3);
    for (size_t v = 0; v < body.vertex_count(); ++v) {
      V.row(static_cast<Eigen::Index>(v)) << body.positions[v][0], body.positions[v][1], body.positions[v][2];
    }
    const Scene target = StaticScene(V, F, "posed.obj");
    StatusOr<PlacedLandmarks> placed = PlaceLandmarks(target, -1, &placed_reference->proportions);
    ASSERT_TRUE(placed.ok()) << degrees << ": " << placed.status().message();
    StatusOr<LandmarkSet> truth = PlaceStandardLandmarks(placed->V, placed->F, JointsNamed(posed), BodyFrame{},
                                                         kStandardLayerDepth * placed->height, true, "truth");
    ASSERT_TRUE(truth.ok()) << truth.status().message();
    const Distances d = Compare(placed->landmarks, *truth, placed->height);
    std::printf("arms %2.0f degrees down: median %.2f%% max %.2f%% (%s)\n", degrees, d.median, d.max, d.worst.c_str());
    EXPECT_LE(d.median, 1.0) << degrees;
    EXPECT_LE(d.max, 4.0) << degrees << ": " << d.worst;
  }
}

// Arms 60 degrees down and elbows bent 30 degrees forward, placed with the
// typical proportions (not the reference's own): the shape's estimate of the
// trunk and elbows errs by up to 5 % of the height. Placed again on the
// skeleton a clone transfers (PlaceOnClone, as a zero-touch clone does), the
// worst landmark is less than half as far off.
TEST_F(HumanoidLandmarks, PlacedAgainOnTheClonesSkeleton) {
  const Scene reference = Read("reference.gltf");
  StatusOr<PlacedLandmarks> placed_reference = PlaceLandmarks(reference, *ChooseSkin(reference), nullptr);
  ASSERT_TRUE(placed_reference.ok());
  const SkeletonBind skeleton = SkeletonBind::Of(reference, 0);
  const std::vector<int>& skin_joints = reference.skins[0].joints;
  auto joint_named = [&](const std::string& name) {
    for (size_t j = 0; j < skin_joints.size(); ++j) {
      if (reference.nodes[skin_joints[j]].name == name) return static_cast<int>(j);
    }
    ADD_FAILURE() << "no joint " << name;
    return 0;
  };
  JointRotations pose(skeleton.bind.size(), Eigen::Matrix3d::Identity());
  for (int side = 0; side < 2; ++side) {
    const std::string prefix = side == 0 ? "l_" : "r_";
    const int shoulder = joint_named(prefix + "shoulder"), elbow = joint_named(prefix + "elbow");
    const int wrist = joint_named(prefix + "wrist");
    pose[shoulder] = TurnedInBindSpace(pose[shoulder], PosedBind(skeleton, pose)[shoulder],
                                       Eigen::AngleAxisd((side == 0 ? -1 : 1) * M_PI / 3, Eigen::Vector3d::UnitZ()).toRotationMatrix());
    // Forward about the axis across the forearm and the facing direction (+Z).
    const std::vector<Eigen::Matrix4d> bind = PosedBind(skeleton, pose);
    const Eigen::Vector3d forearm = bind[wrist].block<3, 1>(0, 3) - bind[elbow].block<3, 1>(0, 3);
    const Eigen::Vector3d axis = forearm.cross(Eigen::Vector3d::UnitZ()).normalized();
    pose[elbow] = TurnedInBindSpace(pose[elbow], bind[elbow], Eigen::AngleAxisd(M_PI / 6, axis).toRotationMatrix());
  }
  const std::vector<Eigen::Matrix4d> posed_bind = PosedBind(skeleton, pose);
  std::map<std::string, Eigen::Vector3d> posed;
  for (size_t j = 0; j < posed_bind.size(); ++j) posed[reference.nodes[skin_joints[j]].name] = posed_bind[j].block<3, 1>(0, 3);
  const Scene posed_scene = PoseScene(reference, 0, skeleton, pose);
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  Positions(posed_scene, &V, &F);
  const Scene target = StaticScene(V, F, "bent_arms.obj");
  StatusOr<PlacedLandmarks> placed = PlaceLandmarks(target, -1, nullptr);
  ASSERT_TRUE(placed.ok()) << placed.status().message();
  StatusOr<LandmarkSet> truth = PlaceStandardLandmarks(placed->V, placed->F, JointsNamed(posed), BodyFrame{},
                                                       kStandardLayerDepth * placed->height, true, "truth");
  ASSERT_TRUE(truth.ok()) << truth.status().message();
  const Distances from_shape = Compare(placed->landmarks, *truth, placed->height);

  plugin::Host host(nullptr);
  StatusOr<Scene> cloned = CloneRig(reference, target, placed_reference->landmarks, placed->landmarks, CloneOptions{}, host,
                                    nullptr, nullptr);
  ASSERT_TRUE(cloned.ok()) << cloned.status().message();
  StatusOr<LandmarkSet> again = PlaceOnClone(*cloned, nullptr, placed_reference->landmarks, "bent_arms.obj");
  ASSERT_TRUE(again.ok()) << again.status().message();
  EXPECT_EQ(again->file, "bent_arms.obj");
  EXPECT_EQ(again->landmarks.size(), placed->landmarks.landmarks.size());
  EXPECT_EQ(again->cuts, placed->landmarks.cuts);
  const Distances on_clone = Compare(*again, *truth, placed->height);
  std::printf("bent arms: from the shape median %.2f%% max %.2f%% (%s); on the clone median %.2f%% max %.2f%% (%s)\n",
              from_shape.median, from_shape.max, from_shape.worst.c_str(), on_clone.median, on_clone.max,
              on_clone.worst.c_str());
  EXPECT_GT(from_shape.max, 2.0) << "the case no longer tests what the shape alone misses";
  EXPECT_LT(on_clone.max, 0.5 * from_shape.max) << on_clone.worst;
  EXPECT_LT(on_clone.median, 0.75 * from_shape.median);
}

// Closed boxes: a grid of n by n quads on each face of [lo, hi].
void AddBox(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, int n, std::vector<Eigen::Vector3d>* V,
            std::vector<Eigen::Vector3i>* F) {
  for (int axis = 0; axis < 3; ++axis) {
    for (int high = 0; high < 2; ++high) {
      const int u = (axis + 1) % 3, w = (axis + 2) % 3;
      const int base = static_cast<int>(V->size());
      for (int i = 0; i <= n; ++i) {
        for (int j = 0; j <= n; ++j) {
          Eigen::Vector3d p;
          p[axis] = high ? hi[axis] : lo[axis];
          p[u] = lo[u] + (hi[u] - lo[u]) * i / n;
          p[w] = lo[w] + (hi[w] - lo[w]) * j / n;
          V->push_back(p);
        }
      }
      for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) {
          const int a = base + i * (n + 1) + j, b = a + (n + 1), c = b + 1, d = a + 1;
          // Counter-clockwise seen from outside: (u, w) is right-handed with the axis.
          if (high) {
            F->push_back({a, b, c}), F->push_back({a, c, d});
          } else {
            F->push_back({a, c, b}), F->push_back({a, d, c});
          }
        }
      }
    }
  }
}

Scene SceneOf(const std::vector<Eigen::Vector3d>& points, const std::vector<Eigen::Vector3i>& faces, const std::string& path) {
  Eigen::MatrixXd V(static_cast<Eigen::Index>(points.size()), 3);
  for (size_t i = 0; i < points.size(); ++i) V.row(static_cast<Eigen::Index>(i)) = points[i].transpose();
  Eigen::MatrixXi F(static_cast<Eigen::Index>(faces.size()), 3);
  for (size_t i = 0; i < faces.size(); ++i) F.row(static_cast<Eigen::Index>(i)) = faces[i].transpose();
  return StaticScene(V, F, path);
}

TEST(HumanoidLandmarksRefusal, ShapesThatAreNotHumanoidsNeedLandmarks) {
  std::map<std::string, Scene> shapes;
  {
    std::vector<Eigen::Vector3d> V;
    std::vector<Eigen::Vector3i> F;
    AddBox({0, 0, 0}, {1, 1, 1}, 12, &V, &F);
    shapes["box.obj"] = SceneOf(V, F, "box.obj");
  }
  {
    // A can: a closed cylinder, 0.12 across and 0.2 high.
    std::vector<Eigen::Vector3d> V;
    std::vector<Eigen::Vector3i> F;
    const int around = 48, up = 20;
    for (int j = 0; j <= up; ++j) {
      for (int i = 0; i < around; ++i) {
        const double a = 2 * M_PI * i / around;
        V.push_back({0.06 * std::cos(a), 0.2 * j / up, 0.06 * std::sin(a)});
      }
    }
    for (int j = 0; j < up; ++j) {
      for (int i = 0; i < around; ++i) {
        const int a = j * around + i, b = j * around + (i + 1) % around, c = a + around, d = b + around;
        F.push_back({a, c, d}), F.push_back({a, d, b});
      }
    }
    const int bottom = static_cast<int>(V.size()), top = bottom + 1;
    V.push_back({0, 0, 0});
    V.push_back({0, 0.2, 0});
    for (int i = 0; i < around; ++i) {
      F.push_back({bottom, i, (i + 1) % around});
      F.push_back({top, up * around + (i + 1) % around, up * around + i});
    }
    shapes["can.obj"] = SceneOf(V, F, "can.obj");
  }
  {
    // A quadruped: a long body on four legs, a head and a tail, in boxes.
    std::vector<Eigen::Vector3d> V;
    std::vector<Eigen::Vector3i> F;
    AddBox({-0.15, 0.5, -0.5}, {0.15, 0.8, 0.5}, 8, &V, &F);  // body along Z
    for (double x : {-0.1, 0.1}) {
      for (double z : {-0.4, 0.4}) AddBox({x - 0.05, 0, z - 0.05}, {x + 0.05, 0.52, z + 0.05}, 6, &V, &F);
    }
    AddBox({-0.1, 0.7, 0.45}, {0.1, 0.95, 0.75}, 6, &V, &F);   // head, raised in front
    AddBox({-0.03, 0.7, -0.85}, {0.03, 0.76, -0.48}, 6, &V, &F);  // tail
    shapes["quadruped.obj"] = SceneOf(V, F, "quadruped.obj");
  }
  for (const auto& [name, scene] : shapes) {
    StatusOr<PlacedLandmarks> placed = PlaceLandmarks(scene, -1, nullptr);
    ASSERT_FALSE(placed.ok()) << name << " was taken for a humanoid";
    std::printf("%s\n", placed.status().message().c_str());
    EXPECT_NE(placed.status().message().find(name), std::string::npos) << placed.status().message();
    EXPECT_NE(placed.status().message().find("needs a landmarks file"), std::string::npos) << placed.status().message();
  }
}

TEST_F(HumanoidLandmarks, LandmarksFilesRoundTrip) {
  const Scene reference = Read("reference.gltf");
  StatusOr<PlacedLandmarks> placed = PlaceLandmarks(reference, *ChooseSkin(reference), nullptr);
  ASSERT_TRUE(placed.ok());
  StatusOr<LandmarkSet> parsed = ParseLandmarks(LandmarksJson(placed->landmarks), "round.json");
  ASSERT_TRUE(parsed.ok()) << parsed.status().message();
  ASSERT_EQ(parsed->landmarks.size(), placed->landmarks.landmarks.size());
  for (size_t i = 0; i < parsed->landmarks.size(); ++i) {
    EXPECT_EQ(parsed->landmarks[i].name, placed->landmarks.landmarks[i].name);
    EXPECT_LT((parsed->landmarks[i].position - placed->landmarks.landmarks[i].position).norm(), 1e-7);
  }
  EXPECT_EQ(parsed->cuts, placed->landmarks.cuts);
}

}  // namespace
}  // namespace rigcook::clone

namespace rigcook::clone {
namespace {

// Rigged models of Debian's assimp-testmodels, read through the Assimp reader:
// BCN_Epileptic.X, a man in three pieces whose legs hang from a pelvis joint
// below the root, gets its landmarks from its skeleton; Testwuson.X, a bison,
// huesitos.fbx, a bent cylinder, and RiggedSimple are refused.
TEST(HumanoidLandmarksCollection, RiggedModelsOfOtherTools) {
  const std::string folder = "/usr/share/assimp/models";
  if (!std::filesystem::exists(folder + "/X/BCN_Epileptic.X")) GTEST_SKIP() << "assimp-testmodels is not installed";
  PluginRegistry registry = PluginRegistry::Discover({testing::PluginDirectory()});
  Reporter reporter;
  auto place = [&](const std::string& path) -> StatusOr<PlacedLandmarks> {
    RIGCOOK_ASSIGN_OR_RETURN(Scene scene, ReadScene(registry, path, {}, reporter));
    RIGCOOK_ASSIGN_OR_RETURN(const int skin, ChooseSkin(scene));
    return PlaceLandmarks(scene, skin, nullptr);
  };
  StatusOr<PlacedLandmarks> man = place(folder + "/X/BCN_Epileptic.X");
  ASSERT_TRUE(man.ok()) << man.status().message();
  EXPECT_EQ(man->landmarks.landmarks.size(), StandardLandmarkNames().size());
  // Its head top is the highest landmark and its toes the lowest ones, along its own up axis.
  const auto height_of = [&](const std::string& name) {
    return man->landmarks.landmarks[static_cast<size_t>(man->landmarks.IndexOf(name))].position.dot(man->frame.up);
  };
  for (const Landmark& landmark : man->landmarks.landmarks) {
    EXPECT_LE(landmark.position.dot(man->frame.up), height_of("head_top") + 1e-9) << landmark.name;
  }
  EXPECT_LT(height_of("l_toe"), height_of("l_knee_cap"));
  EXPECT_LT(height_of("l_knee_cap"), height_of("crotch"));
  EXPECT_LT(height_of("crotch"), height_of("navel"));
  EXPECT_LT(height_of("navel"), height_of("chin"));
  for (const std::string refused : {"/X/Testwuson.X", "/FBX/huesitos.fbx"}) {
    StatusOr<PlacedLandmarks> placed = place(folder + refused);
    EXPECT_FALSE(placed.ok()) << refused << " was taken for a humanoid";
  }
  if (const std::optional<std::string> simple = testing::SharedAsset("khronos/rigged_simple.gltf")) {
    EXPECT_FALSE(place(*simple).ok()) << "RiggedSimple was taken for a humanoid";
  }
}

}  // namespace
}  // namespace rigcook::clone
