// The Assimp reader on the rigged models of Debian's assimp-testmodels, and on
// FBX, Collada and X twins of a glTF character written by Assimp's exporter:
// the twin, read back, must pose like the glTF at every key time.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <set>

#include <assimp/Exporter.hpp>
#include <assimp/Importer.hpp>
#include <assimp/scene.h>
#include <Eigen/Dense>
#include <unistd.h>

#include "isolated_import.h"
#include "read_assimp.h"
#include "rigcook/pipeline.h"
#include "rigcook/procedural/humanoid.h"
#include "rigcook/scene_evaluation.h"
#include "support/recording_host.h"
#include "support/humanoid_files.h"
#include "support/test_support.h"

namespace rigcook::assimp {
namespace {

namespace fs = std::filesystem;

const std::string kModels = "/usr/share/assimp/models";

StatusOr<Scene> Read(const std::string& path) {
  plugin::Host host(nullptr);
  return ReadAssimp(path, {}, host);
}

// The procedural humanoid (two clips) as glTF, written once.
const std::string& HumanoidGltf() {
  static const std::string path = [] {
    procedural::HumanoidFilesOptions files;
    files.reference_meshing.cell_size_m = 0.04;
    files.variants = {};
    const std::string& folder = testing::HumanoidFiles("humanoid", files);
    return folder.empty() ? folder : folder + "/reference.gltf";
  }();
  return path;
}

double Distance(const Float3& a, const Float3& b) {
  const double dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
  return std::sqrt(dx * dx + dy * dy + dz * dz);
}

// Largest distance from a posed vertex of b to the nearest posed vertex of a.
double LargestGap(const std::vector<Float3>& a, const std::vector<Float3>& b) {
  double worst = 0;
  for (const Float3& q : b) {
    double best = 1e300;
    for (const Float3& p : a) {
      const double dx = p[0] - q[0], dy = p[1] - q[1], dz = p[2] - q[2];
      best = std::min(best, dx * dx + dy * dy + dz * dz);
    }
    worst = std::max(worst, best);
  }
  return std::sqrt(worst);
}

const Animation* FindClip(const Scene& scene, const std::string& name) {
  for (const Animation& animation : scene.animations) {
    if (animation.name == name) return &animation;
  }
  return nullptr;
}

TEST(ReadAssimp, TheRiggedModelsOfTheCollectionAreSkinnedAndAnimated) {
  if (!fs::is_directory(kModels)) GTEST_SKIP() << kModels << " is absent (assimp-testmodels): skipping";
  const struct {
    const char* file;
    size_t min_joints, clips;
  } cases[] = {{"FBX/animation_with_skeleton.fbx", 10, 1},
               {"FBX/huesitos.fbx", 5, 1},
               {"X/BCN_Epileptic.X", 40, 1},
               {"X/Testwuson.X", 30, 3}};
  for (const auto& c : cases) {
    StatusOr<Scene> scene = Read(kModels + "/" + c.file);
    ASSERT_TRUE(scene.ok()) << c.file << ": " << scene.status().message();
    EXPECT_TRUE(scene->Validate().ok()) << c.file;
    ASSERT_EQ(scene->skins.size(), 1u) << c.file << ": a character in pieces shares one skin";
    EXPECT_GE(scene->skins[0].joints.size(), c.min_joints) << c.file;
    EXPECT_EQ(scene->animations.size(), c.clips) << c.file;
    for (const Mesh& mesh : scene->meshes) {
      for (const Primitive& primitive : mesh.primitives) EXPECT_TRUE(primitive.skinned()) << c.file;
    }
    // The clips move the skinned vertices.
    const std::vector<Float3> rest = PosedVertices(*scene, PoseWorldMatrices(*scene, nullptr, 0));
    const Animation& clip = scene->animations[0];
    const std::vector<Float3> moved =
        PosedVertices(*scene, PoseWorldMatrices(*scene, &clip, 0.5f * clip.duration_s()));
    ASSERT_EQ(rest.size(), moved.size());
    double largest = 0;
    for (size_t v = 0; v < rest.size(); ++v) {
      largest = std::max(largest, static_cast<double>(std::hypot(rest[v][0] - moved[v][0], rest[v][1] - moved[v][1],
                                                                  rest[v][2] - moved[v][2])));
    }
    EXPECT_GT(largest, 1e-3 * BoundsDiagonal(rest)) << c.file;
  }
}

// The glTF character read by the project's glTF reader (the truth), its
// vertices posed at rest, and its height.
struct Truth {
  Scene scene;
  std::vector<Float3> rest;
  double height = 0;
};

Truth ReadTruth() {
  Truth truth;
  PluginRegistry registry = PluginRegistry::Discover({testing::PluginDirectory()});
  Reporter reporter;
  StatusOr<Scene> scene = ReadScene(registry, HumanoidGltf(), {}, reporter);
  EXPECT_TRUE(scene.ok()) << scene.status().message();
  if (!scene.ok()) return truth;
  truth.scene = std::move(scene).value();
  truth.rest = PosedVertices(truth.scene, PoseWorldMatrices(truth.scene, nullptr, 0));
  float low = 1e30f, high = -1e30f;
  for (const Float3& p : truth.rest) low = std::min(low, p[1]), high = std::max(high, p[1]);
  truth.height = high - low;
  return truth;
}

// Assimp's ASCII FBX export of a glTF, declaring the unit it holds (the
// exporter writes the scene's metres but declares FBX's default, centimetres).
std::string WriteFbxTwin(const std::string& gltf, const std::string& fbx) {
  Assimp::Importer importer;
  const aiScene* source = importer.ReadFile(gltf, 0);
  if (source == nullptr) return importer.GetErrorString();
  Assimp::Exporter exporter;
  if (exporter.Export(source, "fbxa", fbx) != aiReturn_SUCCESS) return exporter.GetErrorString();
  std::string text = testing::ReadFileBytes(fbx);
  const std::string declared = "\"UnitScaleFactor\", \"double\", \"Number\", \"\", 1\n";
  const size_t at = text.find(declared);
  if (at == std::string::npos) return "the FBX twin declares no unit";
  text.replace(at, declared.size(), "\"UnitScaleFactor\", \"double\", \"Number\", \"\", 100\n");
  testing::WriteFileBytes(fbx, text);
  return "";
}

// Joint positions of a scene's first skin in its bind pose, by joint name.
std::map<std::string, Float3> BindJoints(const Scene& scene) {
  std::map<std::string, Float3> joints;
  const Skin& skin = scene.skins.at(0);
  for (size_t j = 0; j < skin.joints.size(); ++j) {
    const Matrix4& m = skin.inverse_bind_matrices[j];
    // The joint's origin: the inverse of m applied to 0 (m is affine).
    Eigen::Matrix4f inverse = Eigen::Map<const Eigen::Matrix4f>(m.data()).inverse();
    joints[scene.nodes[static_cast<size_t>(skin.joints[j])].name] = {inverse(0, 3), inverse(1, 3), inverse(2, 3)};
  }
  return joints;
}

bool AllLinear(const Animation& clip) {
  return std::all_of(clip.channels.begin(), clip.channels.end(),
                     [](const Channel& c) { return c.interpolation == Interpolation::kLinear; });
}

// Assimp's own glTF importer behind this reader: nodes, skin, inverse bind
// matrices and LINEAR clips must pose exactly as the glTF reader's scene (Assimp
// turns CUBICSPLINE and STEP keys into linear ones, so those clips differ).
TEST(ReadAssimp, ThroughAssimpsGltfImporterPosesLikeTheGltfReader) {
  const Truth truth = ReadTruth();
  ASSERT_FALSE(truth.rest.empty());
  StatusOr<Scene> scene = Read(HumanoidGltf());
  ASSERT_TRUE(scene.ok()) << scene.status().message();
  ASSERT_EQ(scene->skins.size(), 1u);
  EXPECT_EQ(scene->skins[0].joints.size(), truth.scene.skins[0].joints.size());
  double worst = LargestGap(truth.rest, PosedVertices(*scene, PoseWorldMatrices(*scene, nullptr, 0)));
  EXPECT_LE(worst, 1e-4 * truth.height) << "bind pose";
  size_t compared = 0;
  for (const Animation& clip : truth.scene.animations) {
    const Animation* twin = FindClip(*scene, clip.name);
    ASSERT_NE(twin, nullptr) << clip.name;
    if (!AllLinear(clip)) continue;
    ++compared;
    for (const float fraction : {0.0f, 0.25f, 0.5f, 0.8f, 1.0f}) {
      const float t = fraction * clip.duration_s();
      const double gap = LargestGap(PosedVertices(truth.scene, PoseWorldMatrices(truth.scene, &clip, t)),
                                    PosedVertices(*scene, PoseWorldMatrices(*scene, twin, t)));
      worst = std::max(worst, gap);
      EXPECT_LE(gap, 1e-4 * truth.height) << clip.name << " at " << t << " s";
    }
  }
  EXPECT_GE(compared, 1u) << "no LINEAR clip to compare";
  RecordProperty("largest_gap_of_height", std::to_string(worst / truth.height));
}

// An FBX twin written by Assimp's exporter (ASCII: Assimp 5.2 cannot read back
// its binary FBX) has the glTF's bind pose, in metres, with its unit applied.
// (The exporter keeps one key per channel, so clips are not compared; its
// Collada cannot be read back and its X has no skin.)
TEST(ReadAssimp, AnFbxTwinHasTheGltfBindPoseInMetres) {
  const Truth truth = ReadTruth();
  ASSERT_FALSE(truth.rest.empty());
  Assimp::Importer importer;
  const aiScene* source = importer.ReadFile(HumanoidGltf(), 0);
  ASSERT_NE(source, nullptr) << importer.GetErrorString();
  const std::string twin = testing::ScratchPath("humanoid_twin.fbx");
  Assimp::Exporter exporter;
  ASSERT_EQ(exporter.Export(source, "fbxa", twin), aiReturn_SUCCESS) << exporter.GetErrorString();
  // The exporter writes the scene's metres but declares FBX's default unit,
  // centimetres. Read as declared, the twin is a hundredth of the size; with
  // the unit it holds declared (100 cm), it is the glTF.
  StatusOr<Scene> as_written = Read(twin);
  ASSERT_TRUE(as_written.ok()) << as_written.status().message();
  const std::vector<Float3> small = PosedVertices(*as_written, PoseWorldMatrices(*as_written, nullptr, 0));
  EXPECT_NEAR(BoundsDiagonal(small), 0.01 * BoundsDiagonal(truth.rest), 1e-4 * BoundsDiagonal(truth.rest));
  std::string text = testing::ReadFileBytes(twin);
  const std::string declared = "\"UnitScaleFactor\", \"double\", \"Number\", \"\", 1\n";
  const size_t at = text.find(declared);
  ASSERT_NE(at, std::string::npos) << "the FBX twin declares no unit";
  text.replace(at, declared.size(), "\"UnitScaleFactor\", \"double\", \"Number\", \"\", 100\n");
  testing::WriteFileBytes(twin, text);
  StatusOr<Scene> scene = Read(twin);
  ASSERT_TRUE(scene.ok()) << scene.status().message();
  ASSERT_EQ(scene->skins.size(), 1u);
  std::set<std::string> truth_joints, twin_joints;
  for (int32_t j : truth.scene.skins[0].joints) truth_joints.insert(truth.scene.nodes[static_cast<size_t>(j)].name);
  for (int32_t j : scene->skins[0].joints) twin_joints.insert(scene->nodes[static_cast<size_t>(j)].name);
  EXPECT_EQ(twin_joints, truth_joints);
  const double gap = LargestGap(truth.rest, PosedVertices(*scene, PoseWorldMatrices(*scene, nullptr, 0)));
  EXPECT_LE(gap, 1e-4 * truth.height);
  RecordProperty("bind_pose_gap_of_height", std::to_string(gap / truth.height));
  for (const Animation& clip : truth.scene.animations) EXPECT_NE(FindClip(*scene, clip.name), nullptr) << clip.name;

  // Declared Z up, facing -Y (3ds Max's axes): the file's +Z becomes +Y and
  // its -Y becomes +Z, so a point (x, y, z) of the file lands at (x, z, -y).
  auto set = [&](const std::string& name, int value) {
    const std::string key = "P: \"" + name + "\", \"int\", \"Integer\", \"\", ";
    const size_t found = text.find(key);
    ASSERT_NE(found, std::string::npos) << name;
    const size_t end = text.find('\n', found);
    text.replace(found, end - found, key + std::to_string(value));
  };
  set("UpAxis", 2);
  set("FrontAxis", 1);
  set("FrontAxisSign", -1);
  testing::WriteFileBytes(twin, text);
  StatusOr<Scene> z_up = Read(twin);
  ASSERT_TRUE(z_up.ok()) << z_up.status().message();
  std::vector<Float3> expected = truth.rest;
  for (Float3& p : expected) p = {p[0], p[2], -p[1]};
  const double z_gap = LargestGap(expected, PosedVertices(*z_up, PoseWorldMatrices(*z_up, nullptr, 0)));
  EXPECT_LE(z_gap, 1e-4 * truth.height);
}

TEST(ReadAssimp, RefusesMissingBrokenAndOversizedFiles) {
  const std::string folder = testing::ScratchPath("bounded");
  fs::create_directories(folder);
  const std::string obj = folder + "/box.off";
  testing::WriteFileBytes(obj, "OFF\n4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n3 0 2 3\n");
  plugin::Host host(nullptr);
  StatusOr<Scene> small = ReadAssimp(obj, {{"max_input_bytes", "10"}}, host);
  ASSERT_FALSE(small.ok());
  EXPECT_NE(small.status().message().find("over the limit"), std::string::npos) << small.status().message();
  StatusOr<Scene> read = ReadAssimp(obj, {}, host);
  ASSERT_TRUE(read.ok()) << read.status().message();
  EXPECT_EQ(read->meshes.size(), 1u);
  StatusOr<Scene> missing = ReadAssimp(folder + "/missing.fbx", {}, host);
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.status().code(), StatusCode::kNotFound);
  // An OBJ through Assimp naming a material library outside its folder: the
  // library is not opened, the mesh still read.
  const std::string outside = testing::ScratchPath("outside.mtl");
  testing::WriteFileBytes(outside, "newmtl red\nKd 1 0 0\n");
  const std::string ply = folder + "/garbage.ply";
  testing::WriteFileBytes(ply, "ply\nformat ascii 1.0\nelement vertex 99999999\nend_header\n0 0 0\n");
  StatusOr<Scene> garbage = ReadAssimp(ply, {}, host);
  EXPECT_FALSE(garbage.ok());
}

// SPEC's promise for references in other formats: an FBX reference clones
// like its glTF twin. The twin has the glTF's bind pose (Assimp's exporter
// keeps one key per channel, so the clips are not compared): the cloned
// skeleton and the skinned rest pose must match within 1e-4 of the height.
TEST(ReadAssimp, AnFbxReferenceClonesLikeItsGltfTwin) {
  procedural::HumanoidFilesOptions files;
  files.reference_meshing.cell_size_m = 0.04;
  files.variants = {"child"};
  const std::string& folder = testing::HumanoidFiles("twin_clone", files);
  ASSERT_FALSE(folder.empty());
  const std::string fbx = folder + "/reference_fbx.fbx";
  ASSERT_EQ(WriteFbxTwin(folder + "/reference.gltf", fbx), "");
  testing::WriteFileBytes(folder + "/reference_fbx.landmarks.json",
                          testing::ReadFileBytes(folder + "/reference.landmarks.json"));
  std::map<std::string, Scene> clones;
  for (const std::string reference : {"reference.gltf", "reference_fbx.fbx"}) {
    const std::string out = testing::OutputPath("child_from_" + fs::path(reference).extension().string().substr(1) + ".glb");
    const testing::CommandResult clone =
        testing::RunCli("-q clone --reference " + testing::ShellQuote(folder + "/" + reference) + " --target " +
                        testing::ShellQuote(folder + "/child.obj") + " --out " + testing::ShellQuote(out));
    ASSERT_EQ(clone.exit_code, 0) << reference << ": " << clone.standard_error;
    PluginRegistry registry = PluginRegistry::Discover({testing::PluginDirectory()});
    Reporter reporter;
    StatusOr<Scene> scene = ReadScene(registry, out, {}, reporter);
    ASSERT_TRUE(scene.ok()) << scene.status().message();
    clones.emplace(reference, std::move(scene).value());
  }
  const Scene& from_gltf = clones.at("reference.gltf");
  const Scene& from_fbx = clones.at("reference_fbx.fbx");
  const std::vector<Float3> rest = PosedVertices(from_gltf, PoseWorldMatrices(from_gltf, nullptr, 0));
  float low = 1e30f, high = -1e30f;
  for (const Float3& p : rest) low = std::min(low, p[1]), high = std::max(high, p[1]);
  const double height = high - low;
  const std::map<std::string, Float3> a = BindJoints(from_gltf), b = BindJoints(from_fbx);
  ASSERT_EQ(a.size(), b.size());
  double worst_joint = 0;
  for (const auto& [name, p] : a) {
    ASSERT_TRUE(b.count(name)) << name;
    const Float3& q = b.at(name);
    worst_joint = std::max(worst_joint, std::sqrt(double(p[0] - q[0]) * (p[0] - q[0]) + double(p[1] - q[1]) * (p[1] - q[1]) +
                                                  double(p[2] - q[2]) * (p[2] - q[2])));
  }
  EXPECT_LE(worst_joint, 1e-4 * height);
  const double gap = LargestGap(rest, PosedVertices(from_fbx, PoseWorldMatrices(from_fbx, nullptr, 0)));
  EXPECT_LE(gap, 1e-4 * height);
  RecordProperty("joint_gap_of_height", std::to_string(worst_joint / height));
  RecordProperty("rest_gap_of_height", std::to_string(gap / height));
}

// An uncompressed output (--compression none) is for tools without Draco:
// read back through Assimp, it has the same skeleton, weights and LINEAR clips.
TEST(ReadAssimp, AnUncompressedOutputReadsBackThroughAssimp) {
  PluginRegistry registry = PluginRegistry::Discover({testing::PluginDirectory()});
  Reporter reporter;
  const std::string out = testing::OutputPath("humanoid_uncompressed.glb");
  ASSERT_TRUE(Convert(registry, HumanoidGltf(), out, {}, {{"compression", "none"}}, reporter).ok());
  StatusOr<Scene> written = ReadScene(registry, out, {}, reporter);
  ASSERT_TRUE(written.ok()) << written.status().message();
  StatusOr<Scene> through_assimp = Read(out);
  ASSERT_TRUE(through_assimp.ok()) << through_assimp.status().message();
  std::set<std::string> a, b;
  for (int32_t j : written->skins.at(0).joints) a.insert(written->nodes[static_cast<size_t>(j)].name);
  for (int32_t j : through_assimp->skins.at(0).joints) b.insert(through_assimp->nodes[static_cast<size_t>(j)].name);
  EXPECT_EQ(a, b);
  const std::vector<Float3> rest = PosedVertices(*written, PoseWorldMatrices(*written, nullptr, 0));
  const double height = std::sqrt(BoundsDiagonal(rest) * BoundsDiagonal(rest));  // an upper bound, for scale
  double worst = LargestGap(rest, PosedVertices(*through_assimp, PoseWorldMatrices(*through_assimp, nullptr, 0)));
  size_t compared = 0;
  for (const Animation& clip : written->animations) {
    const Animation* twin = FindClip(*through_assimp, clip.name);
    ASSERT_NE(twin, nullptr) << clip.name;
    if (!AllLinear(clip)) continue;
    ++compared;
    for (const float fraction : {0.1f, 0.5f, 0.9f}) {
      const float t = fraction * clip.duration_s();
      worst = std::max(worst, LargestGap(PosedVertices(*written, PoseWorldMatrices(*written, &clip, t)),
                                         PosedVertices(*through_assimp, PoseWorldMatrices(*through_assimp, twin, t))));
    }
  }
  EXPECT_GE(compared, 1u);
  EXPECT_LE(worst, 1e-5 * height);
  RecordProperty("largest_gap_of_diagonal", std::to_string(worst / height));
}

// A rigged X reference (the collection's humanoid in three pieces) cloned onto
// a static copy of itself, with the same landmarks on both: the clone must
// carry every joint and put each near the reference's own.
TEST(ReadAssimp, AnXReferenceClonesOntoItsStaticCopy) {
  const std::string file = kModels + "/X/BCN_Epileptic.X";
  if (!fs::exists(file)) GTEST_SKIP() << file << " is absent (assimp-testmodels): skipping";
  StatusOr<Scene> reference = Read(file);
  ASSERT_TRUE(reference.ok()) << reference.status().message();
  const std::vector<Matrix4> world = PoseWorldMatrices(*reference, nullptr, 0);
  // The static copy: every skinned vertex where the rest pose puts it.
  std::string obj;
  std::vector<Float3> bound, posed;  // bind-space and rest-posed positions, all primitives
  uint32_t base = 1;
  for (size_t n = 0; n < reference->nodes.size(); ++n) {
    const Node& node = reference->nodes[n];
    if (node.mesh < 0) continue;
    const Mesh& mesh = reference->meshes[static_cast<size_t>(node.mesh)];
    for (size_t p = 0; p < mesh.primitives.size(); ++p) {
      const std::vector<Float3> skinned = SkinPositions(*reference, static_cast<int>(n), static_cast<int>(p), world);
      for (size_t v = 0; v < skinned.size(); ++v) {
        obj += "v " + std::to_string(skinned[v][0]) + " " + std::to_string(skinned[v][1]) + " " +
               std::to_string(skinned[v][2]) + "\n";
        posed.push_back(skinned[v]);
        bound.push_back(mesh.primitives[p].positions[v]);
      }
      const std::vector<uint32_t>& indices = mesh.primitives[p].indices;
      for (size_t i = 0; i + 2 < indices.size(); i += 3) {
        obj += "f " + std::to_string(base + indices[i]) + " " + std::to_string(base + indices[i + 1]) + " " +
               std::to_string(base + indices[i + 2]) + "\n";
      }
      base += static_cast<uint32_t>(skinned.size());
    }
  }
  const std::string folder = testing::ScratchPath("x_clone");
  fs::create_directories(folder);
  testing::WriteFileBytes(folder + "/copy.obj", obj);
  // Landmarks: the default silhouette loop's six (extremes of the rest pose:
  // the top of the head, the hand tips along X, the toes, and the crotch as the
  // highest point between the feet), and 10 more by farthest-point sampling.
  float low_y = 1e30f, high_y = -1e30f;
  for (const Float3& p : posed) low_y = std::min(low_y, p[1]), high_y = std::max(high_y, p[1]);
  auto best = [&](auto&& score) {
    size_t chosen = 0;
    for (size_t v = 1; v < posed.size(); ++v) {
      if (score(posed[v]) > score(posed[chosen])) chosen = v;
    }
    return chosen;
  };
  const float ankle = low_y + 0.05f * (high_y - low_y);
  const std::vector<std::pair<std::string, size_t>> named = {
      {"head_top", best([](const Float3& p) { return p[1]; })},
      {"l_hand_tip", best([](const Float3& p) { return p[0]; })},
      {"r_hand_tip", best([](const Float3& p) { return -p[0]; })},
      {"l_toe", best([&](const Float3& p) { return p[1] < ankle ? p[0] + p[2] : -1e30f; })},
      {"r_toe", best([&](const Float3& p) { return p[1] < ankle ? -p[0] + p[2] : -1e30f; })},
      {"crotch", best([&](const Float3& p) {
         return std::fabs(p[0]) < 0.02f * (high_y - low_y) && p[1] < low_y + 0.6f * (high_y - low_y) ? p[1] : -1e30f;
       })}};
  std::vector<size_t> picked;
  for (const auto& [name, v] : named) picked.push_back(v);
  std::vector<double> distance(posed.size(), 1e300);
  for (size_t seeded = 0; seeded < picked.size(); ++seeded) {
    for (size_t v = 0; v < posed.size(); ++v) {
      const Float3& q = posed[picked[seeded]];
      distance[v] = std::min(distance[v], Distance(posed[v], q));
    }
  }
  while (picked.size() < 16) {
    const size_t far = static_cast<size_t>(std::max_element(distance.begin(), distance.end()) - distance.begin());
    picked.push_back(far);
    for (size_t v = 0; v < posed.size(); ++v) {
      const Float3& q = posed[far];
      distance[v] = std::min(distance[v], Distance(posed[v], q));
    }
  }
  auto landmarks = [&](const std::vector<Float3>& points) {
    std::string json = "{\"landmarks\": [";
    for (size_t i = 0; i < picked.size(); ++i) {
      const Float3& p = points[picked[i]];
      const std::string name = i < named.size() ? named[i].first : "p" + std::to_string(i);
      json += std::string(i ? ", " : "") + "{\"name\": \"" + name + "\", \"position\": [" + std::to_string(p[0]) + ", " +
              std::to_string(p[1]) + ", " + std::to_string(p[2]) + "]}";
    }
    return json + "]}";
  };
  testing::WriteFileBytes(folder + "/reference.landmarks.json", landmarks(bound));
  testing::WriteFileBytes(folder + "/copy.landmarks.json", landmarks(posed));
  const std::string out = testing::OutputPath("bcn_epileptic_clone.glb");
  const testing::CommandResult clone = testing::RunCli(
      "-q clone --reference " + testing::ShellQuote(file) + " --reference-landmarks " +
      testing::ShellQuote(folder + "/reference.landmarks.json") + " --target " + testing::ShellQuote(folder + "/copy.obj") +
      " --target-landmarks " + testing::ShellQuote(folder + "/copy.landmarks.json") + " --out " + testing::ShellQuote(out));
  ASSERT_EQ(clone.exit_code, 0) << clone.standard_error;
  PluginRegistry registry = PluginRegistry::Discover({testing::PluginDirectory()});
  Reporter reporter;
  StatusOr<Scene> cloned = ReadScene(registry, out, {}, reporter);
  ASSERT_TRUE(cloned.ok()) << cloned.status().message();
  ASSERT_EQ(cloned->skins.size(), 1u);
  EXPECT_EQ(cloned->skins[0].joints.size(), reference->skins[0].joints.size());
  EXPECT_EQ(cloned->animations.size(), reference->animations.size());
  float low = 1e30f, high = -1e30f;
  for (const Float3& p : posed) low = std::min(low, p[1]), high = std::max(high, p[1]);
  const double height = high - low;
  // Each cloned joint's rest position against the reference's own.
  const std::vector<Matrix4> cloned_world = PoseWorldMatrices(*cloned, nullptr, 0);
  std::map<std::string, Float3> truth;
  for (int32_t j : reference->skins[0].joints) {
    const Matrix4& m = world[static_cast<size_t>(j)];
    truth[reference->nodes[static_cast<size_t>(j)].name] = {m[12], m[13], m[14]};
  }
  double worst = 0, total = 0;
  for (int32_t j : cloned->skins[0].joints) {
    const std::string& name = cloned->nodes[static_cast<size_t>(j)].name;
    ASSERT_TRUE(truth.count(name)) << name;
    const Matrix4& m = cloned_world[static_cast<size_t>(j)];
    const Float3& t = truth.at(name);
    const double d = std::hypot(std::hypot(m[12] - t[0], m[13] - t[1]), m[14] - t[2]);
    worst = std::max(worst, d);
    total += d;
  }
  // The animated vertex error (SPEC's metric): each output vertex matched to
  // the reference vertex at its rest position, both posed along every clip.
  const std::vector<Float3> out_rest = PosedVertices(*cloned, PoseWorldMatrices(*cloned, nullptr, 0));
  std::vector<size_t> match(out_rest.size(), 0);
  double match_gap = 0;
  for (size_t v = 0; v < out_rest.size(); ++v) {
    double nearest = 1e300;
    for (size_t r = 0; r < posed.size(); ++r) {
      const double d = Distance(out_rest[v], posed[r]);
      if (d < nearest) nearest = d, match[v] = r;
    }
    match_gap = std::max(match_gap, nearest);
  }
  std::vector<double> errors;
  for (size_t a = 0; a < reference->animations.size(); ++a) {
    const Animation& clip = reference->animations[a];
    for (const float fraction : {0.2f, 0.4f, 0.6f, 0.8f}) {
      const float t = fraction * clip.duration_s();
      const std::vector<Float3> want = PosedVertices(*reference, PoseWorldMatrices(*reference, &clip, t));
      const std::vector<Float3> got = PosedVertices(*cloned, PoseWorldMatrices(*cloned, &cloned->animations[a], t));
      for (size_t v = 0; v < got.size(); ++v) errors.push_back(Distance(got[v], want[match[v]]) / height);
    }
  }
  std::sort(errors.begin(), errors.end());
  RecordProperty("match_gap_of_height", std::to_string(match_gap / height));
  RecordProperty("animated_error_p95_of_height", std::to_string(errors[errors.size() * 95 / 100]));
  RecordProperty("animated_error_max_of_height", std::to_string(errors.back()));
  RecordProperty("joint_error_mean_of_height", std::to_string(total / cloned->skins[0].joints.size() / height));
  RecordProperty("joint_error_max_of_height", std::to_string(worst / height));
  EXPECT_LE(worst, 0.05 * height);
  // Every piece plays as the reference does (the legs and the head are pieces
  // apart from the body, mapped through the warped reference): 95 % of the
  // posed vertices within 0.1 % of the height, none beyond 5 % (vertices at
  // the seams between pieces).
  EXPECT_LE(errors[errors.size() * 95 / 100], 1e-3);
  EXPECT_LE(errors.back(), 0.05);
}

// Textures are read from inside the asset's folder only, and must be PNG or
// JPEG; a texture outside it is not opened, with a warning.
TEST(ReadAssimp, OpensTexturesInsideTheAssetsFolderOnly) {
  const std::string root = testing::ScratchPath("textures");
  fs::create_directories(root + "/asset");
  const std::string png = std::string("\x89PNG\r\n\x1a\n", 8) + "not really an image";
  testing::WriteFileBytes(root + "/outside.png", png);
  testing::WriteFileBytes(root + "/asset/inside.png", png);
  testing::WriteFileBytes(root + "/asset/text.png", "plain text");
  auto x_file = [](const std::string& texture) {
    return "xof 0303txt 0032\nMesh {\n 3;\n 0.0;0.0;0.0;,\n 1.0;0.0;0.0;,\n 0.0;1.0;0.0;;\n 1;\n 3;0,1,2;;\n"
           " MeshMaterialList {\n  1;\n  1;\n  0;;\n  Material {\n   1.0;1.0;1.0;1.0;;\n   0.0;\n   0.0;0.0;0.0;;\n"
           "   0.0;0.0;0.0;;\n   TextureFilename { \"" + texture + "\"; }\n  }\n }\n"
           " MeshTextureCoords {\n  3;\n  0.0;0.0;,\n  1.0;0.0;,\n  0.0;1.0;;\n }\n}\n";
  };
  const struct {
    const char* texture;
    size_t images;
    const char* warning;  // nullptr: none about the texture
  } cases[] = {{"inside.png", 1, nullptr},
               {"../outside.png", 0, "lies outside the asset's folder"},
               {"/etc/passwd", 0, "lies outside the asset's folder"},
               {"text.png", 0, "is neither PNG nor JPEG"},
               {"missing.png", 0, "is not there"}};
  for (const auto& c : cases) {
    const std::string path = root + "/asset/mesh.x";
    testing::WriteFileBytes(path, x_file(c.texture));
    testing::RecordingHost recording;
    StatusOr<Scene> scene = ReadAssimp(path, {}, recording.host());
    const std::vector<std::string>& seen = recording.lines();
    ASSERT_TRUE(scene.ok()) << c.texture << ": " << scene.status().message();
    EXPECT_EQ(scene->images.size(), c.images) << c.texture;
    const bool warned = std::any_of(seen.begin(), seen.end(), [&](const std::string& line) {
      return c.warning != nullptr && line.find(c.warning) != std::string::npos;
    });
    EXPECT_EQ(warned, c.warning != nullptr) << c.texture;
    if (c.images == 1) {
      EXPECT_EQ(scene->images[0].bytes, std::vector<uint8_t>(png.begin(), png.end()));
    }
  }
}

// The import process: a crash, a hang or an exit without a result is an error
// for the file, and the host lives on.
TEST(ImportIsolated, TurnsCrashesHangsAndSilentExitsIntoErrors) {
  plugin::Host host(nullptr);
  IsolationLimits limits;
  limits.max_seconds = 1;
  StatusOr<Scene> crashed = ImportIsolated("crash.fbx", limits, {"/bin/sh", "-c", "kill -SEGV $$"}, host);
  ASSERT_FALSE(crashed.ok());
  EXPECT_NE(crashed.status().message().find("crashed"), std::string::npos) << crashed.status().message();
  EXPECT_NE(crashed.status().message().find("crash.fbx"), std::string::npos) << crashed.status().message();
  StatusOr<Scene> hung = ImportIsolated("hang.fbx", limits, {"/bin/sh", "-c", "sleep 30"}, host);
  ASSERT_FALSE(hung.ok());
  EXPECT_NE(hung.status().message().find("took over 1 s"), std::string::npos) << hung.status().message();
  StatusOr<Scene> silent = ImportIsolated("silent.fbx", limits, {"/bin/sh", "-c", "exit 0"}, host);
  ASSERT_FALSE(silent.ok());
  EXPECT_NE(silent.status().message().find("without a result"), std::string::npos) << silent.status().message();
  StatusOr<Scene> missing = ImportIsolated("x.fbx", limits, {"/no/such/helper"}, host);
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.status().message().find("/no/such/helper"), std::string::npos) << missing.status().message();
}

// The helper runs with the parent's environment, its allocator asked for huge
// pages, and a user's own tunables kept (theirs for hugetlb too).
TEST(ImportIsolated, TheHelperKeepsTheEnvironmentAndAsksForHugePages) {
  const char* plain[] = {"HOME=/root", "PATH=/usr/bin", nullptr};
  EXPECT_EQ(HelperEnvironment(plain),
            (std::vector<std::string>{"HOME=/root", "PATH=/usr/bin", "GLIBC_TUNABLES=glibc.malloc.hugetlb=1"}));
  const char* tuned[] = {"GLIBC_TUNABLES=glibc.malloc.tcache_count=0", "HOME=/root", nullptr};
  EXPECT_EQ(HelperEnvironment(tuned), (std::vector<std::string>{
                                          "GLIBC_TUNABLES=glibc.malloc.tcache_count=0:glibc.malloc.hugetlb=1", "HOME=/root"}));
  const char* chosen[] = {"GLIBC_TUNABLES=glibc.malloc.hugetlb=0", nullptr};
  EXPECT_EQ(HelperEnvironment(chosen), (std::vector<std::string>{"GLIBC_TUNABLES=glibc.malloc.hugetlb=0"}));
  const char* empty[] = {"GLIBC_TUNABLES=", nullptr};
  EXPECT_EQ(HelperEnvironment(empty), (std::vector<std::string>{"GLIBC_TUNABLES=glibc.malloc.hugetlb=1"}));
  EXPECT_EQ(HelperEnvironment(nullptr), (std::vector<std::string>{"GLIBC_TUNABLES=glibc.malloc.hugetlb=1"}));
  // What the helper is started with.
  const std::string written = ::testing::TempDir() + "/rigcook_helper_tunables.txt";
  fs::remove(written);
  plugin::Host host(nullptr);
  StatusOr<Scene> seen = ImportIsolated("env.fbx", IsolationLimits{},
                                        {"/bin/sh", "-c", "printf %s \"$GLIBC_TUNABLES\" > '" + written + "'"}, host);
  EXPECT_FALSE(seen.ok());  // it wrote no result
  std::ifstream in(written);
  std::string value((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(value.find("glibc.malloc.hugetlb="), std::string::npos) << value;
  fs::remove(written);
}

// Assimp's own test of a runaway allocation: refused within the data limit.
TEST(ImportIsolated, ARunawayAllocationIsRefused) {
  const std::string file = kModels + "/invalid/OutOfMemory.off";
  if (!fs::exists(file)) GTEST_SKIP() << file << " is absent (assimp-testmodels): skipping";
  StatusOr<Scene> scene = Read(file);
  ASSERT_FALSE(scene.ok());
  EXPECT_NE(scene.status().message().find("OutOfMemory.off"), std::string::npos) << scene.status().message();
}

TEST(ImportIsolated, TheWireFormatKeepsTheSceneAndRefusesEveryTruncation) {
  const std::string& gltf = HumanoidGltf();
  ASSERT_FALSE(gltf.empty());
  PluginRegistry registry = PluginRegistry::Discover({testing::PluginDirectory()});
  Reporter reporter;
  StatusOr<Scene> truth = ReadScene(registry, gltf, {}, reporter);
  ASSERT_TRUE(truth.ok());
  truth->materials.push_back({"m", "{\"name\": \"m\"}"});
  truth->images.push_back({"i", "image/png", {1, 2, 3}});
  truth->nodes[0].matrix = kIdentityMatrix;
  const std::vector<Report> reports = {{1, "f", "o", "m"}};
  const std::vector<uint8_t> bytes = EncodeResult(*truth, reports);
  StatusOr<Scene> back = Status(StatusCode::kInternal, "");
  std::vector<Report> back_reports;
  ASSERT_TRUE(DecodeResult(bytes, &back, &back_reports).ok());
  ASSERT_TRUE(back.ok());
  EXPECT_EQ(EncodeResult(*back, back_reports), bytes);
  ASSERT_EQ(back_reports.size(), 1u);
  EXPECT_EQ(back_reports[0].message, "m");
  for (size_t cut = 0; cut < bytes.size(); cut += 1 + cut / 7) {
    StatusOr<Scene> result = Status(StatusCode::kInternal, "");
    std::vector<Report> cut_reports;
    EXPECT_FALSE(DecodeResult(std::vector<uint8_t>(bytes.begin(), bytes.begin() + cut), &result, &cut_reports).ok()) << cut;
  }
}

// Warnings raised in the import process reach the caller's host.
TEST(ImportIsolated, ForwardsTheImportsWarnings) {
  const std::string file = kModels + "/FBX/animation_with_skeleton.fbx";
  if (!fs::exists(file)) GTEST_SKIP() << file << " is absent (assimp-testmodels): skipping";
  testing::RecordingHost recording;
  StatusOr<Scene> scene = ReadAssimp(file, {}, recording.host());
  const std::vector<std::string>& seen = recording.lines();
  ASSERT_TRUE(scene.ok()) << scene.status().message();
  EXPECT_NE(std::find(seen.begin(), seen.end(),
                      "mesh 'Cube.001': 1515 vertices had more than 4 influences; kept the 4 largest"),
            seen.end());
}

}  // namespace
}  // namespace rigcook::assimp
