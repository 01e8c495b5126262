// The reference posed like the target: a pose fitted to landmarks comes back
// as it was made, the posed scene is a consistent rig bound in that pose, and
// a target in another pose clones with its arms and legs where they are.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "character_surface.h"
#include "clone_rig.h"
#include "pose_reference.h"
#include "rig_math.h"
#include "rigcook/pipeline.h"
#include "rigcook/procedural/humanoid.h"
#include "rigcook/scene_evaluation.h"
#include "support/humanoid_files.h"
#include "support/recording_host.h"
#include "support/test_support.h"
#include "transfer_weights.h"

namespace rigcook::clone {
namespace {

using nlohmann::json;

// The node drawing the skinned mesh (-1 when none).
int SkinnedNode(const Scene& scene) {
  int found = -1;
  for (size_t n = 0; n < scene.nodes.size(); ++n) {
    if (scene.nodes[n].skin == 0) found = static_cast<int>(n);
  }
  return found;
}

// The procedural reference (Y up, facing +Z, its left on +X), its landmarks,
// its skeleton at bind and each landmark's influences (as ChoosePose finds them).
struct Humanoid {
  Scene scene;
  LandmarkSet landmarks;
  SkeletonBind skeleton;
  Eigen::MatrixXd points;  // the landmarks, bind space
  std::vector<Influences> influences;

  bool Read() {
    procedural::HumanoidFilesOptions files;
    files.reference_meshing.cell_size_m = 0.025;
    files.variants = {};
    const std::string& folder = testing::HumanoidFiles("posed_humanoid", files);
    if (folder.empty()) return false;
    PluginRegistry registry = PluginRegistry::Discover({testing::PluginDirectory()});
    Reporter reporter;
    StatusOr<Scene> read = ReadScene(registry, folder + "/reference.gltf", {}, reporter);
    StatusOr<LandmarkSet> marks = ReadLandmarks(folder + "/reference.landmarks.json");
    EXPECT_TRUE(read.ok() && marks.ok());
    if (!read.ok() || !marks.ok()) return false;
    scene = std::move(read).value();
    landmarks = std::move(marks).value();
    skeleton = SkeletonBind::Of(scene, 0);
    plugin::Host host(nullptr);
    const CharacterSurface surface = *ReferenceSurface(scene, 0, host);
    points.resize(static_cast<Eigen::Index>(landmarks.landmarks.size()), 3);
    for (size_t i = 0; i < landmarks.landmarks.size(); ++i) {
      points.row(static_cast<Eigen::Index>(i)) = landmarks.landmarks[i].position.transpose();
    }
    std::vector<int> nearest;
    influences = InfluencesAtClosestPoints(points, surface.V, surface.F, ReferenceInfluences(scene, surface), &nearest);
    return true;
  }

  // Bind space -> world, read off the root joint at rest.
  Eigen::Matrix4d BindToWorld() const {
    const Skin& skin = scene.skins[0];
    const int root = skeleton.order[0];
    return ToEigen(ComputeWorldMatrices(scene)[skin.joints[root]]) * ToEigen(skin.inverse_bind_matrices[root]);
  }

  // The landmarks skinned by `skinning`, then placed by `placement`.
  Eigen::MatrixXd PosedLandmarks(const std::vector<Eigen::Matrix4d>& skinning, const Eigen::Matrix4d& placement) const {
    Eigen::MatrixXd posed(points.rows(), 3);
    for (Eigen::Index i = 0; i < points.rows(); ++i) {
      const Eigen::Vector3d p = SkinPoint(skinning, influences[static_cast<size_t>(i)], points.row(i).transpose());
      posed.row(i) = (placement * p.homogeneous()).head<3>().transpose();
    }
    return posed;
  }

  int Joint(const std::string& name) const {
    const Skin& skin = scene.skins[0];
    for (size_t j = 0; j < skin.joints.size(); ++j) {
      if (scene.nodes[skin.joints[j]].name == name) return static_cast<int>(j);
    }
    ADD_FAILURE() << "no joint " << name;
    return 0;
  }
};

// A pose given as world-space turns (axis, degrees) of named joints, applied
// parents first, as a person would pose a character in a DCC tool.
JointRotations PoseOf(const Humanoid& humanoid, const std::map<std::string, std::pair<Eigen::Vector3d, double>>& turns) {
  const SkeletonBind& skeleton = humanoid.skeleton;
  JointRotations pose(skeleton.bind.size(), Eigen::Matrix3d::Identity());
  for (int j : skeleton.order) {
    const std::string& name = humanoid.scene.nodes[humanoid.scene.skins[0].joints[j]].name;
    const auto found = turns.find(name);
    if (found == turns.end()) continue;
    const Eigen::Matrix3d world_turn(Eigen::AngleAxisd(found->second.second * M_PI / 180, found->second.first.normalized()));
    pose[j] = TurnedInBindSpace(pose[j], PosedBind(skeleton, pose)[j], world_turn);
  }
  return pose;
}

double AngleBetween(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) { return RotationDegrees(a.transpose() * b); }

// Arms lowered, a leg lifted and its knee bent: joints the benchmark layout's
// landmarks fix (an elbow landmark on each upper arm, knee, ankle, heel and toe
// landmarks on each leg). A forearm has one landmark beyond the elbow, the
// wrist and the hand: its bend is shared among the three by the prior.
const std::map<std::string, std::pair<Eigen::Vector3d, double>>& ArmsDownBentKnee() {
  static const std::map<std::string, std::pair<Eigen::Vector3d, double>> turns = {
      {"l_shoulder", {Eigen::Vector3d::UnitZ(), -50}},  // the left arm (along +X) lowered
      {"r_shoulder", {Eigen::Vector3d::UnitZ(), 40}},
      {"l_hip", {Eigen::Vector3d::UnitX(), -20}},       // the thigh forward
      {"l_knee", {Eigen::Vector3d::UnitX(), 35}},       // the shin back
  };
  return turns;
}

TEST(PoseReference, FitsAKnownPoseFromLandmarksWhateverTheTargetsPlaceAndScale) {
  Humanoid humanoid;
  ASSERT_TRUE(humanoid.Read());
  const SkeletonBind& skeleton = humanoid.skeleton;
  const JointRotations truth = PoseOf(humanoid, ArmsDownBentKnee());
  // The posed landmarks in another frame: turned, scaled, moved.
  Eigen::Matrix4d placement = Eigen::Matrix4d::Identity();
  placement.topLeftCorner<3, 3>() = 1.7 * Eigen::AngleAxisd(0.7, Eigen::Vector3d(0.2, 1, 0.1).normalized()).toRotationMatrix();
  placement.topRightCorner<3, 1>() = Eigen::Vector3d(3, -1, 2);
  const Eigen::MatrixXd target = humanoid.PosedLandmarks(SkinningMatrices(skeleton, truth), placement);
  const PoseFit fit = FitPoseToLandmarks(skeleton, humanoid.points, humanoid.influences, target);
  EXPECT_LT(fit.posed_residual, 0.1 * fit.rest_residual);
  // Each posed bone (joint to child joint) points where the truth's does; and
  // the whole turn of each joint, twist included, for the record.
  const std::vector<Eigen::Matrix4d> fitted_bind = PosedBind(skeleton, fit.pose), true_bind = PosedBind(skeleton, truth);
  double worst = 0, worst_turn = 0;
  std::string worst_name;
  for (size_t k = 0; k < skeleton.bind.size(); ++k) {
    const int j = skeleton.parent[k];
    if (j < 0) continue;
    const Eigen::Vector3d fitted = fitted_bind[k].block<3, 1>(0, 3) - fitted_bind[j].block<3, 1>(0, 3);
    const Eigen::Vector3d expected = true_bind[k].block<3, 1>(0, 3) - true_bind[j].block<3, 1>(0, 3);
    if (expected.norm() < 1e-6) continue;
    const double error = std::acos(std::clamp(fitted.normalized().dot(expected.normalized()), -1.0, 1.0)) * 180 / M_PI;
    const std::string name = humanoid.scene.nodes[humanoid.scene.skins[0].joints[j]].name;
    if (error > worst) worst = error, worst_name = name;
  }
  for (const auto& [name, turn_of_joint] : ArmsDownBentKnee()) {
    worst_turn = std::max(worst_turn, AngleBetween(fit.pose[humanoid.Joint(name)], truth[humanoid.Joint(name)]));
  }
  EXPECT_LT(worst, 3.0) << worst_name;
  std::printf("pose fit: worst bone %.2f deg off (%s), worst whole turn %.2f deg off, misfit %.2g -> %.2g, %d sweeps\n",
              worst, worst_name.c_str(), worst_turn, fit.rest_residual, fit.posed_residual, fit.sweeps);
}

// The surface term only pulls a fit away from the landmarks: with it, the
// landmarks fit no better than by themselves. ChoosePose relies on this to
// skip the surface fit for a pose the landmarks alone cannot make fit well
// enough. The target: the posed reference made 1.25x wider, its landmarks
// moved by up to 1 cm, so that neither fit is exact.
TEST(PoseReference, TheSurfaceTermFitsTheLandmarksNoBetter) {
  Humanoid humanoid;
  ASSERT_TRUE(humanoid.Read());
  const SkeletonBind& skeleton = humanoid.skeleton;
  const JointRotations truth = PoseOf(humanoid, ArmsDownBentKnee());
  plugin::Host host(nullptr);
  const CharacterSurface rest = *ReferenceSurface(humanoid.scene, 0, host);
  const std::vector<Influences> rest_influences = ReferenceInfluences(humanoid.scene, rest);
  const Scene posed = PoseScene(humanoid.scene, 0, skeleton, truth);
  CharacterSurface target = *ReferenceSurface(posed, 0, host);
  Eigen::Matrix4d widened = Eigen::Matrix4d::Identity();
  widened(0, 0) = 1.25;
  for (Eigen::Index v = 0; v < target.V.rows(); ++v) {
    target.V.row(v) = (widened * target.V.row(v).transpose().homogeneous()).head<3>().transpose();
  }
  Eigen::MatrixXd landmarks = humanoid.PosedLandmarks(SkinningMatrices(skeleton, truth), widened);
  for (Eigen::Index i = 0; i < landmarks.rows(); ++i) {
    landmarks.row(i) += 0.01 * Eigen::RowVector3d(std::sin(3.0 * i), std::cos(5.0 * i), std::sin(7.0 * i + 1));
  }
  const SurfaceClosestPoints target_closest(target.V, target.F, target.fill_face_begin);
  PoseSurfaces surfaces;
  surfaces.reference_V = &rest.V;
  surfaces.reference_influences = &rest_influences;
  surfaces.target = &target_closest;
  const PoseFit alone = FitPoseToLandmarks(skeleton, humanoid.points, humanoid.influences, landmarks);
  const PoseFit with_surface = FitPoseToLandmarks(skeleton, humanoid.points, humanoid.influences, landmarks, PoseFitOptions{},
                                                  &surfaces);
  std::printf("landmark misfit: at rest %.4g, fitted alone %.4g, with the surface %.4g\n", alone.rest_residual,
              alone.posed_residual, with_surface.posed_residual);
  EXPECT_LT(alone.posed_residual, 0.5 * alone.rest_residual);
  EXPECT_GE(with_surface.posed_residual, alone.posed_residual * (1 - 1e-6));
}

TEST(PoseReference, TheRestPoseFitsAsRest) {
  Humanoid humanoid;
  ASSERT_TRUE(humanoid.Read());
  const PoseFit fit = FitPoseToLandmarks(humanoid.skeleton, humanoid.points, humanoid.influences, 0.5 * humanoid.points);
  for (double degrees : PoseDegrees(fit.pose)) EXPECT_LT(degrees, 0.1);
}

TEST(PoseReference, ThePosedSceneIsARigBoundInThePose) {
  Humanoid humanoid;
  ASSERT_TRUE(humanoid.Read());
  const Scene posed = PoseScene(humanoid.scene, 0, humanoid.skeleton, PoseOf(humanoid, ArmsDownBentKnee()));
  ASSERT_TRUE(posed.Validate().ok());
  // At rest the posed scene's skin is the identity on its (posed) mesh...
  const int mesh_node = SkinnedNode(posed);
  ASSERT_GE(mesh_node, 0);
  const std::vector<Float3> at_rest = SkinPositions(posed, mesh_node, 0, ComputeWorldMatrices(posed));
  const std::vector<Float3> original_at_rest = SkinPositions(humanoid.scene, mesh_node, 0, ComputeWorldMatrices(humanoid.scene));
  const std::vector<Float3> original_posed = [&] {
    // ...and equals the original skinned into the pose by its node rotations.
    Scene turned = humanoid.scene;
    for (size_t j = 0; j < turned.skins[0].joints.size(); ++j) turned.nodes[turned.skins[0].joints[j]].rotation = posed.nodes[posed.skins[0].joints[j]].rotation;
    return SkinPositions(turned, mesh_node, 0, ComputeWorldMatrices(turned));
  }();
  double worst = 0, moved = 0;
  for (size_t v = 0; v < at_rest.size(); ++v) {
    for (int k = 0; k < 3; ++k) {
      worst = std::max(worst, std::fabs(double(at_rest[v][k]) - original_posed[v][k]));
      moved = std::max(moved, std::fabs(double(at_rest[v][k]) - original_at_rest[v][k]));
    }
  }
  EXPECT_LT(worst, 1e-4);
  EXPECT_GT(moved, 0.1);  // the arm did move
  // Clips are kept: the posed rig plays them as the original does.
  ASSERT_FALSE(humanoid.scene.animations.empty());
  const Animation& clip = humanoid.scene.animations[0];
  const std::vector<Float3> original_playing = SkinPositions(humanoid.scene, mesh_node, 0, PoseWorldMatrices(humanoid.scene, &clip, 0.4f));
  const std::vector<Float3> posed_playing = SkinPositions(posed, mesh_node, 0, PoseWorldMatrices(posed, &posed.animations[0], 0.4f));
  // Exactly so where one joint carries a vertex; where several blend, posing
  // by linear blend skinning and binding there is not undone by playing (the
  // blend of the blends), the same as for any rig bound in that pose.
  const Primitive& body = humanoid.scene.meshes[humanoid.scene.nodes[mesh_node].mesh].primitives[0];
  double playing = 0;
  int rigid = 0;
  for (size_t v = 0; v < posed_playing.size(); ++v) {
    if (*std::max_element(body.weights[v].begin(), body.weights[v].end()) < 0.999f) continue;
    ++rigid;
    for (int k = 0; k < 3; ++k) playing = std::max(playing, std::fabs(double(posed_playing[v][k]) - original_playing[v][k]));
  }
  EXPECT_GT(rigid, 100);
  EXPECT_LT(playing, 1e-4);
}

TEST(PoseReference, AClipsPoseIsRecovered) {
  Humanoid humanoid;
  ASSERT_TRUE(humanoid.Read());
  const SkeletonBind& skeleton = humanoid.skeleton;
  ASSERT_FALSE(humanoid.scene.animations.empty());
  const JointRotations pose = PoseOfClip(humanoid.scene, 0, skeleton, humanoid.scene.animations[0], 0.3f);
  // Posed by it, the bind skeleton's joints sit where the clip puts them
  // relative to the root.
  const std::vector<Eigen::Matrix4d> bind = PosedBind(skeleton, pose);
  const std::vector<Matrix4> world = PoseWorldMatrices(humanoid.scene, &humanoid.scene.animations[0], 0.3f);
  const Skin& skin = humanoid.scene.skins[0];
  const int root = skeleton.order[0];
  const Eigen::Matrix4d bind_to_world = humanoid.BindToWorld();
  const Eigen::Matrix3d root_turn = Orthonormalize((bind_to_world.inverse() * ToEigen(world[skin.joints[root]])).topLeftCorner<3, 3>()) *
                                    Orthonormalize(bind[root].topLeftCorner<3, 3>()).transpose();
  double worst = 0;
  for (size_t j = 0; j < skin.joints.size(); ++j) {
    const Eigen::Vector3d in_clip = (bind_to_world.inverse() * ToEigen(world[skin.joints[j]])).block<3, 1>(0, 3) -
                                    (bind_to_world.inverse() * ToEigen(world[skin.joints[root]])).block<3, 1>(0, 3);
    const Eigen::Vector3d posed = root_turn * (bind[j].block<3, 1>(0, 3) - bind[root].block<3, 1>(0, 3));
    worst = std::max(worst, (in_clip - posed).norm());
  }
  EXPECT_LT(worst, 1e-3);
}

// The whole clone onto the reference's own body in another pose (arms
// lowered, a leg lifted with its knee bent), exported static in world space:
// with the pose estimated (each joint within 3 degrees), the output is bound
// in the target's pose (its joints where the posed skeleton's are) and its
// clips play close to the reference posed so.
// How the pose is found: with the landmark fit asked for, by default (the
// rest-pose clone's bones show it, then the landmark fit is tried), and by the
// bones alone (the landmark fit refused by an unreachable gain), and by default
// with the pose searched for on the target (3,610 vertices) simplified to 1,000, whatever its size.
struct PoseSearch {
  const char* name;
  bool estimate_pose;
  double min_pose_gain;
  const char* expected_source;  // a prefix of the report's reference_pose.source
  int pose_pass_vertices = CloneOptions().pose_pass_vertices;
  int pose_search_min_vertices = CloneOptions().pose_search_min_vertices;
  bool search_from_landmarks = CloneOptions().pose_search_from_landmarks;
};

class PosedTarget : public ::testing::TestWithParam<PoseSearch> {};

INSTANTIATE_TEST_SUITE_P(PoseReference, PosedTarget,
                         ::testing::Values(PoseSearch{"LandmarkFit", true, 15, "fitted to the landmarks"},
                                           PoseSearch{"Default", false, 15, ""},
                                           PoseSearch{"ClonedBones", false, 1e9, "along the cloned bones"},
                                           PoseSearch{"SimplifiedSearch", false, 15, "", 1000, 0},
                                           PoseSearch{"SimplifiedSearchAfterFirstClone", false, 15, "", 1000, 0, false}),
                         [](const ::testing::TestParamInfo<PoseSearch>& param) { return std::string(param.param.name); });

// The target: `posed` (the reference posed by `pose`) as a static body in
// world space, and its landmarks posed with it.
void StaticTarget(const Humanoid& humanoid, const Scene& posed, const JointRotations& pose, Scene* target,
                  LandmarkSet* landmarks) {
  const Eigen::Matrix4d bind_to_world = humanoid.BindToWorld();
  Primitive body = posed.meshes[posed.nodes[SkinnedNode(posed)].mesh].primitives[0];
  body.joints.clear();
  body.weights.clear();
  for (Float3& p : body.positions) {
    const Eigen::Vector3d world = (bind_to_world * Eigen::Vector4d(p[0], p[1], p[2], 1)).head<3>();
    p = {static_cast<float>(world.x()), static_cast<float>(world.y()), static_cast<float>(world.z())};
  }
  body.normals.clear();
  body.material = -1;
  target->meshes.push_back(Mesh{"posed", {body}});
  Node node;
  node.name = "posed";
  node.mesh = 0;
  target->nodes.push_back(node);
  target->roots = {0};
  target->source.path = "posed.obj";
  const Eigen::MatrixXd posed_points = humanoid.PosedLandmarks(SkinningMatrices(humanoid.skeleton, pose), bind_to_world);
  *landmarks = humanoid.landmarks;
  landmarks->file = "posed.landmarks.json";
  for (size_t i = 0; i < landmarks->landmarks.size(); ++i) {
    landmarks->landmarks[i].position = posed_points.row(static_cast<Eigen::Index>(i)).transpose();
  }
}

// A target in the reference's own pose, over the search's size: its landmarks
// show no other pose, so no search starts from them, and it is cloned once.
TEST(PoseReference, ATargetInTheReferencesPoseIsClonedOnce) {
  Humanoid humanoid;
  ASSERT_TRUE(humanoid.Read());
  const JointRotations rest(humanoid.skeleton.bind.size(), Eigen::Matrix3d::Identity());
  Scene target;
  LandmarkSet target_landmarks;
  StaticTarget(humanoid, PoseScene(humanoid.scene, 0, humanoid.skeleton, rest), rest, &target, &target_landmarks);
  CloneOptions options;
  options.pose_pass_vertices = 1000;
  options.pose_search_min_vertices = 0;
  plugin::Host host(nullptr);
  json report;
  StatusOr<Scene> cloned = CloneRig(humanoid.scene, target, humanoid.landmarks, target_landmarks, options, host, &report);
  ASSERT_TRUE(cloned.ok()) << cloned.status().message();
  EXPECT_EQ(report["reference_pose"]["source"], "rest") << report["reference_pose"].dump();
  EXPECT_FALSE(report["reference_pose"].contains("pose_search")) << report["reference_pose"].dump();
  EXPECT_FALSE(report["reference_pose"].contains("pose_search_from_landmarks")) << report["reference_pose"].dump();
}

TEST_P(PosedTarget, IsClonedInItsPose) {
  const PoseSearch search = GetParam();
  Humanoid humanoid;
  ASSERT_TRUE(humanoid.Read());
  const SkeletonBind& skeleton = humanoid.skeleton;
  const JointRotations pose = PoseOf(humanoid, ArmsDownBentKnee());
  const Scene truth = PoseScene(humanoid.scene, 0, skeleton, pose);
  const int mesh_node = SkinnedNode(truth);
  ASSERT_GE(mesh_node, 0);
  const Skin& skin = humanoid.scene.skins[0];
  const Eigen::Matrix4d bind_to_world = humanoid.BindToWorld();
  Scene target;
  LandmarkSet target_landmarks;
  StaticTarget(humanoid, truth, pose, &target, &target_landmarks);
  ASSERT_TRUE(target.Validate().ok());
  const Primitive& body = target.meshes[0].primitives[0];
  CloneOptions options;
  options.estimate_pose = search.estimate_pose;
  options.min_pose_gain = search.min_pose_gain;
  options.pose_pass_vertices = search.pose_pass_vertices;
  options.pose_search_min_vertices = search.pose_search_min_vertices;
  options.pose_search_from_landmarks = search.search_from_landmarks;
  testing::RecordingHost recorder;
  json report;
  StatusOr<Scene> cloned =
      CloneRig(humanoid.scene, target, humanoid.landmarks, target_landmarks, options, recorder.host(), &report);
  ASSERT_TRUE(cloned.ok()) << cloned.status().message();
  // However many clones it took, the pose is told once: the last clone's.
  EXPECT_EQ(std::count_if(recorder.lines().begin(), recorder.lines().end(),
                          [](const std::string& line) { return line.rfind("pose: ", 0) == 0; }),
            1)
      << report["reference_pose"]["clones"];
  const std::string source = report["reference_pose"]["source"].get<std::string>();
  EXPECT_NE(source, "rest") << report["reference_pose"].dump();
  EXPECT_EQ(source.rfind(search.expected_source, 0), 0u) << report["reference_pose"].dump();
  EXPECT_EQ(report["foldovers"], 0);
  // A target over the search's size is searched simplified (by default this
  // one is far under it); the last clone runs on it as given.
  const bool simplified = static_cast<int>(body.positions.size()) > search.pose_search_min_vertices;
  EXPECT_EQ(report["reference_pose"].contains("pose_search"), simplified) << report["reference_pose"].dump();
  if (simplified) {
    const json& searched = report["reference_pose"]["pose_search"];
    EXPECT_LE(searched["target_vertices"].get<int>(), search.pose_pass_vertices * 101 / 100) << searched.dump();
    EXPECT_GE(searched["target_vertices"].get<int>(), search.pose_pass_vertices * 9 / 10) << searched.dump();
    // The landmarks alone show this pose: by default every clone before the
    // last is a search clone; otherwise the first, which showed the pose,
    // ran on the target as given. `clones` counts them all.
    const bool from_landmarks = report["reference_pose"].value("pose_search_from_landmarks", false);
    EXPECT_EQ(from_landmarks, search.search_from_landmarks) << report["reference_pose"].dump();
    EXPECT_EQ(searched["clones"].get<int>() + (from_landmarks ? 1 : 2), report["reference_pose"]["clones"].get<int>())
        << searched.dump();
    EXPECT_GE(searched["clones"].get<int>(), 2) << searched.dump();
  }
  ASSERT_TRUE(cloned->Validate().ok());
  double pose_worst = 0;
  std::string pose_worst_name;
  for (size_t j = 0; j < pose.size(); ++j) {
    const json& q = report["reference_pose"]["joints"][j]["rotation"];
    const Eigen::Matrix3d fitted = Eigen::Quaterniond(q[3].get<double>(), q[0].get<double>(), q[1].get<double>(), q[2].get<double>()).toRotationMatrix();
    const double e = AngleBetween(fitted, pose[j]);
    if (e > pose_worst) pose_worst = e, pose_worst_name = report["reference_pose"]["joints"][j]["name"].get<std::string>();
  }
  EXPECT_LT(pose_worst, 3.0) << pose_worst_name;
  double low = 1e9, high = -1e9;
  for (const Float3& p : body.positions) low = std::min<double>(low, p[1]), high = std::max<double>(high, p[1]);
  const double height = high - low;
  // Joints: where the posed skeleton's are, in world space.
  const std::vector<Eigen::Matrix4d> posed_bind = PosedBind(skeleton, pose);
  const std::vector<Matrix4> cloned_world = ComputeWorldMatrices(*cloned);
  double joint_sum = 0, joint_worst = 0;
  for (size_t j = 0; j < skin.joints.size(); ++j) {
    const Eigen::Vector3d expected = (bind_to_world * posed_bind[j].col(3)).head<3>();
    const Matrix4& m = cloned_world[cloned->skins[0].joints[j]];
    const double e = 100 * (Eigen::Vector3d(m[12], m[13], m[14]) - expected).norm() / height;
    joint_sum += e / static_cast<double>(skin.joints.size());
    joint_worst = std::max(joint_worst, e);
  }
  EXPECT_LT(joint_sum, 0.25);
  EXPECT_LT(joint_worst, 0.75);
  // Animated: each clip as the reference posed so plays it, relative to the root.
  const int cloned_mesh = SkinnedNode(*cloned);
  ASSERT_GE(cloned_mesh, 0);
  ASSERT_EQ(cloned->animations.size(), truth.animations.size());
  double animated_sum = 0;
  size_t animated_count = 0;
  const int root = skin.joints[skeleton.order[0]];
  for (size_t a = 0; a < truth.animations.size(); ++a) {
    for (float t : {0.2f, 0.5f, 0.8f}) {
      const float time = t * truth.animations[a].duration_s();
      const std::vector<Matrix4> truth_world = PoseWorldMatrices(truth, &truth.animations[a], time);
      const std::vector<Matrix4> clone_world = PoseWorldMatrices(*cloned, &cloned->animations[a], time);
      const std::vector<Float3> expected = SkinPositions(truth, mesh_node, 0, truth_world);
      const std::vector<Float3> moved = SkinPositions(*cloned, cloned_mesh, 0, clone_world);
      ASSERT_EQ(expected.size(), moved.size());
      const int cloned_root = cloned->skins[0].joints[skeleton.order[0]];
      for (size_t v = 0; v < moved.size(); ++v) {
        Eigen::Vector3d d;
        for (int k = 0; k < 3; ++k) {
          // The truth's world: its bind space carried by bind_to_world at rest, as the target was.
          d[k] = (moved[v][k] - clone_world[cloned_root][12 + k]) - (expected[v][k] - truth_world[root][12 + k]);
        }
        animated_sum += 100 * d.norm() / height;
        ++animated_count;
      }
    }
  }
  // Measured, not yet at the 0.15% the issue aims at: a joint's bind turned
  // by a degree moves its limb by that degree in every frame (the quality
  // benchmark's posed cases track it).
  const double animated_mean = animated_sum / static_cast<double>(animated_count);
  EXPECT_LT(animated_mean, 1.0);
  std::printf("posed clone of %zu vertices (%s, %s, %d clones%s): pose worst %.2f deg (%s), joints mean %.3f%% max %.3f%%, animated mean %.3f%% of height\n",
              body.positions.size(), search.name, source.c_str(), report["reference_pose"]["clones"].get<int>(),
              simplified ? (", searched on " + report["reference_pose"]["pose_search"].dump()).c_str() : "", pose_worst,
              pose_worst_name.c_str(), joint_sum, joint_worst, animated_mean);
}

}  // namespace
}  // namespace rigcook::clone
