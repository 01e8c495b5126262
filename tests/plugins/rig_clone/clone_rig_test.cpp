// The whole cloning pipeline on CesiumMan cloned onto itself: joints and
// weights must come back as they were.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <array>
#include <functional>
#include <map>

#include <Eigen/LU>
#include <nlohmann/json.hpp>

#include "clone_rig.h"
#include "rig_math.h"
#include "rigcook/pipeline.h"
#include "rigcook/procedural/humanoid.h"
#include "support/humanoid_files.h"
#include "support/recording_host.h"
#include "support/test_support.h"

namespace rigcook::clone {
namespace {

using nlohmann::json;

struct Loaded {
  PluginRegistry registry = PluginRegistry::Discover({testing::PluginDirectory()});
  Reporter reporter;
  Scene Read(const std::string& path) {
    StatusOr<Scene> scene = ReadScene(registry, path, {}, reporter);
    EXPECT_TRUE(scene.ok()) << scene.status().message();
    return scene.ok() ? std::move(scene).value() : Scene();
  }
};

Eigen::Vector3d At(const Primitive& p, size_t v) {
  return Eigen::Vector3d(p.positions[v][0], p.positions[v][1], p.positions[v][2]);
}

// Silhouette landmarks of CesiumMan in its bind space (Z up, facing +X, its
// left on +Y), found from the geometry so that no asset data is copied.
LandmarkSet CesiumLandmarks(const Primitive& body) {
  auto extreme = [&](auto score) {
    size_t best = 0;
    for (size_t v = 1; v < body.vertex_count(); ++v) {
      if (score(At(body, v)) > score(At(body, best))) best = v;
    }
    return At(body, best);
  };
  LandmarkSet set;
  set.file = "cesium.landmarks.json";
  auto add = [&](const std::string& name, const Eigen::Vector3d& p) { set.landmarks.push_back({name, p}); };
  add("head_top", extreme([](const Eigen::Vector3d& p) { return p.z(); }));
  add("l_hand_tip", extreme([](const Eigen::Vector3d& p) { return p.y(); }));
  add("r_hand_tip", extreme([](const Eigen::Vector3d& p) { return -p.y(); }));
  add("l_toe", extreme([](const Eigen::Vector3d& p) { return p.y() > 0 && p.z() < 0.1 ? p.x() : -1e9; }));
  add("r_toe", extreme([](const Eigen::Vector3d& p) { return p.y() < 0 && p.z() < 0.1 ? p.x() : -1e9; }));
  // The crotch: the lowest point of the body on the mid-plane, above the feet.
  add("crotch", extreme([](const Eigen::Vector3d& p) {
        return std::fabs(p.y()) < 0.02 && p.z() > 0.2 && p.z() < 0.9 ? -p.z() : -1e9;
      }));
  return set;
}

LandmarkSet Transformed(const LandmarkSet& set, const Matrix4& m) {
  LandmarkSet out = set;
  for (Landmark& landmark : out.landmarks) {
    const Float3 p = TransformPoint(m, {static_cast<float>(landmark.position.x()), static_cast<float>(landmark.position.y()),
                                        static_cast<float>(landmark.position.z())});
    landmark.position = Eigen::Vector3d(p[0], p[1], p[2]);
  }
  return out;
}

TEST(CloneRig, CesiumManOntoItselfReproducesJointsAndWeights) {
  RIGCOOK_REQUIRE_SHARED_ASSET(path, "khronos/cesium_man.gltf");
  Loaded loaded;
  const Scene reference = loaded.Read(path);
  const Scene target = loaded.Read(path);
  const Primitive& body = reference.meshes[0].primitives[0];
  const LandmarkSet reference_landmarks = CesiumLandmarks(body);
  const std::vector<Matrix4> world = ComputeWorldMatrices(reference);
  const Matrix4 body_to_world = world[1];  // the mesh node, under the Z-up root
  const LandmarkSet target_landmarks = Transformed(reference_landmarks, body_to_world);

  plugin::Host host(nullptr);
  json report;
  StatusOr<Scene> cloned = CloneRig(reference, target, reference_landmarks, target_landmarks, CloneOptions{}, host, &report);
  ASSERT_TRUE(cloned.ok()) << cloned.status().message();
  EXPECT_EQ(report["foldovers"], 0) << report.dump(2);
  std::printf("%s\n", report["seconds"].dump().c_str());

  // Joints: the reference's bind positions carried to the target's (world) space.
  const double height = 1.5066;
  const Skin& reference_skin = reference.skins[0];
  const Skin& skin = cloned->skins[0];
  ASSERT_EQ(skin.joints.size(), reference_skin.joints.size());
  const std::vector<Matrix4> cloned_world = ComputeWorldMatrices(*cloned);
  double worst_joint = 0;
  for (size_t j = 0; j < skin.joints.size(); ++j) {
    const Matrix4 bind = cloned_world[skin.joints[j]];
    const Float3 expected = TransformPoint(world[reference_skin.joints[j]], {0, 0, 0});
    const double error = std::sqrt(std::pow(bind[12] - expected[0], 2) + std::pow(bind[13] - expected[1], 2) +
                                   std::pow(bind[14] - expected[2], 2));
    worst_joint = std::max(worst_joint, error);
    EXPECT_EQ(cloned->nodes[skin.joints[j]].name, reference.nodes[reference_skin.joints[j]].name);
  }
  EXPECT_LT(worst_joint, 1e-5 * height);

  // Weights, vertex by vertex (the target keeps its own vertex order).
  const Primitive& cloned_body = cloned->meshes[0].primitives[0];
  ASSERT_EQ(cloned_body.vertex_count(), body.vertex_count());
  double worst_weight = 0;
  for (size_t v = 0; v < body.vertex_count(); ++v) {
    std::map<int, double> difference;
    for (int k = 0; k < 4; ++k) {
      difference[body.joints[v][k]] += body.weights[v][k];
      difference[cloned_body.joints[v][k]] -= cloned_body.weights[v][k];
    }
    double l1 = 0;
    for (const auto& entry : difference) l1 += std::fabs(entry.second);
    worst_weight = std::max(worst_weight, 0.5 * l1);
  }
  EXPECT_LT(worst_weight, 1e-5);
  std::printf("self-clone: worst joint error %.3g m (%.3g%% of height), worst weight error %.3g\n", worst_joint,
              100 * worst_joint / height, worst_weight);
  EXPECT_EQ(cloned->animations.size(), reference.animations.size());
  EXPECT_TRUE(cloned->Validate().ok());
}

}  // namespace
}  // namespace rigcook::clone

namespace rigcook::clone {
namespace {

std::string WriteLandmarks(const LandmarkSet& set, const std::string& path) {
  nlohmann::json list = nlohmann::json::array();
  for (const Landmark& landmark : set.landmarks) {
    list.push_back({{"name", landmark.name}, {"position", {landmark.position.x(), landmark.position.y(), landmark.position.z()}}});
  }
  testing::WriteFileBytes(path, nlohmann::json{{"landmarks", list}}.dump());
  return path;
}

// `rigcook -q clone` of CesiumMan (at `path`) onto itself, its landmarks
// files written: the command's start, before --out.
std::string CesiumOntoItselfCommand(const std::string& path, const Scene& reference) {
  const LandmarkSet landmarks = CesiumLandmarks(reference.meshes[0].primitives[0]);
  const std::string reference_landmarks = WriteLandmarks(landmarks, testing::ScratchPath("ref.landmarks.json"));
  const std::string target_landmarks =
      WriteLandmarks(Transformed(landmarks, ComputeWorldMatrices(reference)[1]), testing::ScratchPath("target.landmarks.json"));
  return "-q clone --reference " + testing::ShellQuote(path) + " --target " + testing::ShellQuote(path) +
         " --reference-landmarks " + testing::ShellQuote(reference_landmarks) + " --target-landmarks " +
         testing::ShellQuote(target_landmarks);
}

TEST(CloneCli, WritesAValidCookedFileAndAReport) {
  RIGCOOK_REQUIRE_SHARED_ASSET(path, "khronos/cesium_man.gltf");
  Loaded loaded;
  const Scene reference = loaded.Read(path);
  const std::string output = testing::OutputPath("cesium_on_cesium.glb");
  const std::string report_path = testing::ScratchPath("report.json");
  const testing::CommandResult result =
      testing::RunCli(CesiumOntoItselfCommand(path, reference) + " --out " + testing::ShellQuote(output) + " --report " +
                      testing::ShellQuote(report_path));
  ASSERT_EQ(result.exit_code, 0) << result.standard_error;
  const Scene cooked = loaded.Read(output);
  EXPECT_TRUE(cooked.source.draco_compressed);
  ASSERT_EQ(cooked.skins.size(), 1u);
  EXPECT_EQ(cooked.skins[0].joints.size(), 19u);
  EXPECT_EQ(cooked.animations.size(), 1u);
  const nlohmann::json report = nlohmann::json::parse(testing::ReadFileBytes(report_path));
  EXPECT_EQ(report["foldovers"], 0);
  EXPECT_TRUE(report.contains("warnings"));
  EXPECT_TRUE(report["seconds"].contains("conformal_map"));
  EXPECT_LT(report["max_landmark_residual"].get<double>(), 1e-6);
}

// --reference-pose: cloned from the reference posed at a time of its clip, the
// output is bound in that pose (a valid, playing file) and the report says so;
// a clip or time that does not exist is refused with nothing written.
TEST(CloneCli, ReferencePoseClonesFromTheClipsPose) {
  RIGCOOK_REQUIRE_SHARED_ASSET(path, "khronos/cesium_man.gltf");
  Loaded loaded;
  const Scene reference = loaded.Read(path);
  const std::string command = CesiumOntoItselfCommand(path, reference);
  auto clone = [&](const std::string& pose, const std::string& output, const std::string& report) {
    return testing::RunCli(command + " --reference-pose " + testing::ShellQuote(pose) + " --out " +
                           testing::ShellQuote(output) + " --report " + testing::ShellQuote(report));
  };
  const std::string output = testing::OutputPath("cesium_from_walk_pose.glb");
  const std::string report_path = testing::ScratchPath("pose.report.json");
  const testing::CommandResult result = clone("0:0.5", output, report_path);
  ASSERT_EQ(result.exit_code, 0) << result.standard_error;
  const nlohmann::json report = nlohmann::json::parse(testing::ReadFileBytes(report_path));
  EXPECT_NE(report["reference_pose"]["source"].get<std::string>().find("at 0.5"), std::string::npos) << report["reference_pose"].dump();
  double largest = 0;
  for (const auto& joint : report["reference_pose"]["joints"]) largest = std::max(largest, joint["degrees"].get<double>());
  EXPECT_GT(largest, 5.0);  // the walk at 0.5 s is not the bind pose
  const Scene cooked = loaded.Read(output);
  EXPECT_TRUE(cooked.Validate().ok());
  EXPECT_EQ(cooked.animations.size(), reference.animations.size());
  for (const std::string bad : {"nope:1", "0:abc", "0:-1", "7:0.5", "0.5"}) {
    const std::string never = testing::ScratchPath("never_posed.glb");
    const testing::CommandResult refused = clone(bad, never, testing::ScratchPath("never.report.json"));
    EXPECT_EQ(refused.exit_code, 1) << bad;
    EXPECT_FALSE(testing::FileExists(never)) << bad;
    EXPECT_NE(refused.standard_error.find("--reference-pose"), std::string::npos) << refused.standard_error;
  }
}

TEST(CloneCli, BadLandmarksLeaveNoOutput) {
  RIGCOOK_REQUIRE_SHARED_ASSET(path, "khronos/cesium_man.gltf");
  const std::string landmarks = testing::ScratchPath("bad.landmarks.json");
  testing::WriteFileBytes(landmarks, R"({"landmarks": [{"name": "head_top", "position": [0, 0, 99]}]})");
  const std::string output = testing::ScratchPath("never.glb");
  const testing::CommandResult result = testing::RunCli(
      "clone --reference " + testing::ShellQuote(path) + " --target " + testing::ShellQuote(path) +
      " --reference-landmarks " + testing::ShellQuote(landmarks) + " --target-landmarks " +
      testing::ShellQuote(landmarks) + " --out " + testing::ShellQuote(output));
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_FALSE(testing::FileExists(output));
  EXPECT_NE(result.standard_error.find("bad.landmarks.json"), std::string::npos) << result.standard_error;
}

}  // namespace
}  // namespace rigcook::clone

// A procedural humanoid onto a heavier, remeshed variant of itself: no shared
// asset needed. Checks what must hold for any clone: no fold-over, landmarks
// aligned, joints inside the target, every vertex weighted, clips kept, and a
// cooked file that validates.
namespace rigcook::clone {
namespace {

// The procedural reference and its heavy variant at a coarse meshing, written
// once for the tests that read them.
const std::string& HeavyHumanoidFiles() {
  procedural::HumanoidFilesOptions files;
  files.reference_meshing.cell_size_m = 0.025;
  files.variant_meshing.cell_size_m = 0.03;
  files.variants = {"heavy"};
  return testing::HumanoidFiles("humanoids", files);
}

// The coarse heavy humanoid as the tests read it: the reference, the heavy
// target, its truth and both landmark sets.
struct HeavyCase {
  Loaded loaded;
  Scene reference, target;
  json truth;
  LandmarkSet reference_landmarks, target_landmarks;

  // False (with the failure recorded) when any of it cannot be read.
  bool Read() {
    const std::string& folder = HeavyHumanoidFiles();
    if (folder.empty()) return false;
    reference = loaded.Read(folder + "/reference.gltf");
    target = loaded.Read(folder + "/heavy.obj");
    truth = json::parse(testing::ReadFileBytes(folder + "/heavy.truth.json"));
    StatusOr<LandmarkSet> read_reference = ReadLandmarks(folder + "/reference.landmarks.json");
    StatusOr<LandmarkSet> read_target = ReadLandmarks(folder + "/heavy.landmarks.json");
    EXPECT_TRUE(read_reference.ok() && read_target.ok());
    if (!read_reference.ok() || !read_target.ok()) return false;
    reference_landmarks = std::move(read_reference).value();
    target_landmarks = std::move(read_target).value();
    return true;
  }
};

TEST(CloneRig, ProceduralHumanoidOntoAHeavierVariant) {
  HeavyCase heavy;
  ASSERT_TRUE(heavy.Read());
  Loaded& loaded = heavy.loaded;
  const Scene& reference = heavy.reference;
  plugin::Host host(nullptr);
  json report;
  StatusOr<Scene> cloned =
      CloneRig(reference, heavy.target, heavy.reference_landmarks, heavy.target_landmarks, CloneOptions{}, host, &report);
  ASSERT_TRUE(cloned.ok()) << cloned.status().message();
  EXPECT_EQ(report["foldovers"], 0);
  EXPECT_LT(report["max_landmark_residual"].get<double>(), 1e-6);
  EXPECT_TRUE(report["joints_outside_target"].empty()) << report["joints_outside_target"].dump();
  EXPECT_EQ(report["weights"]["nearest_vertices"], 0) << "every vertex of a one-part body is interpolated";
  ASSERT_TRUE(cloned->Validate().ok());
  EXPECT_EQ(cloned->animations.size(), reference.animations.size());
  EXPECT_EQ(cloned->skins[0].joints.size(), reference.skins[0].joints.size());
  // Cook it and read it back.
  const std::string output = testing::OutputPath("humanoid_heavy.glb");
  ASSERT_TRUE(WriteSceneAtomically(loaded.registry, *cloned, output, {}, loaded.reporter).ok());
  const Scene cooked = loaded.Read(output);
  EXPECT_TRUE(cooked.source.draco_compressed);
  EXPECT_EQ(cooked.animations.size(), reference.animations.size());
}

// The quality targets on joints, against the true (warped) joints of the
// procedural variants at the benchmark's meshing: the pure remesh within 0.1%
// of the height on average, the reshaped bodies within 0.25% on average and
// 0.75% at worst (SPEC.md's joint error).
struct JointScore {
  double mean = 0, max = 0;
};

// Skin joint j's bind error, % of the height.
double JointError(const Scene& cloned, const json& truth, size_t j) {
  const Skin& skin = cloned.skins[0];
  const Eigen::Vector3d position = ToEigen(skin.inverse_bind_matrices[j]).inverse().block<3, 1>(0, 3);
  const std::vector<double> expected = truth["joints"].at(cloned.nodes[skin.joints[j]].name).get<std::vector<double>>();
  return 100 * (position - Eigen::Vector3d(expected[0], expected[1], expected[2])).norm() / truth["height_m"].get<double>();
}

JointScore ScoreJoints(const Scene& cloned, const json& truth) {
  JointScore score;
  const Skin& skin = cloned.skins[0];
  for (size_t j = 0; j < skin.joints.size(); ++j) {
    const double error = JointError(cloned, truth, j);
    score.mean += error / static_cast<double>(skin.joints.size());
    score.max = std::max(score.max, error);
  }
  return score;
}

// The procedural variants at the quality benchmark's meshing.
const std::vector<std::string> kQualityVariants = {"remesh", "tall_thin", "heavy", "child", "long_arms", "short_legs"};
const std::string& QualityHumanoidFiles() {
  procedural::HumanoidFilesOptions files;
  files.variants = kQualityVariants;
  return testing::HumanoidFiles("humanoid_quality", files);
}

TEST(CloneRig, ProceduralVariantsMeetTheJointTargets) {
  const std::string& folder = QualityHumanoidFiles();
  ASSERT_FALSE(folder.empty());
  Loaded loaded;
  const Scene reference = loaded.Read(folder + "/reference.gltf");
  StatusOr<LandmarkSet> reference_landmarks = ReadLandmarks(folder + "/reference.landmarks.json");
  ASSERT_TRUE(reference_landmarks.ok());
  for (const std::string& name : kQualityVariants) {
    SCOPED_TRACE(name);
    const Scene target = loaded.Read(folder + "/" + name + ".obj");
    StatusOr<LandmarkSet> target_landmarks = ReadLandmarks(folder + "/" + name + ".landmarks.json");
    ASSERT_TRUE(target_landmarks.ok());
    plugin::Host host(nullptr);
    json report;
    StatusOr<Scene> cloned = CloneRig(reference, target, *reference_landmarks, *target_landmarks, CloneOptions{}, host, &report);
    ASSERT_TRUE(cloned.ok()) << cloned.status().message();
    EXPECT_EQ(report["foldovers"], 0);
    const JointScore score = ScoreJoints(*cloned, json::parse(testing::ReadFileBytes(folder + "/" + name + ".truth.json")));
    std::printf("%s: joint error mean %.3f%%, max %.3f%% of height\n", name.c_str(), score.mean, score.max);
    if (name == "remesh") {
      EXPECT_LT(score.mean, 0.1);
    } else {
      EXPECT_LT(score.mean, 0.25);
    }
    EXPECT_LT(score.max, 0.75);
    // Each case's cooked file goes to the validator with the other test outputs.
    EXPECT_TRUE(WriteSceneAtomically(loaded.registry, *cloned, testing::OutputPath("quality_" + name + ".glb"), {},
                                     loaded.reporter).ok());
  }
}

// A head modelled apart: the heavy variant cut at the neck into two
// primitives. `rim_inward_m` pulls the head's rim towards the neck's axis
// (so that welding cannot join it, yet it rests in the neck hole);
// `lift_m` raises the whole head. head_vertex_of_part gets, per vertex of the
// head primitive, its vertex in the whole body.
Scene SplitAtHeight(const Scene& whole, double height, double rim_inward_m, double lift_m,
                    std::vector<uint32_t>* head_vertex_of_part = nullptr) {
  Scene split = whole;
  const Primitive& body = whole.meshes[0].primitives[0];
  Primitive parts[2];
  std::vector<int> remap[2];
  for (int p = 0; p < 2; ++p) remap[p].assign(body.vertex_count(), -1);
  for (size_t t = 0; t < body.triangle_count(); ++t) {
    double y = 0;
    for (int k = 0; k < 3; ++k) y += body.positions[body.indices[3 * t + k]][1] / 3.0;
    const int p = y > height ? 1 : 0;
    for (int k = 0; k < 3; ++k) {
      const uint32_t v = body.indices[3 * t + k];
      if (remap[p][v] < 0) {
        remap[p][v] = static_cast<int>(parts[p].positions.size());
        parts[p].positions.push_back(body.positions[v]);
        if (!body.normals.empty()) parts[p].normals.push_back(body.normals[v]);
        if (!body.texcoords.empty()) parts[p].texcoords.push_back(body.texcoords[v]);
        if (p == 1 && head_vertex_of_part) head_vertex_of_part->push_back(v);
      }
      parts[p].indices.push_back(static_cast<uint32_t>(remap[p][v]));
    }
  }
  // The head's vertices shared with the body (its rim) move towards the neck's axis.
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  std::vector<size_t> rim;
  for (size_t v = 0; v < body.vertex_count(); ++v) {
    if (remap[0][v] >= 0 && remap[1][v] >= 0) {
      rim.push_back(v);
      centre += Eigen::Vector3d(body.positions[v][0], body.positions[v][1], body.positions[v][2]);
    }
  }
  EXPECT_GT(rim.size(), 8u);
  centre /= static_cast<double>(rim.size());
  for (size_t v : rim) {
    Float3& q = parts[1].positions[remap[1][v]];
    Eigen::Vector3d inward(centre.x() - q[0], 0, centre.z() - q[2]);
    inward = rim_inward_m * inward.normalized();
    q = {static_cast<float>(q[0] + inward.x()), q[1], static_cast<float>(q[2] + inward.z())};
  }
  for (Float3& q : parts[1].positions) q[1] += static_cast<float>(lift_m);
  for (Primitive& part : parts) part.material = body.material;
  split.meshes[0].primitives = {parts[0], parts[1]};
  return split;
}

// Mean over a part's vertices of 0.5 * L1 between its weights and those of
// the whole body's clone at the vertex each came from (whole_vertex_of_part;
// joints matched by index: one skin). 1 for an empty part.
double PartWeightDifference(const Primitive& part, const Primitive& whole, const std::vector<uint32_t>& whole_vertex_of_part) {
  double sum = 0;
  for (size_t v = 0; v < part.vertex_count(); ++v) {
    const uint32_t source = whole_vertex_of_part[v];
    std::map<int, double> difference;
    for (int k = 0; k < 4; ++k) {
      difference[part.joints[v][k]] += part.weights[v][k];
      difference[whole.joints[source][k]] -= whole.weights[source][k];
    }
    double l1 = 0;
    for (const auto& entry : difference) l1 += std::fabs(entry.second);
    sum += 0.5 * l1;
  }
  return part.vertex_count() ? sum / static_cast<double>(part.vertex_count()) : 1.0;
}

TEST(CloneRig, AHeadModelledApartIsStitchedToTheBody) {
  HeavyCase heavy;
  ASSERT_TRUE(heavy.Read());
  Loaded& loaded = heavy.loaded;
  const Scene& reference = heavy.reference;
  const Scene& whole = heavy.target;
  ASSERT_EQ(whole.meshes.size(), 1u);
  ASSERT_EQ(whole.meshes[0].primitives.size(), 1u);
  const json& truth = heavy.truth;
  const std::vector<double> neck = truth["joints"].at("neck").get<std::vector<double>>();
  const std::vector<double> head = truth["joints"].at("head").get<std::vector<double>>();
  const Scene split = SplitAtHeight(whole, 0.5 * (neck[1] + head[1]), 0.001, 0.0);

  plugin::Host host(nullptr);
  json whole_report, split_report;
  StatusOr<Scene> from_whole = CloneRig(reference, whole, heavy.reference_landmarks, heavy.target_landmarks, CloneOptions{}, host, &whole_report);
  StatusOr<Scene> from_split = CloneRig(reference, split, heavy.reference_landmarks, heavy.target_landmarks, CloneOptions{}, host, &split_report);
  ASSERT_TRUE(from_whole.ok()) << from_whole.status().message();
  ASSERT_TRUE(from_split.ok()) << from_split.status().message();
  EXPECT_EQ(split_report["target_stitched_seams"], 1) << split_report.dump(2);
  EXPECT_EQ(split_report["target_parts"], 1);
  EXPECT_EQ(split_report["target_filled_holes"], 0) << "the neck hole and the head's rim close each other";
  EXPECT_EQ(split_report["weights"]["nearest_vertices"], 0) << "the head is interpolated, not copied";
  EXPECT_EQ(split_report["foldovers"], 0);
  ASSERT_TRUE(from_split->Validate().ok());
  ASSERT_EQ(from_split->meshes[0].primitives.size(), 2u) << "the target's own primitives are kept";

  // The rig agrees with the whole body's to within 0.1% of the height.
  const JointScore whole_score = ScoreJoints(*from_whole, truth);
  const JointScore split_score = ScoreJoints(*from_split, truth);
  std::printf("joint error mean/max %% of height: whole %.3f/%.3f, split %.3f/%.3f\n", whole_score.mean,
              whole_score.max, split_score.mean, split_score.max);
  EXPECT_LT(split_score.mean, whole_score.mean + 0.1);
  EXPECT_LT(split_score.max, whole_score.max + 0.1);
  // Head weights: the head vertices come back with the head joint dominant.
  const Skin& skin = from_split->skins[0];
  int head_joint = -1;
  for (size_t j = 0; j < skin.joints.size(); ++j) {
    if (from_split->nodes[skin.joints[j]].name == "head") head_joint = static_cast<int>(j);
  }
  ASSERT_GE(head_joint, 0);
  const Primitive& head_part = from_split->meshes[0].primitives[1];
  int head_dominated = 0;
  for (size_t v = 0; v < head_part.vertex_count(); ++v) {
    if (head_part.positions[v][1] < head[1]) continue;  // above the head joint: all head
    ++head_dominated;
    EXPECT_EQ(head_part.joints[v][0] == head_joint ? 1 : 0, 1) << "vertex " << v;
  }
  EXPECT_GT(head_dominated, 20);
  const std::string output = testing::OutputPath("humanoid_heavy_split_head.glb");
  ASSERT_TRUE(WriteSceneAtomically(loaded.registry, *from_split, output, {}, loaded.reporter).ok());
}

// The same head lifted 6 cm off the neck: no seam to stitch, so the head is a
// separate part. It carries landmarks of its own (head top, nose, back of the
// head, the neck's sides), so its weights come from the reference warped onto
// them, and match the whole body's clone.
TEST(CloneRig, ASeparateHeadWithItsOwnLandmarksTakesTheReferencesHeadWeights) {
  HeavyCase heavy;
  ASSERT_TRUE(heavy.Read());
  Loaded& loaded = heavy.loaded;
  const Scene& reference = heavy.reference;
  const Scene& whole = heavy.target;
  const json& truth = heavy.truth;
  const double cut = 0.5 * (truth["joints"].at("neck")[1].get<double>() + truth["joints"].at("head")[1].get<double>());
  const double lift = 0.06;
  std::vector<uint32_t> head_vertex_of_part;
  const Scene split = SplitAtHeight(whole, cut, 0.0, lift, &head_vertex_of_part);
  LandmarkSet lifted = heavy.target_landmarks;
  int on_head = 0;
  for (Landmark& landmark : lifted.landmarks) {
    if (landmark.position.y() > cut) landmark.position.y() += lift, ++on_head;
  }
  ASSERT_GE(on_head, 3);

  plugin::Host host(nullptr);
  json whole_report, split_report;
  StatusOr<Scene> from_whole = CloneRig(reference, whole, heavy.reference_landmarks, heavy.target_landmarks, CloneOptions{}, host, &whole_report);
  StatusOr<Scene> from_split = CloneRig(reference, split, heavy.reference_landmarks, lifted, CloneOptions{}, host, &split_report);
  ASSERT_TRUE(from_whole.ok()) << from_whole.status().message();
  ASSERT_TRUE(from_split.ok()) << from_split.status().message();
  EXPECT_EQ(split_report["target_stitched_seams"], 0) << "6 cm is too far to stitch";
  EXPECT_EQ(split_report["target_parts"], 2);
  EXPECT_EQ(split_report["weights"]["warped_part_vertices"].get<size_t>(), from_split->meshes[0].primitives[1].vertex_count());
  EXPECT_EQ(split_report["weights"]["nearest_vertices"], 0);
  EXPECT_EQ(split_report["foldovers"], 0);
  ASSERT_TRUE(from_split->Validate().ok());
  const double difference =
      PartWeightDifference(from_split->meshes[0].primitives[1], from_whole->meshes[0].primitives[0], head_vertex_of_part);
  std::printf("separate head: mean weight difference to the whole body's clone %.4f\n", difference);
  EXPECT_LT(difference, 0.05);
  const std::string output = testing::OutputPath("humanoid_heavy_separate_head.glb");
  ASSERT_TRUE(WriteSceneAtomically(loaded.registry, *from_split, output, {}, loaded.reporter).ok());
}

}  // namespace

// A character built of three overlapping open pieces, as game characters are:
// a head, a shirt with the arms lying 4 mm out over the skin, and trousers,
// each piece running 3% of the height past its seam under the next (SPEC.md's
// inputs: they neither meet in a seam nor are separate parts to weight apart).
// piece_source gets, per piece (primitive), each vertex's vertex in the whole.
Scene OverlappingPieces(const Scene& whole, double neck_y, double waist_y, double band_m,
                        std::vector<std::vector<uint32_t>>* piece_source) {
  Scene pieces = whole;
  const Primitive& body = whole.meshes[0].primitives[0];
  const std::array<std::function<bool(double)>, 3> keeps = {
      [&](double y) { return y > neck_y - band_m; }, [&](double y) { return y > waist_y - band_m && y < neck_y + band_m; },
      [&](double y) { return y < waist_y + band_m; }};
  const std::array<double, 3> offset_m = {0.0, 0.004, 0.0};
  pieces.meshes[0].primitives.clear();
  piece_source->assign(3, {});
  for (int p = 0; p < 3; ++p) {
    Primitive piece;
    std::vector<int> remap(body.vertex_count(), -1);
    for (size_t t = 0; t < body.triangle_count(); ++t) {
      double y = 0;
      for (int k = 0; k < 3; ++k) y += body.positions[body.indices[3 * t + k]][1] / 3.0;
      if (!keeps[static_cast<size_t>(p)](y)) continue;
      for (int k = 0; k < 3; ++k) {
        const uint32_t v = body.indices[3 * t + k];
        if (remap[v] < 0) {
          remap[v] = static_cast<int>(piece.positions.size());
          const Float3& n = body.normals[v];
          Float3 q = body.positions[v];
          for (int c = 0; c < 3; ++c) q[c] += static_cast<float>(offset_m[static_cast<size_t>(p)] * n[c]);
          piece.positions.push_back(q);
          piece.normals.push_back(n);
          (*piece_source)[static_cast<size_t>(p)].push_back(v);
        }
        piece.indices.push_back(static_cast<uint32_t>(remap[v]));
      }
    }
    pieces.meshes[0].primitives.push_back(std::move(piece));
  }
  return pieces;
}

TEST(CloneRig, ACharacterInOverlappingPiecesIsClonedOnOneEnvelope) {
  HeavyCase heavy;
  ASSERT_TRUE(heavy.Read());
  Loaded& loaded = heavy.loaded;
  const Scene& reference = heavy.reference;
  const Scene& whole = heavy.target;
  ASSERT_FALSE(whole.meshes[0].primitives[0].normals.empty());
  const json& truth = heavy.truth;
  const double neck_y = truth["joints"].at("neck")[1].get<double>();
  const double waist_y = truth["joints"].at("hips")[1].get<double>();
  std::vector<std::vector<uint32_t>> piece_source;
  const Scene pieces = OverlappingPieces(whole, neck_y, waist_y, 0.03 * truth["height_m"].get<double>(), &piece_source);

  plugin::Host host(nullptr);
  json whole_report, pieces_report;
  StatusOr<Scene> from_whole = CloneRig(reference, whole, heavy.reference_landmarks, heavy.target_landmarks, CloneOptions{}, host, &whole_report);
  StatusOr<Scene> from_pieces = CloneRig(reference, pieces, heavy.reference_landmarks, heavy.target_landmarks, CloneOptions{}, host, &pieces_report);
  ASSERT_TRUE(from_whole.ok()) << from_whole.status().message();
  ASSERT_TRUE(from_pieces.ok()) << from_pieces.status().message();
  EXPECT_EQ(pieces_report["target_parts"], 3);
  ASSERT_TRUE(pieces_report.contains("target_envelope"));
  EXPECT_EQ(pieces_report["foldovers"], 0);
  EXPECT_TRUE(pieces_report["joints_outside_target"].empty());
  ASSERT_TRUE(from_pieces->Validate().ok());
  // The rig agrees with the whole body's clone: joints to 0.15% of the height,
  // each piece vertex's weights with those of the body vertex it came from.
  const JointScore whole_score = ScoreJoints(*from_whole, truth);
  const JointScore pieces_score = ScoreJoints(*from_pieces, truth);
  std::printf("joint error mean/max %% of height: whole %.3f/%.3f, pieces %.3f/%.3f\n", whole_score.mean, whole_score.max,
              pieces_score.mean, pieces_score.max);
  EXPECT_LT(pieces_score.mean, whole_score.mean + 0.15);
  EXPECT_LT(pieces_score.max, whole_score.max + 0.3);
  // The root, which every animated vertex is measured from: the envelope
  // keeps the crease between the thighs, so the hips are not pulled down.
  const double whole_root = JointError(*from_whole, truth, 0), pieces_root = JointError(*from_pieces, truth, 0);
  std::printf("root joint error %% of height: whole %.3f, pieces %.3f\n", whole_root, pieces_root);
  EXPECT_LT(pieces_root, whole_root + 0.05);
  const Primitive& body = from_whole->meshes[0].primitives[0];
  for (int p = 0; p < 3; ++p) {
    const Primitive& piece = from_pieces->meshes[0].primitives[static_cast<size_t>(p)];
    ASSERT_EQ(piece.vertex_count(), piece_source[static_cast<size_t>(p)].size());
    const double mean = PartWeightDifference(piece, body, piece_source[static_cast<size_t>(p)]);
    std::printf("piece %d: %zu vertices, mean weight difference to the whole body's clone %.4f\n", p, piece.vertex_count(), mean);
    EXPECT_LT(mean, 0.03) << "piece " << p;
  }
  const std::string output = testing::OutputPath("humanoid_heavy_in_pieces.glb");
  ASSERT_TRUE(WriteSceneAtomically(loaded.registry, *from_pieces, output, {}, loaded.reporter).ok());
}

// The taller, thinner body at the quality benchmark's meshing, in the same
// three pieces: the creases between its thighs and under its arms are
// narrower than two envelope cells. The envelope keeps them (no closing
// unless the pieces need it), so the legs' correspondence does not slide and
// their weights agree with the whole body's clone.
TEST(CloneRig, AnEnvelopeKeepsTheCreasesOfABodyInPieces) {
  const std::string& folder = QualityHumanoidFiles();
  ASSERT_FALSE(folder.empty());
  Loaded loaded;
  const Scene reference = loaded.Read(folder + "/reference.gltf");
  const Scene whole = loaded.Read(folder + "/tall_thin.obj");
  const json truth = json::parse(testing::ReadFileBytes(folder + "/tall_thin.truth.json"));
  StatusOr<LandmarkSet> reference_landmarks = ReadLandmarks(folder + "/reference.landmarks.json");
  StatusOr<LandmarkSet> target_landmarks = ReadLandmarks(folder + "/tall_thin.landmarks.json");
  ASSERT_TRUE(reference_landmarks.ok() && target_landmarks.ok());
  std::vector<std::vector<uint32_t>> piece_source;
  const Scene pieces = OverlappingPieces(whole, truth["joints"].at("neck")[1].get<double>(),
                                         truth["joints"].at("hips")[1].get<double>(),
                                         0.03 * truth["height_m"].get<double>(), &piece_source);
  plugin::Host host(nullptr);
  json whole_report, pieces_report;
  StatusOr<Scene> from_whole = CloneRig(reference, whole, *reference_landmarks, *target_landmarks, CloneOptions{}, host, &whole_report);
  StatusOr<Scene> from_pieces = CloneRig(reference, pieces, *reference_landmarks, *target_landmarks, CloneOptions{}, host, &pieces_report);
  ASSERT_TRUE(from_whole.ok()) << from_whole.status().message();
  ASSERT_TRUE(from_pieces.ok()) << from_pieces.status().message();
  ASSERT_TRUE(pieces_report.contains("target_envelope"));
  const Primitive& body = from_whole->meshes[0].primitives[0];
  for (int p = 0; p < 3; ++p) {
    const Primitive& piece = from_pieces->meshes[0].primitives[static_cast<size_t>(p)];
    ASSERT_EQ(piece.vertex_count(), piece_source[static_cast<size_t>(p)].size());
    const double mean = PartWeightDifference(piece, body, piece_source[static_cast<size_t>(p)]);
    std::printf("piece %d: mean weight difference to the whole body's clone %.4f\n", p, mean);
    // With the creases filled (a closing of one voxel), the shirt's piece
    // differed by 0.0057 and the trousers' by 0.0076.
    EXPECT_LT(mean, p == 2 ? 0.0065 : 0.005) << "piece " << p;
  }
  EXPECT_EQ(pieces_report["target_envelope"]["closing_radius"], 0);
  const double whole_root = JointError(*from_whole, truth, 0), pieces_root = JointError(*from_pieces, truth, 0);
  std::printf("root joint error %% of height: whole %.3f, pieces %.3f\n", whole_root, pieces_root);
  EXPECT_LT(pieces_root, whole_root + 0.05);
}

// SPEC.md's 6-anchor loop with the other silhouette landmarks left off it: the
// ones the cut passes (shoulder tops, hip sides, outer ankles...) become
// anchors of the loop, in order, instead of being dropped from the alignment,
// and the report says what each landmark constrains.
TEST(CloneRig, LandmarksNextToASparseLoopBecomeItsAnchors) {
  HeavyCase heavy;
  ASSERT_TRUE(heavy.Read());
  const Scene& reference = heavy.reference;
  const Scene& target = heavy.target;
  const std::vector<std::string> sparse_loop = {"head_top", "l_hand_tip", "l_toe", "crotch", "r_toe", "r_hand_tip"};
  heavy.reference_landmarks.cuts = {sparse_loop};
  heavy.target_landmarks.cuts = {sparse_loop};
  for (const bool resolve : {false, true}) {
    CloneOptions options;
    options.correspondence.resolve_loop_landmarks = resolve;
    testing::RecordingHost host;
    json report;
    StatusOr<Scene> cloned = CloneRig(reference, target, heavy.reference_landmarks, heavy.target_landmarks, options, host.host(), &report);
    ASSERT_TRUE(cloned.ok()) << cloned.status().message();
    const std::vector<std::string> loop = report["cut_loops"][0].get<std::vector<std::string>>();
    size_t dropped = 0;
    for (const std::string& warning : host.warnings()) dropped += warning.find("not used for alignment") != std::string::npos;
    if (!resolve) {
      EXPECT_EQ(loop, sparse_loop);
      EXPECT_GT(dropped, 0u) << "without resolution, landmarks next to the loop are dropped";
      continue;
    }
    EXPECT_EQ(dropped, 0u) << "no landmark is dropped for lying next to the cut";
    // The given anchors keep their order; the added ones sit between them.
    std::vector<std::string> given_in_order;
    for (const std::string& name : loop) {
      if (std::find(sparse_loop.begin(), sparse_loop.end(), name) != sparse_loop.end()) given_in_order.push_back(name);
    }
    EXPECT_EQ(given_in_order, sparse_loop);
    for (const char* name : {"l_shoulder_top", "r_shoulder_top", "l_hip_side", "r_hip_side", "l_ankle_outer", "r_ankle_outer"}) {
      EXPECT_NE(std::find(loop.begin(), loop.end(), name), loop.end()) << name << " should join the loop";
    }
    for (const json& landmark : report["landmarks"]) {
      const std::string role = landmark["constrains"].get<std::string>();
      EXPECT_EQ(role.find("unused"), std::string::npos) << landmark["name"] << ": " << role;
    }
    EXPECT_EQ(report["foldovers"], 0);
  }
}

}  // namespace rigcook::clone
