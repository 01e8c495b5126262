// The quality benchmark: rig cloning scored against ground truth with SPEC.md's
// metrics, beside the closest-point baseline most tools use, in one run.
//
//   build/bin/rigcook_bench_quality [--cases remesh,tall_thin,...] [--reference-cell-size M]
//                                   [--variant-cell-size M] [--out DIR] [--boundary-smoothing N]
//                                   [--silhouette-floor F] [--chi-weight W]
//
// Cases come from the procedural humanoid: a rigged, animated reference and
// static variants made by known smooth maps (remeshing, bone-length and girth
// changes) and meshed anew, so every variant vertex has a known pre-image, true
// weights and true joints. The baseline aligns the reference to the target by
// an affine fit of the landmarks and takes each target vertex's weights from
// the closest point of the aligned reference surface, and the joints from the
// same fit. Both rigs are animated with the same retargeted clips and compared
// with the true rig animated the same way.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>
#include <unistd.h>
#include <unordered_map>
#include <vector>

#include <nanoflann.hpp>
#include <nlohmann/json.hpp>

#include <Eigen/Geometry>

#include "assemble_rigged_scene.h"
#include "clone_rig.h"
#include "rig_math.h"
#include "rigcook/file_io.h"
#include "rigcook/mesh_repair.h"
#include "rigcook/pipeline.h"
#include "rigcook/procedural/humanoid.h"
#include "rigcook/scene_evaluation.h"

namespace {

using Json = nlohmann::json;
using rigcook::Scene;

struct Truth {
  double height = 0;
  std::vector<std::string> joint_names;
  std::map<std::string, Eigen::Vector3d> joints;
  std::vector<std::vector<std::pair<int, double>>> weights;  // per OBJ vertex
  std::vector<Eigen::Vector3f> positions;                    // OBJ v order
};

struct Scores {
  double joint_mean = 0, joint_max = 0;  // % of height
  double weight_mean = 0;
  double animated_mean = 0, animated_p95 = 0, animated_max = 0;  // % of height
};

struct CaseResult {
  std::string name;
  double correspondence_mean = 0, correspondence_p95 = 0, correspondence_max = 0;  // % of height
  int vertices = 0;
  Scores clone, baseline;
  int foldovers = 0;
  double residual = 0;
  double clone_seconds = 0;
};

Json ReadJson(const std::string& path) {
  std::vector<uint8_t> bytes = *rigcook::ReadFileBytes(path);
  return Json::parse(bytes.begin(), bytes.end());
}

Truth ReadTruth(const std::string& truth_path, const std::string& obj_path) {
  Truth truth;
  const Json json = ReadJson(truth_path);
  truth.height = json["height_m"].get<double>();
  truth.joint_names = json["joint_names"].get<std::vector<std::string>>();
  for (const auto& [name, p] : json["joints"].items()) truth.joints[name] = Eigen::Vector3d(p[0], p[1], p[2]);
  for (const Json& vertex : json["vertex_weights"]) {
    std::vector<std::pair<int, double>> influences;
    for (const Json& pair : vertex) influences.push_back({pair[0].get<int>(), pair[1].get<double>()});
    truth.weights.push_back(std::move(influences));
  }
  std::vector<uint8_t> bytes = *rigcook::ReadFileBytes(obj_path);
  std::istringstream lines(std::string(bytes.begin(), bytes.end()));
  std::string line;
  while (std::getline(lines, line)) {
    if (line.rfind("v ", 0) != 0) continue;
    Eigen::Vector3f p;
    std::sscanf(line.c_str() + 2, "%f %f %f", &p[0], &p[1], &p[2]);
    truth.positions.push_back(p);
  }
  return truth;
}

struct PositionKey {
  size_t operator()(const Eigen::Vector3f& p) const {
    size_t h = 0;
    for (int k = 0; k < 3; ++k) {
      uint32_t bits;
      std::memcpy(&bits, &p[k], 4);
      h = h * 1000003u ^ bits;
    }
    return h;
  }
};

double Percentile(std::vector<double> values, double fraction) {
  if (values.empty()) return 0;
  const size_t index = std::min(values.size() - 1, static_cast<size_t>(fraction * (values.size() - 1) + 0.5));
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(index), values.end());
  return values[index];
}

// The rigged scene's mesh node (the last node: AssembleRiggedScene appends it).
int MeshNode(const Scene& scene) {
  for (int n = static_cast<int>(scene.nodes.size()) - 1; n >= 0; --n) {
    if (scene.nodes[n].mesh >= 0) return n;
  }
  return -1;
}

// Scores a rigged target against the true rig built the same way.
Scores Score(const Scene& rigged, const Scene& truth_scene, const Truth& truth) {
  Scores scores;
  const rigcook::Skin& skin = rigged.skins[0];
  const std::vector<rigcook::Matrix4> rest = rigcook::ComputeWorldMatrices(rigged);
  std::vector<double> joint_errors;
  for (int node : skin.joints) {
    const std::string& name = rigged.nodes[node].name;
    const auto found = truth.joints.find(name);
    if (found == truth.joints.end()) continue;
    const Eigen::Vector3d p(rest[node][12], rest[node][13], rest[node][14]);
    joint_errors.push_back(100 * (p - found->second).norm() / truth.height);
    if (std::getenv("RIGCOOK_QUALITY_DEBUG")) {
      std::fprintf(stderr, "debug joint %-12s error %.3f%% offset (%+.4f %+.4f %+.4f)\n", name.c_str(), joint_errors.back(),
                   p.x() - found->second.x(), p.y() - found->second.y(), p.z() - found->second.z());
    }
  }
  for (double e : joint_errors) {
    scores.joint_mean += e / joint_errors.size();
    scores.joint_max = std::max(scores.joint_max, e);
  }
  // Weights by joint name, vertex by vertex (both scenes keep the target's vertex order).
  const int mesh_node = MeshNode(rigged);
  const rigcook::Primitive& cloned = rigged.meshes[rigged.nodes[mesh_node].mesh].primitives[0];
  const rigcook::Primitive& exact = truth_scene.meshes[truth_scene.nodes[MeshNode(truth_scene)].mesh].primitives[0];
  double weight_sum = 0;
  for (size_t v = 0; v < cloned.vertex_count(); ++v) {
    std::map<int, double> difference;
    for (int k = 0; k < 4; ++k) {
      difference[cloned.joints[v][k]] += cloned.weights[v][k];
      difference[exact.joints[v][k]] -= exact.weights[v][k];
    }
    double l1 = 0;
    for (const auto& entry : difference) l1 += std::fabs(entry.second);
    weight_sum += 0.5 * l1;
  }
  scores.weight_mean = weight_sum / cloned.vertex_count();
  // Animated positions relative to each side's root joint, at 12 times per clip.
  std::vector<double> errors;
  const int root = skin.joints[0];
  for (size_t a = 0; a < rigged.animations.size(); ++a) {
    const float duration = rigged.animations[a].duration_s();
    for (int step = 0; step < 12; ++step) {
      const float t = duration * step / 12.0f;
      const auto world = rigcook::PoseWorldMatrices(rigged, &rigged.animations[a], t);
      const auto truth_world = rigcook::PoseWorldMatrices(truth_scene, &truth_scene.animations[a], t);
      const auto moved = rigcook::SkinPositions(rigged, mesh_node, 0, world);
      const auto expected = rigcook::SkinPositions(truth_scene, MeshNode(truth_scene), 0, truth_world);
      for (size_t v = 0; v < moved.size(); ++v) {
        Eigen::Vector3d d;
        for (int k = 0; k < 3; ++k) {
          d[k] = (moved[v][k] - world[root][12 + k]) - (expected[v][k] - truth_world[root][12 + k]);
        }
        errors.push_back(100 * d.norm() / truth.height);
      }
    }
  }
  double sum = 0;
  for (double e : errors) {
    sum += e;
    scores.animated_max = std::max(scores.animated_max, e);
  }
  scores.animated_mean = errors.empty() ? 0 : sum / errors.size();
  scores.animated_p95 = Percentile(errors, 0.95);
  return scores;
}

// The placement of a rigged scene's joints (positions and world rotations at rest).
rigcook::clone::RigPlacement PlacementOf(const Scene& rigged, const Scene& reference) {
  rigcook::clone::RigPlacement placement;
  placement.skin = 0;
  const std::vector<rigcook::Matrix4> world = rigcook::ComputeWorldMatrices(rigged);
  for (int node : rigged.skins[0].joints) {
    const Eigen::Matrix4d m = rigcook::clone::ToEigen(world[node]);
    placement.joint_positions.push_back(m.block<3, 1>(0, 3));
    placement.joint_rotations.push_back(rigcook::clone::Orthonormalize(m.topLeftCorner<3, 3>()));
  }
  const std::vector<rigcook::Matrix4> reference_world = rigcook::ComputeWorldMatrices(reference);
  const rigcook::Skin& skin = reference.skins[0];
  placement.bind_to_world = rigcook::clone::ToEigen(reference_world[skin.joints[0]]) *
                            rigcook::clone::ToEigen(skin.inverse_bind_matrices[0]);
  const Eigen::Matrix3d reference_root =
      rigcook::clone::Orthonormalize(rigcook::clone::ToEigen(skin.inverse_bind_matrices[0]).inverse().topLeftCorner<3, 3>());
  placement.frame_rotation = placement.joint_rotations[0] * reference_root.transpose();
  return placement;
}

// The same rig with other joints and weights: the truth, or the baseline.
Scene Rerig(const Scene& reference, const Scene& target, rigcook::clone::RigPlacement placement,
            const std::vector<rigcook::clone::Influences>& influences, double root_motion_scale) {
  placement.root_motion_scale = root_motion_scale;
  rigcook::clone::TargetMeshBinding binding;
  binding.node = 0;
  binding.mesh = 0;
  binding.primitive = 0;
  const rigcook::Primitive& primitive = target.meshes[0].primitives[0];
  binding.positions.resize(static_cast<Eigen::Index>(primitive.vertex_count()), 3);
  for (size_t v = 0; v < primitive.vertex_count(); ++v) {
    for (int k = 0; k < 3; ++k) binding.positions(static_cast<Eigen::Index>(v), k) = primitive.positions[v][k];
  }
  binding.influences = influences;
  rigcook::plugin::Host host(nullptr);
  return *rigcook::clone::AssembleRiggedScene(reference, target, placement, {binding}, host);
}

double HipHeight(const Eigen::Vector3d& hips, const Eigen::MatrixXd& positions) {
  return hips.y() - positions.col(1).minCoeff();
}

Eigen::Vector3d ClosestOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                  const Eigen::Vector3d& c, Eigen::Vector3d* barycentric) {
  // Ericson, Real-Time Collision Detection, 5.1.5.
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) { *barycentric = {1, 0, 0}; return a; }
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) { *barycentric = {0, 1, 0}; return b; }
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    const double v = d1 / (d1 - d3);
    *barycentric = {1 - v, v, 0};
    return a + v * ab;
  }
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) { *barycentric = {0, 0, 1}; return c; }
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    const double w = d2 / (d2 - d6);
    *barycentric = {1 - w, 0, w};
    return a + w * ac;
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    *barycentric = {0, 1 - w, w};
    return b + w * (c - b);
  }
  const double denominator = 1 / (va + vb + vc);
  const double v = vb * denominator, w = vc * denominator;
  *barycentric = {1 - v - w, v, w};
  return a + ab * v + ac * w;
}

// The closest-point baseline: affine landmark fit, then closest-point weights.
Scene Baseline(const Scene& reference, const Scene& target, const rigcook::clone::LandmarkSet& reference_landmarks,
               const rigcook::clone::LandmarkSet& target_landmarks, const rigcook::clone::RigPlacement& cloned_placement,
               double* joint_scale_hips) {
  const size_t count = reference_landmarks.landmarks.size();
  Eigen::MatrixXd design(static_cast<Eigen::Index>(count), 4), goal(static_cast<Eigen::Index>(count), 3);
  for (size_t i = 0; i < count; ++i) {
    const auto& from = reference_landmarks.landmarks[i].position;
    const auto& to = target_landmarks.landmarks[target_landmarks.IndexOf(reference_landmarks.landmarks[i].name)].position;
    design.row(static_cast<Eigen::Index>(i)) << from.x(), from.y(), from.z(), 1;
    goal.row(static_cast<Eigen::Index>(i)) = to.transpose();
  }
  const Eigen::MatrixXd affine = design.colPivHouseholderQr().solve(goal);  // 4 by 3
  auto apply = [&](const Eigen::Vector3d& p) -> Eigen::Vector3d {
    return (Eigen::RowVector4d(p.x(), p.y(), p.z(), 1) * affine).transpose();
  };
  const rigcook::Primitive& body = reference.meshes[0].primitives[0];
  Eigen::MatrixXd aligned(static_cast<Eigen::Index>(body.vertex_count()), 3);
  for (size_t v = 0; v < body.vertex_count(); ++v) {
    aligned.row(static_cast<Eigen::Index>(v)) =
        apply(Eigen::Vector3d(body.positions[v][0], body.positions[v][1], body.positions[v][2])).transpose();
  }
  std::vector<std::vector<int>> faces_of_vertex(body.vertex_count());
  for (size_t t = 0; t < body.triangle_count(); ++t) {
    for (int k = 0; k < 3; ++k) faces_of_vertex[body.indices[3 * t + k]].push_back(static_cast<int>(t));
  }
  using Tree = nanoflann::KDTreeEigenMatrixAdaptor<Eigen::MatrixXd>;
  const Tree tree(3, std::cref(aligned), 10);
  const rigcook::Primitive& shape = target.meshes[0].primitives[0];
  std::vector<rigcook::clone::Influences> influences(shape.vertex_count());
  for (size_t v = 0; v < shape.vertex_count(); ++v) {
    const Eigen::Vector3d q(shape.positions[v][0], shape.positions[v][1], shape.positions[v][2]);
    Eigen::Index nearest[8];
    double distances[8];
    tree.query(q.data(), 8, nearest, distances);
    double best = std::numeric_limits<double>::max();
    int best_face = -1;
    Eigen::Vector3d best_bary;
    for (Eigen::Index n : nearest) {
      for (int t : faces_of_vertex[n]) {
        Eigen::Vector3d bary;
        const Eigen::Vector3d c = ClosestOnTriangle(q, aligned.row(body.indices[3 * t]), aligned.row(body.indices[3 * t + 1]),
                                                    aligned.row(body.indices[3 * t + 2]), &bary);
        const double d = (c - q).squaredNorm();
        if (d < best) {
          best = d;
          best_face = t;
          best_bary = bary;
        }
      }
    }
    std::map<uint32_t, float> blend;
    for (int k = 0; k < 3; ++k) {
      const uint32_t corner = body.indices[3 * best_face + k];
      for (int i = 0; i < 4; ++i) blend[body.joints[corner][i]] += static_cast<float>(best_bary[k] * body.weights[corner][i]);
    }
    std::vector<uint32_t> joints;
    std::vector<float> weights;
    for (const auto& [joint, weight] : blend) {
      joints.push_back(joint);
      weights.push_back(weight);
    }
    rigcook::ReduceInfluences(joints.data(), weights.data(), joints.size(), 0, &influences[v].joints, &influences[v].weights);
  }
  rigcook::clone::RigPlacement placement = cloned_placement;
  const rigcook::Skin& skin = reference.skins[0];
  for (size_t j = 0; j < skin.joints.size(); ++j) {
    const Eigen::Matrix4d bind = rigcook::clone::ToEigen(skin.inverse_bind_matrices[j]).inverse();
    placement.joint_positions[j] = apply(bind.block<3, 1>(0, 3));
  }
  *joint_scale_hips = placement.joint_positions[0].y();
  return Rerig(reference, target, placement, influences, 1.0);
}

std::vector<rigcook::clone::Influences> TrueInfluences(const Scene& target, const Truth& truth, const Scene& reference) {
  std::unordered_map<Eigen::Vector3f, int, PositionKey> index_of;
  for (size_t v = 0; v < truth.positions.size(); ++v) index_of[truth.positions[v]] = static_cast<int>(v);
  std::map<std::string, int> skin_index;
  for (size_t j = 0; j < reference.skins[0].joints.size(); ++j) skin_index[reference.nodes[reference.skins[0].joints[j]].name] = static_cast<int>(j);
  const rigcook::Primitive& shape = target.meshes[0].primitives[0];
  std::vector<rigcook::clone::Influences> influences(shape.vertex_count());
  for (size_t v = 0; v < shape.vertex_count(); ++v) {
    const Eigen::Vector3f p(shape.positions[v][0], shape.positions[v][1], shape.positions[v][2]);
    const auto found = index_of.find(p);
    if (found == index_of.end()) {
      std::fprintf(stderr, "quality: vertex %zu has no ground truth (positions differ)\n", v);
      continue;
    }
    std::vector<uint32_t> joints;
    std::vector<float> weights;
    for (const auto& [joint, weight] : truth.weights[found->second]) {
      joints.push_back(static_cast<uint32_t>(skin_index.at(truth.joint_names[joint])));
      weights.push_back(static_cast<float>(weight));
    }
    rigcook::ReduceInfluences(joints.data(), weights.data(), joints.size(), 0, &influences[v].joints, &influences[v].weights);
  }
  return influences;
}

std::string Argument(int argc, char** argv, const std::string& flag, const std::string& fallback) {
  for (int i = 1; i + 1 < argc; ++i) {
    if (flag == argv[i]) return argv[i + 1];
  }
  return fallback;
}

}  // namespace

int main(int argc, char** argv) {
  namespace procedural = rigcook::procedural;
  std::string cases = Argument(argc, argv, "--cases", "");
  rigcook::clone::CloneOptions clone_options;
  clone_options.correspondence.boundary_smoothing_sweeps =
      std::stoi(Argument(argc, argv, "--boundary-smoothing", std::to_string(clone_options.correspondence.boundary_smoothing_sweeps)));
  clone_options.correspondence.silhouette_floor =
      std::stod(Argument(argc, argv, "--silhouette-floor", std::to_string(clone_options.correspondence.silhouette_floor)));
  clone_options.correspondence.conformal.chi_weight =
      std::stod(Argument(argc, argv, "--chi-weight", std::to_string(clone_options.correspondence.conformal.chi_weight)));
  const std::string out = Argument(argc, argv, "--out", (std::filesystem::temp_directory_path() / ("rigcook-quality-" + std::to_string(::getpid()))).string());
  procedural::HumanoidFilesOptions files;
  files.reference_meshing.cell_size_m = std::stod(Argument(argc, argv, "--reference-cell-size", std::to_string(files.reference_meshing.cell_size_m)));
  files.variant_meshing.cell_size_m = std::stod(Argument(argc, argv, "--variant-cell-size", std::to_string(files.variant_meshing.cell_size_m)));
  if (!cases.empty()) {
    files.variants.clear();
    std::stringstream list(cases);
    for (std::string name; std::getline(list, name, ',');) files.variants.push_back(name);
  }
  std::filesystem::create_directories(out);
  std::string error;
  if (!procedural::WriteHumanoidFiles(files, out, &error)) {
    std::fprintf(stderr, "quality: %s\n", error.c_str());
    return 1;
  }
  rigcook::PluginRegistry registry = rigcook::PluginRegistry::Discover({RIGCOOK_BENCH_PLUGIN_DIR});
  rigcook::Reporter reporter;
  const Scene reference = *rigcook::ReadScene(registry, out + "/reference.gltf", {}, reporter);
  const rigcook::clone::LandmarkSet reference_landmarks = *rigcook::clone::ReadLandmarks(out + "/reference.landmarks.json");
  const rigcook::Skin& reference_skin = reference.skins[0];
  const Eigen::Matrix4d reference_root = rigcook::clone::ToEigen(reference_skin.inverse_bind_matrices[0]).inverse();
  Eigen::MatrixXd reference_positions(static_cast<Eigen::Index>(reference.meshes[0].primitives[0].vertex_count()), 3);
  for (size_t v = 0; v < reference.meshes[0].primitives[0].vertex_count(); ++v) {
    for (int k = 0; k < 3; ++k) reference_positions(static_cast<Eigen::Index>(v), k) = reference.meshes[0].primitives[0].positions[v][k];
  }
  const double reference_hip = HipHeight(reference_root.block<3, 1>(0, 3), reference_positions);

  std::vector<CaseResult> results;
  for (const std::string& name : files.variants) {
    CaseResult result;
    result.name = name;
    const Scene target = *rigcook::ReadScene(registry, out + "/" + name + ".obj", {}, reporter);
    const rigcook::clone::LandmarkSet target_landmarks = *rigcook::clone::ReadLandmarks(out + "/" + name + ".landmarks.json");
    const Truth truth = ReadTruth(out + "/" + name + ".truth.json", out + "/" + name + ".obj");
    result.vertices = static_cast<int>(target.meshes[0].primitives[0].vertex_count());
    rigcook::plugin::Host host(nullptr);
    Json report;
    rigcook::clone::CloneDiagnostics diagnostics;
    const auto start = std::chrono::steady_clock::now();
    rigcook::StatusOr<Scene> cloned = rigcook::clone::CloneRig(reference, target, reference_landmarks, target_landmarks,
                                                               clone_options, host, &report, &diagnostics);
    result.clone_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (!cloned.ok()) {
      std::fprintf(stderr, "quality: %s: %s\n", name.c_str(), cloned.status().message().c_str());
      return 1;
    }
    result.foldovers = report["foldovers"].get<int>();
    // The correspondence alone, against the known pre-images.
    {
      const procedural::HumanoidCharacter variant = procedural::MakeHumanoidVariant(
          *procedural::MakeBodyWarp(name == "remesh" ? "remesh" : name), files.variant_meshing);
      std::unordered_map<Eigen::Vector3f, int, PositionKey> index_of;
      for (size_t v = 0; v < truth.positions.size(); ++v) index_of[truth.positions[v]] = static_cast<int>(v);
      std::vector<double> errors;
      const rigcook::Primitive& shape = target.meshes[0].primitives[0];
      for (size_t v = 0; v < shape.vertex_count(); ++v) {
        const auto found = index_of.find(Eigen::Vector3f(shape.positions[v][0], shape.positions[v][1], shape.positions[v][2]));
        if (found == index_of.end() || std::isnan(diagnostics.target_vertex_on_reference(static_cast<Eigen::Index>(v), 0))) continue;
        const Eigen::Vector3d pre_image = variant.reference_points_m.row(found->second).transpose();
        errors.push_back(100 * (diagnostics.target_vertex_on_reference.row(static_cast<Eigen::Index>(v)).transpose() - pre_image).norm() / truth.height);
      }
      if (std::getenv("RIGCOOK_QUALITY_DEBUG")) {
        for (size_t v = 0; v < shape.vertex_count(); v += 1) {
          const auto found = index_of.find(Eigen::Vector3f(shape.positions[v][0], shape.positions[v][1], shape.positions[v][2]));
          if (found == index_of.end()) continue;
          const Eigen::Vector3d pre_image = variant.reference_points_m.row(found->second).transpose();
          const double e = 100 * (diagnostics.target_vertex_on_reference.row(static_cast<Eigen::Index>(v)).transpose() - pre_image).norm() / truth.height;
          if (e > 2.0) std::fprintf(stderr, "debug %s vertex at (%.3f %.3f %.3f) error %.2f%%\n", name.c_str(), shape.positions[v][0], shape.positions[v][1], shape.positions[v][2], e);
        }
      }
      for (double e : errors) {
        result.correspondence_mean += e / errors.size();
        result.correspondence_max = std::max(result.correspondence_max, e);
      }
      result.correspondence_p95 = Percentile(errors, 0.95);
    }
    result.residual = report["max_landmark_residual"].get<double>();
    const rigcook::clone::RigPlacement placement = PlacementOf(*cloned, reference);
    // The true rig: true joints (rotations as cloned), true weights.
    rigcook::clone::RigPlacement true_placement = placement;
    for (size_t j = 0; j < reference_skin.joints.size(); ++j) {
      true_placement.joint_positions[j] = truth.joints.at(reference.nodes[reference_skin.joints[j]].name);
    }
    Eigen::MatrixXd target_positions(result.vertices, 3);
    for (int v = 0; v < result.vertices; ++v) {
      for (int k = 0; k < 3; ++k) target_positions(v, k) = target.meshes[0].primitives[0].positions[v][k];
    }
    const double true_scale = HipHeight(true_placement.joint_positions[0], target_positions) / reference_hip;
    const Scene truth_scene = Rerig(reference, target, true_placement, TrueInfluences(target, truth, reference), true_scale);
    result.clone = Score(*cloned, truth_scene, truth);
    double baseline_hips = 0;
    const Scene baseline = Baseline(reference, target, reference_landmarks, target_landmarks, placement, &baseline_hips);
    result.baseline = Score(baseline, truth_scene, truth);
    results.push_back(result);
    std::fprintf(stderr, "quality: %s done (%.0f ms)\n", name.c_str(), 1e3 * result.clone_seconds);
  }

  std::printf("\nrig cloning quality (%% of target height; weights: mean 0.5*L1); reference %d vertices\n",
              static_cast<int>(reference_positions.rows()));
  std::printf("%-11s %6s | %-33s | %-33s | %6s %6s | %s\n", "case", "verts", "rigcook: joint mean/max  weight", "baseline: joint mean/max  weight", "folds", "resid", "clone ms");
  for (const CaseResult& r : results) {
    std::printf("%-11s %6d | %7.3f %7.3f %8.4f          | %7.3f %7.3f %8.4f          | %6d %6.0e | %.0f\n", r.name.c_str(), r.vertices,
                r.clone.joint_mean, r.clone.joint_max, r.clone.weight_mean, r.baseline.joint_mean, r.baseline.joint_max,
                r.baseline.weight_mean, r.foldovers, r.residual, 1e3 * r.clone_seconds);
  }
  std::printf("\nanimated vertex error (%% of height), rigcook vs baseline\n");
  std::printf("%-11s | %-26s | %-26s | %s\n", "case", "rigcook mean / p95 / max", "baseline mean / p95 / max", "ratio mean, p95");
  for (const CaseResult& r : results) {
    std::printf("%-11s | %7.3f %7.3f %8.3f   | %7.3f %7.3f %8.3f   | %5.2fx %5.2fx\n", r.name.c_str(), r.clone.animated_mean,
                r.clone.animated_p95, r.clone.animated_max, r.baseline.animated_mean, r.baseline.animated_p95,
                r.baseline.animated_max, r.baseline.animated_mean / std::max(1e-12, r.clone.animated_mean),
                r.baseline.animated_p95 / std::max(1e-12, r.clone.animated_p95));
  }
  std::printf("\ncorrespondence error against the known pre-images (%% of height)\n");
  std::printf("%-11s | %s\n", "case", "mean / p95 / max");
  for (const CaseResult& r : results) {
    std::printf("%-11s | %7.3f %7.3f %8.3f\n", r.name.c_str(), r.correspondence_mean, r.correspondence_p95, r.correspondence_max);
  }
  std::printf("\nfiles in %s\n", out.c_str());
  return 0;
}
