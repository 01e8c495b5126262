// The quality benchmark: rig cloning scored against ground truth with SPEC.md's
// metrics, beside the closest-point baseline most tools use, in one run.
//
//   build/bin/rigcook_bench_quality [--cases remesh,tall_thin,...] [--reference-cell-size M]
//                                   [--variant-cell-size M] [--out DIR] [--boundary-smoothing N]
//                                   [--silhouette-floor F] [--chi-weight W]
//                                   [--cesium-cell-size M] [--no-real-assets] [--plane-weight W]
//                                   [--refine-ratio R] [--refine-floor F] [--cesium-silhouette-only] [--landmark-fit-sigma S] [--landmark-fit-count K] [--exact-landmarks 0|1]
//                                   [--warp-reference 0|1] [--warp-stiffness S] [--guide-cut 0|1] [--project-boundary 0|1]
//                                   [--layouts given,sparse,nocuts,auto] [--cesium-cases remesh,tall_thin,...|none]
//                                   [--resolve-loops 0|1] [--refine-closest 0|1] [--refine-radius R] [--fit-reference 0|1] [--base-fit-max-edge F] [--fit-follow 0|1] [--fit-rounds N] [--fit-initial-stiffness S] [--fit-final-stiffness S]
//                                   [--posed-cases tpose,apose,...|all] [--estimate-pose 0|1] [--min-pose-gain G] [--min-pose-degrees D] [--pose-from-bones 0|1] [--min-pose-bone F] [--min-bone-pose-degrees D] [--pose-pass-vertices N] [--pose-search-min-vertices N] [--pose-search-from-landmarks 0|1] [--pose-surface-weight W] [--pose-prior P] [--pose-samples N] [--pose-sweeps N]
//
// The flags after --out set CloneOptions for trying settings; with the
// environment variable RIGCOOK_QUALITY_DEBUG set, per-joint offsets, the
// worst correspondence vertices and the correspondence's error and slide by
// height band are printed to stderr.
//
// Cases come from the procedural humanoid: a rigged, animated reference and
// static variants made by known smooth maps (remeshing, bone-length and girth
// changes) and meshed anew, so every variant vertex has a known pre-image, true
// weights and true joints. The baseline aligns the reference to the target by
// an affine fit of the landmarks and takes each target vertex's weights from
// the closest point of the aligned reference surface, and the joints from the
// same fit. Both rigs are animated with the same retargeted clips and compared
// with the true rig animated the same way. A last table splits off the root
// joint's share of the animated error (SPEC.md measures each side against its
// own root, so the root's bind error shifts every vertex by that much).
//
// Two real-asset cases follow when ../shared/assets is present: CesiumMan
// remeshed by surface nets (the identity map, scored like the humanoid cases),
// and CesiumMan cloned onto arnaud with its own rig stripped, whose limb joints
// are compared with the artist's.
#include <algorithm>
#include <array>
#include <cctype>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <memory>
#include <fstream>
#include <functional>
#include <optional>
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
#include "pose_reference.h"
#include "rig_math.h"
#include "rigcook/file_io.h"
#include "rigcook/mesh_repair.h"
#include "rigcook/pipeline.h"
#include "rigcook/procedural/humanoid.h"
#include "rigcook/scene_evaluation.h"
#include "geometry/closest_point.h"
#include "geometry/ray_caster.h"
#include "anatomical_landmarks.h"
#include "clone_rig.h"
#include "humanoid_landmarks.h"
#include "bench_scene.h"
#include "remesh_surface.h"

namespace {

using Json = nlohmann::json;
using rigcook::bench::BindJointPositions;
using rigcook::bench::FacesOf;
using rigcook::bench::PositionsOf;
using rigcook::bench::SkinJointNamed;
using rigcook::Scene;
using rigcook::clone::ClosestPointOnTriangle;

// A humanoid variant's truth file, as written by WriteHumanoidFiles.
struct Truth {
  double height = 0;
  std::vector<std::string> joint_names;
  std::map<std::string, Eigen::Vector3d> joints;
  std::vector<std::vector<std::pair<int, double>>> weights;  // per OBJ vertex
  std::vector<Eigen::Vector3f> positions;                    // OBJ v order
};

// What any case is scored against, in the target scene's vertex order.
struct CaseTruth {
  double height = 0;                                       // m, the target's bounding-box height
  std::vector<Eigen::Vector3d> joints;                     // target space, the reference's skin order
  std::vector<rigcook::clone::Influences> influences;      // per target vertex
  Eigen::MatrixXd pre_images;                              // target vertices by 3, reference bind space; NaN when unknown
  // A posed target's: each joint's world rotation at bind (target space) and
  // the reference posed so (whose clips the true rig plays). Empty for the
  // unposed cases, whose true rig takes the clone's rotations.
  std::vector<Eigen::Matrix3d> joint_rotations;
  std::shared_ptr<const Scene> posed_reference;
  rigcook::clone::JointRotations pose;  // the true pose, per skin joint (local turns from the reference's bind)
};

// A reference character with what every case needs from it.
// The known smooth map from the reference's bind space to a target's.
using PointMap = std::function<Eigen::Vector3d(const Eigen::Vector3d&)>;

struct ReferenceCharacter {
  Scene scene;
  rigcook::clone::LandmarkSet landmarks;  // the benchmark's own layout
  int up_axis = 1;       // 1 for Y up, 2 for Z up (bind space)
  double hip_height = 0;  // m, root joint above the lowest vertex, along up_axis
  rigcook::bench::JointRoles roles;
  rigcook::bench::AnatomicalFrame frame;
  rigcook::clone::LandmarkSet anatomical;  // PlaceAnatomicalLandmarks on its own mesh and joints, with the loop
  // Its automatic landmarks (the "auto" layout), placed on first use.
  mutable std::optional<rigcook::StatusOr<rigcook::clone::PlacedLandmarks>> automatic;
  const rigcook::StatusOr<rigcook::clone::PlacedLandmarks>& Automatic() const {
    if (!automatic) automatic = rigcook::clone::PlaceLandmarks(scene, 0, nullptr);
    return *automatic;
  }
};

// One target with its truth, to be cloned with every landmark layout.
struct CaseInput {
  std::string name;
  const ReferenceCharacter* reference = nullptr;
  Scene target;
  CaseTruth truth;
  rigcook::clone::LandmarkSet landmarks;  // the benchmark's own layout: exact images under the map
  PointMap map;                           // reference bind space -> target
  std::optional<rigcook::bench::AnatomicalFrame> frame;  // the body's axes in the target, when not the reference's
  // A posed target's body before posing, where a person's landmarks are
  // placed by the anatomical rules (then posed with the body).
  struct Unposed {
    Eigen::MatrixXd V;
    Eigen::MatrixXi F;
    std::vector<Eigen::Vector3d> joints;
    std::function<Eigen::Vector3d(const Eigen::Vector3d&)> pose_point;  // a point of V's surface, posed
  };
  std::shared_ptr<const Unposed> unposed;
};

// How the landmarks of a case are laid out: "given", the benchmark's own
// (exact images under the map, a silhouette loop through every side
// landmark); "sparse", a new user's 27 landmarks placed by anatomical rules on
// each body, with SPEC.md's 6-anchor example loop; "nocuts", the same
// landmarks with no cuts at all (rigcook chooses them); "auto", no landmarks
// given: rigcook places them (humanoid_landmarks.h), on the reference from
// its skeleton, on the target from its shape.
const std::vector<std::string>& LayoutNames() {
  static const std::vector<std::string> names = {"given", "sparse", "nocuts", "auto"};
  return names;
}

struct Scores {
  double joint_mean = 0, joint_max = 0;  // % of height
  double weight_mean = 0;
  double animated_mean = 0, animated_p95 = 0, animated_max = 0;  // % of height
  // A diagnostic, not a target: the animated mean with the cloned root
  // joint's bind offset from the true root taken out. SPEC.md measures each
  // side against its own root, so a misplaced root shifts every vertex by
  // its offset; the difference between the two means is the root's share.
  double animated_mean_true_root = 0;
  double root_error = 0;  // the root joint's bind error, % of height
};

struct CaseResult {
  std::string name;
  std::string layout;
  // Posed cases: the fitted pose against the true one, degrees per joint (-1: not posed).
  double pose_error_mean = -1, pose_error_max = -1;
  double correspondence_mean = 0, correspondence_p95 = 0, correspondence_max = 0;  // % of height
  double closest_mean = 0, closest_p95 = 0;  // the closest point on the shaped reference instead, % of height
  int vertices = 0;
  Scores clone, baseline;
  int foldovers = 0;
  double residual = 0;
  double clone_seconds = 0;
  bool failed = false;  // the clone (or the layout's landmarks) failed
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
Scores Score(const Scene& rigged, const Scene& truth_scene, const CaseTruth& truth) {
  Scores scores;
  const rigcook::Skin& skin = rigged.skins[0];
  const std::vector<rigcook::Matrix4> rest = rigcook::ComputeWorldMatrices(rigged);
  std::vector<double> joint_errors;
  for (size_t j = 0; j < skin.joints.size() && j < truth.joints.size(); ++j) {
    const int node = skin.joints[j];
    const Eigen::Vector3d p(rest[node][12], rest[node][13], rest[node][14]);
    const Eigen::Vector3d& expected = truth.joints[j];
    joint_errors.push_back(100 * (p - expected).norm() / truth.height);
    if (std::getenv("RIGCOOK_QUALITY_DEBUG")) {
      std::fprintf(stderr, "debug joint %2zu %-12s error %.3f%% offset (%+.4f %+.4f %+.4f)\n", j, rigged.nodes[node].name.c_str(),
                   joint_errors.back(), p.x() - expected.x(), p.y() - expected.y(), p.z() - expected.z());
    }
  }
  if (!joint_errors.empty()) scores.root_error = joint_errors[0];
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
  double true_root_sum = 0;
  const int root = skin.joints[0];
  Eigen::Vector3d root_offset(rest[root][12], rest[root][13], rest[root][14]);
  root_offset -= truth.joints[0];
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
        true_root_sum += 100 * (d + root_offset).norm() / truth.height;
        if (std::getenv("RIGCOOK_QUALITY_DEBUG") && errors.back() > 2.0) {
          std::fprintf(stderr, "debug animated vertex %zu at (%.3f %.3f %.3f) clip %zu step %d error %.2f%%; cloned", v,
                       cloned.positions[v][0], cloned.positions[v][1], cloned.positions[v][2], a, step, errors.back());
          for (int k = 0; k < 4; ++k) std::fprintf(stderr, " %d:%.2f", cloned.joints[v][k], cloned.weights[v][k]);
          std::fprintf(stderr, " exact");
          for (int k = 0; k < 4; ++k) std::fprintf(stderr, " %d:%.2f", exact.joints[v][k], exact.weights[v][k]);
          std::fprintf(stderr, "\n");
        }
      }
    }
  }
  double sum = 0;
  for (double e : errors) {
    sum += e;
    scores.animated_max = std::max(scores.animated_max, e);
  }
  if (std::getenv("RIGCOOK_QUALITY_DEBUG") && !errors.empty()) {
    // Mean animated error by the vertex's bind height, ten bands.
    double low = 1e9, high = -1e9;
    for (size_t v = 0; v < cloned.vertex_count(); ++v) low = std::min<double>(low, cloned.positions[v][1]), high = std::max<double>(high, cloned.positions[v][1]);
    std::vector<double> band_sum(10, 0), band_count(10, 0);
    for (size_t i = 0; i < errors.size(); ++i) {
      const size_t v = i % cloned.vertex_count();
      const int band = std::min(9, static_cast<int>(10 * (cloned.positions[v][1] - low) / std::max(1e-9, high - low)));
      band_sum[static_cast<size_t>(band)] += errors[i], band_count[static_cast<size_t>(band)] += 1;
    }
    std::fprintf(stderr, "debug animated error by height band:");
    for (int b = 0; b < 10; ++b) std::fprintf(stderr, " %.3f", band_count[static_cast<size_t>(b)] > 0 ? band_sum[static_cast<size_t>(b)] / band_count[static_cast<size_t>(b)] : 0.0);
    std::fprintf(stderr, "\n");
  }
  scores.animated_mean = errors.empty() ? 0 : sum / errors.size();
  scores.animated_mean_true_root = errors.empty() ? 0 : true_root_sum / errors.size();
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

double HipHeight(const Eigen::Vector3d& hips, const Eigen::MatrixXd& positions, int up_axis) {
  return hips[up_axis] - positions.col(up_axis).minCoeff();
}



// The affine map that best fits the landmark pairs (the baseline's alignment).
PointMap AffineLandmarkMap(const rigcook::clone::LandmarkSet& from, const rigcook::clone::LandmarkSet& to) {
  const size_t count = from.landmarks.size();
  Eigen::MatrixXd design(static_cast<Eigen::Index>(count), 4), goal(static_cast<Eigen::Index>(count), 3);
  for (size_t i = 0; i < count; ++i) {
    const Eigen::Vector3d& p = from.landmarks[i].position;
    design.row(static_cast<Eigen::Index>(i)) << p.x(), p.y(), p.z(), 1;
    goal.row(static_cast<Eigen::Index>(i)) = to.landmarks[static_cast<size_t>(to.IndexOf(from.landmarks[i].name))].position.transpose();
  }
  const Eigen::MatrixXd affine = design.colPivHouseholderQr().solve(goal);
  return [affine](const Eigen::Vector3d& p) -> Eigen::Vector3d { return (Eigen::RowVector4d(p.x(), p.y(), p.z(), 1) * affine).transpose(); };
}

// The closest-point baseline: affine landmark fit, then closest-point weights.
Scene Baseline(const Scene& reference, const Scene& target, const rigcook::clone::LandmarkSet& reference_landmarks,
               const rigcook::clone::LandmarkSet& target_landmarks, const rigcook::clone::RigPlacement& cloned_placement) {
  const PointMap apply = AffineLandmarkMap(reference_landmarks, target_landmarks);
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
        const Eigen::Vector3d c = ClosestPointOnTriangle(q, aligned.row(body.indices[3 * t]), aligned.row(body.indices[3 * t + 1]),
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

bool HasFlag(int argc, char** argv, const std::string& flag) {
  for (int i = 1; i < argc; ++i) {
    if (flag == argv[i]) return true;
  }
  return false;
}

// Clones the reference onto a target with known truth and scores the clone,
// the correspondence and the closest-point baseline. Returns nullopt (after
// printing the clone's error) when cloning fails.
// Every case's clone is cooked to OUT/NAME.cooked.glb (Draco, the output
// contract) and read back, as `rigcook clone` would write it, so that each
// case's file can be validated (scripts/validate_gltf.mjs) and loaded.
struct CookedFiles {
  rigcook::PluginRegistry* registry = nullptr;
  std::string folder;
  int written = 0, failed = 0;
};
CookedFiles g_cooked;
// The automatic layout's target landmarks placed again on the first clone, by case.
std::map<std::string, rigcook::clone::LandmarkSet> g_placed_on_clone;

void CookAndReadBack(const std::string& name, const Scene& cloned) {
  if (!g_cooked.registry) return;
  rigcook::Reporter reporter;
  const std::string path = g_cooked.folder + "/" + name + ".cooked.glb";
  rigcook::Status written = rigcook::WriteSceneAtomically(*g_cooked.registry, cloned, path, {}, reporter);
  rigcook::StatusOr<Scene> back = written.ok() ? rigcook::ReadScene(*g_cooked.registry, path, {}, reporter)
                                               : rigcook::StatusOr<Scene>(written);
  if (!back.ok() || !back->source.draco_compressed || back->skins.size() != cloned.skins.size() ||
      back->animations.size() != cloned.animations.size()) {
    std::fprintf(stderr, "quality: %s: the cooked file %s did not write and read back: %s\n", name.c_str(), path.c_str(),
                 back.ok() ? "skins, clips or compression differ" : back.status().message().c_str());
    ++g_cooked.failed;
    return;
  }
  ++g_cooked.written;
}

std::optional<CaseResult> EvaluateCase(const std::string& name, const ReferenceCharacter& reference, const Scene& target,
                                       const rigcook::clone::LandmarkSet& reference_landmarks,
                                       const rigcook::clone::LandmarkSet& target_landmarks, const CaseTruth& truth,
                                       const rigcook::clone::CloneOptions& clone_options,
                                       const rigcook::clone::LandmarkSet* placed_reference = nullptr) {
  CaseResult result;
  result.name = name;
  const rigcook::Primitive& shape = target.meshes[0].primitives[0];
  result.vertices = static_cast<int>(shape.vertex_count());
  rigcook::plugin::Host host(nullptr);
  Json report;
  rigcook::clone::CloneDiagnostics diagnostics;
  const auto start = std::chrono::steady_clock::now();
  rigcook::StatusOr<Scene> cloned = rigcook::Status(rigcook::StatusCode::kInternal, "not cloned");
  if (placed_reference != nullptr) {
    // Zero touch, as `rigcook clone` without landmarks files: the target's
    // landmarks placed again on the first clone's skeleton, and cloned again.
    rigcook::clone::LandmarkSet landmarks = target_landmarks;
    rigcook::clone::PlacedAgain again;
    cloned = rigcook::clone::CloneTwice(reference.scene, target, reference_landmarks, false, *placed_reference, clone_options,
                                        host, &landmarks, &report, &diagnostics, &again);
    if (again.placed_on_clone) {
      g_placed_on_clone[name] = std::move(landmarks);
    } else if (cloned.ok()) {
      std::fprintf(stderr, "quality: %s: %s\n", name.c_str(), again.why.c_str());
    }
  } else {
    cloned = rigcook::clone::CloneRig(reference.scene, target, reference_landmarks, target_landmarks, clone_options, host,
                                      &report, &diagnostics);
  }
  result.clone_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!cloned.ok()) {
    std::fprintf(stderr, "quality: %s: CloneRig failed: %s\n", name.c_str(), cloned.status().message().c_str());
    return std::nullopt;
  }
  CookAndReadBack(name, *cloned);
  result.foldovers = report["foldovers"].get<int>();
  if (std::getenv("RIGCOOK_QUALITY_DEBUG")) {
    std::fprintf(stderr, "debug %s reference_warp %s fit %s\n", name.c_str(), report.value("reference_warp", Json()).dump().c_str(),
                 report.value("reference_fit", Json()).dump().c_str());
    std::fprintf(stderr, "debug %s cut_loops %s\n", name.c_str(), report.value("cut_loops", Json()).dump().c_str());
    std::fprintf(stderr, "debug %s reference_pose %s\n", name.c_str(), report.value("reference_pose", Json()).dump().c_str());
    std::fprintf(stderr, "debug %s seconds %s refinements %s\n", name.c_str(), report.value("seconds", Json()).dump().c_str(),
                 report.value("refinements", Json()).dump().c_str());
  }
  result.residual = report["max_landmark_residual"].get<double>();
  if (!truth.pose.empty()) {
    // Each joint's fitted turn against the truth's (rest when nothing was fitted).
    std::vector<Eigen::Matrix3d> fitted(truth.pose.size(), Eigen::Matrix3d::Identity());
    const Json& joints = report["reference_pose"].value("joints", Json::array());
    for (size_t j = 0; j < joints.size() && j < fitted.size(); ++j) {
      const Json& q = joints[j]["rotation"];
      fitted[j] = Eigen::Quaterniond(q[3].get<double>(), q[0].get<double>(), q[1].get<double>(), q[2].get<double>()).toRotationMatrix();
    }
    result.pose_error_mean = result.pose_error_max = 0;
    for (size_t j = 0; j < fitted.size(); ++j) {
      using rigcook::clone::RotationDegrees;
      const double e = RotationDegrees(fitted[j].transpose() * truth.pose[j]);
      result.pose_error_mean += e / static_cast<double>(fitted.size());
      if (std::getenv("RIGCOOK_QUALITY_DEBUG")) {
        std::fprintf(stderr, "debug %s pose joint %zu fitted %.1f true %.1f error %.1f\n", name.c_str(), j,
                     RotationDegrees(fitted[j]), RotationDegrees(truth.pose[j]), e);
      }
      result.pose_error_max = std::max(result.pose_error_max, e);
    }
  }
  // The correspondence alone, against the known pre-images.
  if (std::getenv("RIGCOOK_QUALITY_DEBUG")) {
    // By the pre-image's height, ten bands: the mean distance and the mean
    // slide along the up axis (a sliding correspondence shows as a signed
    // offset: it is what moves joints placed by chords).
    const int up = reference.up_axis;
    double low = std::numeric_limits<double>::max(), high = -low;
    for (Eigen::Index v = 0; v < truth.pre_images.rows(); ++v) {
      if (!std::isnan(truth.pre_images(v, 0))) low = std::min(low, truth.pre_images(v, up)), high = std::max(high, truth.pre_images(v, up));
    }
    std::array<double, 10> band_error{}, band_slide{};
    std::array<int, 10> band_count{};
    for (Eigen::Index v = 0; v < truth.pre_images.rows(); ++v) {
      if (std::isnan(truth.pre_images(v, 0)) || std::isnan(diagnostics.target_vertex_on_reference(v, 0))) continue;
      const size_t b = static_cast<size_t>(std::clamp(static_cast<int>(10 * (truth.pre_images(v, up) - low) / std::max(1e-12, high - low)), 0, 9));
      band_error[b] += 100 * (diagnostics.target_vertex_on_reference.row(v) - truth.pre_images.row(v)).norm() / truth.height;
      band_slide[b] += 100 * (diagnostics.target_vertex_on_reference(v, up) - truth.pre_images(v, up)) / truth.height;
      ++band_count[b];
    }
    std::fprintf(stderr, "debug %s correspondence by height band, %% of height: mean", name.c_str());
    for (size_t b = 0; b < 10; ++b) std::fprintf(stderr, " %.3f", band_count[b] ? band_error[b] / band_count[b] : 0.0);
    std::fprintf(stderr, "; slide up");
    for (size_t b = 0; b < 10; ++b) std::fprintf(stderr, " %+.3f", band_count[b] ? band_slide[b] / band_count[b] : 0.0);
    std::fprintf(stderr, "\n");
  }
  std::vector<double> errors;
  for (Eigen::Index v = 0; v < truth.pre_images.rows(); ++v) {
    if (std::isnan(truth.pre_images(v, 0)) || std::isnan(diagnostics.target_vertex_on_reference(v, 0))) continue;
    const double e = 100 * (diagnostics.target_vertex_on_reference.row(v) - truth.pre_images.row(v)).norm() / truth.height;
    errors.push_back(e);
    if (std::getenv("RIGCOOK_QUALITY_DEBUG") && e > 2.0) {
      std::fprintf(stderr, "debug %s vertex at (%.3f %.3f %.3f) error %.2f%%\n", name.c_str(), shape.positions[v][0],
                   shape.positions[v][1], shape.positions[v][2], e);
    }
  }
  for (double e : errors) {
    result.correspondence_mean += e / errors.size();
    result.correspondence_max = std::max(result.correspondence_max, e);
  }
  result.correspondence_p95 = Percentile(errors, 0.95);
  std::vector<double> closest_errors;
  for (Eigen::Index v = 0; v < truth.pre_images.rows(); ++v) {
    if (std::isnan(truth.pre_images(v, 0)) || std::isnan(diagnostics.target_vertex_closest_on_shaped_reference(v, 0))) continue;
    closest_errors.push_back(100 * (diagnostics.target_vertex_closest_on_shaped_reference.row(v) - truth.pre_images.row(v)).norm() / truth.height);
  }
  for (double e : closest_errors) result.closest_mean += e / closest_errors.size();
  result.closest_p95 = Percentile(closest_errors, 0.95);
  // The true rig: true joints (rotations as cloned), true weights.
  const rigcook::clone::RigPlacement placement = PlacementOf(*cloned, reference.scene);
  rigcook::clone::RigPlacement true_placement = placement;
  true_placement.joint_positions = truth.joints;
  if (!truth.joint_rotations.empty()) true_placement.joint_rotations = truth.joint_rotations;
  const double true_scale =
      HipHeight(true_placement.joint_positions[0], PositionsOf(shape), reference.up_axis) / reference.hip_height;
  const Scene truth_scene = Rerig(truth.posed_reference ? *truth.posed_reference : reference.scene, target, true_placement,
                                  truth.influences, true_scale);
  result.clone = Score(*cloned, truth_scene, truth);
  const Scene baseline = Baseline(reference.scene, target, reference_landmarks, target_landmarks, placement);
  result.baseline = Score(baseline, truth_scene, truth);
  std::fprintf(stderr, "quality: %s done (%.0f ms)\n", name.c_str(), 1e3 * result.clone_seconds);
  return result;
}


// Automatic landmarks against the anatomical ones (placed by the same rules
// from the true joints) and against the true images of the reference's
// automatic ones, % of height.
struct PlacementRow {
  std::string name;
  double height = 0;
  rigcook::clone::LandmarkSet placed;
  std::optional<rigcook::clone::LandmarkSet> rules, images;  // the two truths
  double milliseconds = 0;
  std::string refused;
};
std::vector<PlacementRow> g_placement;

std::optional<std::pair<rigcook::clone::LandmarkSet, rigcook::clone::LandmarkSet>> LayoutLandmarks(
    const std::string& layout, const CaseInput& input);

std::optional<std::pair<rigcook::clone::LandmarkSet, rigcook::clone::LandmarkSet>> AutoLandmarks(const CaseInput& input) {
  namespace clone = rigcook::clone;
  PlacementRow row;
  row.name = input.name;
  const rigcook::StatusOr<clone::PlacedLandmarks>& reference = input.reference->Automatic();
  if (!reference.ok()) {
    std::fprintf(stderr, "quality: %s: auto: %s\n", input.name.c_str(), reference.status().message().c_str());
    return std::nullopt;
  }
  const auto start = std::chrono::steady_clock::now();
  rigcook::StatusOr<clone::PlacedLandmarks> target = clone::PlaceLandmarks(input.target, -1, &reference->proportions);
  row.milliseconds = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  if (!target.ok()) {
    row.refused = target.status().message();
    g_placement.push_back(row);
    std::fprintf(stderr, "quality: %s: auto: %s\n", input.name.c_str(), row.refused.c_str());
    return std::nullopt;
  }
  row.height = input.truth.height;
  row.placed = target->landmarks;
  if (const auto sparse = LayoutLandmarks("sparse", input)) row.rules = sparse->second;
  if (input.map) {
    row.images = reference->landmarks;
    for (clone::Landmark& landmark : row.images->landmarks) landmark.position = input.map(landmark.position);
  }
  g_placement.push_back(row);
  return std::make_pair(reference->landmarks, std::move(target->landmarks));
}

void PrintPlacement() {
  std::printf("\nautomatic landmarks (%% of height), as placed from the shape, then placed again on the first clone's skeleton "
              "(zero touch):\nagainst the anatomical rules on the true joints | against the true images of the reference's "
              "automatic ones\n");
  std::printf("%-27s %-6s | %7s %7s %-16s | %7s %7s %-16s | %7s\n", "case", "", "median", "max", "worst", "median", "max",
              "worst", "ms");
  auto print = [](const PlacementRow& row, const char* stage, const rigcook::clone::LandmarkSet& placed) {
    std::printf("%-27s %-6s | ", row.name.c_str(), stage);
    for (const std::optional<rigcook::clone::LandmarkSet>& truth : {row.rules, row.images}) {
      if (truth) {
        const rigcook::bench::LandmarkErrors e = rigcook::bench::CompareLandmarks(placed, *truth, row.height);
        std::printf("%7.2f %7.2f %-16s | ", e.median, e.max, e.worst.c_str());
      } else {
        std::printf("%7s %7s %-16s | ", "-", "-", "");
      }
    }
  };
  for (const PlacementRow& row : g_placement) {
    if (!row.refused.empty()) {
      std::printf("%-27s | refused: %s\n", row.name.c_str(), row.refused.c_str());
      continue;
    }
    print(row, "shape", row.placed);
    std::printf("%7.1f\n", row.milliseconds);
    const auto again = g_placed_on_clone.find(row.name + ".auto");
    if (again != g_placed_on_clone.end()) {
      print(row, "clone", again->second);
      std::printf("\n");
    }
  }
}

// The reference's and the target's landmarks in a layout (LayoutNames());
// nullopt, after printing why, when a landmark cannot be placed.
std::optional<std::pair<rigcook::clone::LandmarkSet, rigcook::clone::LandmarkSet>> PlaceLayout(const std::string& layout,
                                                                                                  const CaseInput& input);

std::optional<std::pair<rigcook::clone::LandmarkSet, rigcook::clone::LandmarkSet>> LayoutLandmarks(
    const std::string& layout, const CaseInput& input) {
  if (layout == "given") return std::make_pair(input.reference->landmarks, input.landmarks);
  if (layout == "auto") return AutoLandmarks(input);
  // Each case's anatomical layouts are placed once (the auto layout is
  // scored against the sparse one).
  static std::map<std::pair<std::string, std::string>,
                  std::optional<std::pair<rigcook::clone::LandmarkSet, rigcook::clone::LandmarkSet>>>
      placed;
  const auto key = std::make_pair(layout, input.name);
  auto found = placed.find(key);
  if (found == placed.end()) found = placed.emplace(key, PlaceLayout(layout, input)).first;
  return found->second;
}

// An anatomical layout ("sparse", "nocuts"): placed by the rules on the
// target's true joints, as a person would by eye.
std::optional<std::pair<rigcook::clone::LandmarkSet, rigcook::clone::LandmarkSet>> PlaceLayout(const std::string& layout,
                                                                                                  const CaseInput& input) {
  const ReferenceCharacter& reference = *input.reference;
  const rigcook::Primitive& shape = input.target.meshes[0].primitives[0];
  std::string error;
  // A posed target's landmarks are placed on its body before posing, then posed with it.
  const Eigen::MatrixXd V = input.unposed ? input.unposed->V : PositionsOf(shape);
  const Eigen::MatrixXi F = input.unposed ? input.unposed->F : FacesOf(shape);
  const std::vector<Eigen::Vector3d>& joints = input.unposed ? input.unposed->joints : input.truth.joints;
  std::optional<rigcook::clone::LandmarkSet> target = rigcook::bench::PlaceAnatomicalLandmarks(
      V, F, rigcook::bench::JointsByRole(reference.roles, joints), input.frame.value_or(reference.frame),
      layout == "sparse", input.name + ".landmarks.json", &error);
  if (target && input.unposed) {
    for (rigcook::clone::Landmark& landmark : target->landmarks) landmark.position = input.unposed->pose_point(landmark.position);
  }
  if (!target) {
    std::fprintf(stderr, "quality: %s: the %s layout cannot be placed: %s\n", input.name.c_str(), layout.c_str(), error.c_str());
    return std::nullopt;
  }
  rigcook::clone::LandmarkSet from = reference.anatomical;
  if (layout != "sparse") from.cuts.clear();
  // How far each anatomical landmark lies from the image of the reference's
  // under the true map: the placement's own disagreement, as a person's would be.
  if (input.map) {
    double sum = 0, worst = 0;
    std::string worst_name;
    for (const rigcook::clone::Landmark& landmark : from.landmarks) {
      const int i = target->IndexOf(landmark.name);
      const double d = 100 * (input.map(landmark.position) - target->landmarks[static_cast<size_t>(i)].position).norm() / input.truth.height;
      sum += d / static_cast<double>(from.landmarks.size());
      if (d > worst) worst = d, worst_name = landmark.name;
    }
    std::fprintf(stderr, "quality: %s: %s landmarks off the true images by %.2f%% of height on average, at most %.2f%% (%s)\n",
                 input.name.c_str(), layout.c_str(), sum, worst, worst_name.c_str());
  }
  return std::make_pair(std::move(from), std::move(*target));
}

// A humanoid variant's truth, in the target's vertex order and the reference's skin order.
CaseTruth HumanoidCaseTruth(const Truth& truth, const Scene& target, const Scene& reference,
                            const rigcook::procedural::HumanoidCharacter& variant) {
  CaseTruth case_truth;
  case_truth.height = truth.height;
  const rigcook::Skin& skin = reference.skins[0];
  for (int node : skin.joints) case_truth.joints.push_back(truth.joints.at(reference.nodes[node].name));
  case_truth.influences = TrueInfluences(target, truth, reference);
  std::unordered_map<Eigen::Vector3f, int, PositionKey> index_of;
  for (size_t v = 0; v < truth.positions.size(); ++v) index_of[truth.positions[v]] = static_cast<int>(v);
  const rigcook::Primitive& shape = target.meshes[0].primitives[0];
  case_truth.pre_images = Eigen::MatrixXd::Constant(static_cast<Eigen::Index>(shape.vertex_count()), 3, std::nan(""));
  for (size_t v = 0; v < shape.vertex_count(); ++v) {
    const auto found = index_of.find(Eigen::Vector3f(shape.positions[v][0], shape.positions[v][1], shape.positions[v][2]));
    if (found == index_of.end()) continue;
    case_truth.pre_images.row(static_cast<Eigen::Index>(v)) = variant.reference_points_m.row(found->second);
  }
  return case_truth;
}

// How a character stands in its bind space: axis indices and the landmark
// search bands (m) along up and sideways.
struct BodyFrame {
  int up = 1, left = 0, forward = 2;
  double toe_below_m = 0.1;
  double crotch_half_width_m = 0.02, crotch_low_m = 0.3, crotch_high_m = 1.2;
};

// SPEC.md's silhouette landmarks, found from the geometry (V by 3).
rigcook::clone::LandmarkSet SilhouetteLandmarks(const Eigen::MatrixXd& positions, const BodyFrame& frame, const std::string& file) {
  auto extreme = [&](auto score) {
    Eigen::Index best = 0;
    for (Eigen::Index v = 1; v < positions.rows(); ++v) {
      if (score(positions.row(v)) > score(positions.row(best))) best = v;
    }
    return Eigen::Vector3d(positions.row(best).transpose());
  };
  const int up = frame.up, left = frame.left, forward = frame.forward;
  rigcook::clone::LandmarkSet set;
  set.file = file;
  auto add = [&](const std::string& name, const Eigen::Vector3d& p) { set.landmarks.push_back({name, p}); };
  add("head_top", extreme([&](const auto& p) { return p[up]; }));
  add("l_hand_tip", extreme([&](const auto& p) { return p[left]; }));
  add("r_hand_tip", extreme([&](const auto& p) { return -p[left]; }));
  add("l_toe", extreme([&](const auto& p) { return p[left] > 0 && p[up] < frame.toe_below_m ? p[forward] : -1e9; }));
  add("r_toe", extreme([&](const auto& p) { return p[left] < 0 && p[up] < frame.toe_below_m ? p[forward] : -1e9; }));
  add("crotch", extreme([&](const auto& p) {
        const bool band = std::fabs(p[left]) < frame.crotch_half_width_m && p[up] > frame.crotch_low_m && p[up] < frame.crotch_high_m;
        return band ? -p[up] : -1e9;
      }));
  return set;
}

// A joint's front or back mark must face the ray within about 60 degrees.
constexpr double kMinFacing = 0.5;

// CesiumMan marked the way an artist would for the remesh case, from its own
// skeleton (skin indices as PrintSkinJoints lists them: 0 hips, 2 chest, 7/8
// shoulders, 9/10 elbows, 11/12 hips, 13/14 knees, 15/16 ankles): the
// silhouette loop through the sides of the limbs and torso (rays from the
// joints across the limb, in the body's coronal plane), then where rays from
// every joint forward and backward leave the body. Points within min_gap_m of
// a landmark already placed are skipped. Returns false (set untouched) when a
// loop anchor cannot be found.
bool MarkCesiumLandmarks(const rigcook::Skin& skin, const Eigen::MatrixXd& V, const std::vector<uint32_t>& indices,
                         const BodyFrame& frame, double min_gap_m, rigcook::clone::LandmarkSet* set) {
  Eigen::MatrixXi F(static_cast<Eigen::Index>(indices.size() / 3), 3);
  for (Eigen::Index t = 0; t < F.rows(); ++t) {
    for (int k = 0; k < 3; ++k) F(t, k) = static_cast<int>(indices[3 * static_cast<size_t>(t) + k]);
  }
  const rigcook::clone::RayCaster caster(V, F);
  const std::vector<Eigen::Vector3d> joints = BindJointPositions(skin);
  // Where the ray leaves the body, unless it grazes the surface there (a
  // point on the silhouette, too close to the cut to mark the inside).
  auto exit = [&](int joint, int axis, double sign, double min_facing) -> std::optional<Eigen::Vector3d> {
    Eigen::Vector3d direction = Eigen::Vector3d::Zero();
    direction[axis] = sign;
    const std::optional<rigcook::clone::RayHit> hit = caster.Cast(joints[static_cast<size_t>(joint)], direction);
    if (!hit || !hit->leaving) return std::nullopt;
    const Eigen::Vector3d a = V.row(F(hit->face, 0)), b = V.row(F(hit->face, 1)), c = V.row(F(hit->face, 2));
    if (std::fabs((b - a).cross(c - a).normalized().dot(direction)) < min_facing) return std::nullopt;
    return joints[static_cast<size_t>(joint)] + hit->distance * direction;
  };
  rigcook::clone::LandmarkSet marked = *set;
  // The loop: {name, joint, axis, sign}, or an existing landmark when joint < 0.
  struct Anchor {
    std::string name;
    int joint, axis;
    double sign;
  };
  const int up = frame.up, left = frame.left;
  const std::vector<Anchor> loop = {
      {"head_top", -1, 0, 0},           {"l_shoulder_top", 7, up, 1},    {"l_elbow_top", 9, up, 1},
      {"l_hand_tip", -1, 0, 0},         {"l_elbow_under", 9, up, -1},    {"l_shoulder_under", 7, up, -1},
      {"l_chest_side", 2, left, 1},     {"l_hip_side", 0, left, 1},      {"l_knee_outer", 13, left, 1},
      {"l_ankle_outer", 15, left, 1},   {"l_toe", -1, 0, 0},             {"l_ankle_inner", 15, left, -1},
      {"l_knee_inner", 13, left, -1},   {"crotch", -1, 0, 0},            {"r_knee_inner", 14, left, 1},
      {"r_ankle_inner", 16, left, 1},   {"r_toe", -1, 0, 0},             {"r_ankle_outer", 16, left, -1},
      {"r_knee_outer", 14, left, -1},   {"r_hip_side", 0, left, -1},     {"r_chest_side", 2, left, -1},
      {"r_shoulder_under", 8, up, -1},  {"r_elbow_under", 10, up, -1},   {"r_hand_tip", -1, 0, 0},
      {"r_elbow_top", 10, up, 1},       {"r_shoulder_top", 8, up, 1}};
  std::vector<std::string> names;
  for (const Anchor& anchor : loop) {
    names.push_back(anchor.name);
    if (anchor.joint < 0) {
      if (marked.IndexOf(anchor.name) < 0) return false;
      continue;
    }
    const std::optional<Eigen::Vector3d> p = exit(anchor.joint, anchor.axis, anchor.sign, 0.0);
    if (!p) return false;
    marked.landmarks.push_back({anchor.name, *p});
  }
  marked.cuts = {names};
  for (size_t j = 0; j < joints.size(); ++j) {
    for (const auto& [side, sign] : {std::pair<const char*, double>("front", 1.0), std::pair<const char*, double>("back", -1.0)}) {
      const std::optional<Eigen::Vector3d> p = exit(static_cast<int>(j), frame.forward, sign, kMinFacing);
      if (!p) continue;
      bool crowded = false;
      for (const rigcook::clone::Landmark& landmark : marked.landmarks) crowded |= (landmark.position - *p).norm() < min_gap_m;
      if (!crowded) marked.landmarks.push_back({"joint" + std::to_string(j) + "_" + side, *p});
    }
  }
  *set = std::move(marked);
  return true;
}

double BoxHeight(const Eigen::MatrixXd& positions, int up_axis) {
  return positions.col(up_axis).maxCoeff() - positions.col(up_axis).minCoeff();
}

// A static scene: one node, one mesh of one primitive, with area-weighted normals.
Scene StaticScene(const std::string& name, const Eigen::MatrixXd& positions, const std::vector<uint32_t>& indices) {
  Scene scene;
  rigcook::Node node;
  node.name = name;
  node.mesh = 0;
  scene.nodes.push_back(node);
  scene.roots.push_back(0);
  rigcook::Mesh mesh;
  mesh.name = name;
  rigcook::Primitive primitive;
  std::vector<Eigen::Vector3d> normals(static_cast<size_t>(positions.rows()), Eigen::Vector3d::Zero());
  for (size_t t = 0; t + 2 < indices.size(); t += 3) {
    const Eigen::Vector3d a = positions.row(indices[t]), b = positions.row(indices[t + 1]), c = positions.row(indices[t + 2]);
    const Eigen::Vector3d area_normal = (b - a).cross(c - a);
    for (int k = 0; k < 3; ++k) normals[indices[t + k]] += area_normal;
  }
  for (Eigen::Index v = 0; v < positions.rows(); ++v) {
    primitive.positions.push_back({static_cast<float>(positions(v, 0)), static_cast<float>(positions(v, 1)),
                                   static_cast<float>(positions(v, 2))});
    const Eigen::Vector3d n = normals[static_cast<size_t>(v)].norm() > 0 ? normals[static_cast<size_t>(v)].normalized()
                                                                          : Eigen::Vector3d::UnitZ();
    primitive.normals.push_back({static_cast<float>(n.x()), static_cast<float>(n.y()), static_cast<float>(n.z())});
  }
  primitive.indices = indices;
  mesh.primitives.push_back(std::move(primitive));
  scene.meshes.push_back(std::move(mesh));
  return scene;
}

size_t DistinctPositions(const rigcook::Primitive& primitive) {
  std::unordered_map<Eigen::Vector3f, int, PositionKey> seen;
  for (const rigcook::Float3& p : primitive.positions) seen[Eigen::Vector3f(p[0], p[1], p[2])] = 0;
  return seen.size();
}

// Prints a skin's bind joint positions and parents (skin indices), to identify unnamed joints.
void PrintSkinJoints(const Scene& scene, const std::string& label) {
  const rigcook::Skin& skin = scene.skins[0];
  const std::vector<Eigen::Vector3d> bind = BindJointPositions(skin);
  std::map<int, int> skin_index;
  for (size_t j = 0; j < skin.joints.size(); ++j) skin_index[skin.joints[j]] = static_cast<int>(j);
  std::printf("\n%s skin joints (bind space): index parent name position\n", label.c_str());
  for (size_t j = 0; j < skin.joints.size(); ++j) {
    const int parent_node = scene.nodes[skin.joints[j]].parent;
    const auto parent = skin_index.find(parent_node);
    std::printf("  %2zu %3d %-24s (%+.3f %+.3f %+.3f)\n", j, parent == skin_index.end() ? -1 : parent->second,
                scene.nodes[skin.joints[j]].name.c_str(), bind[j].x(), bind[j].y(), bind[j].z());
  }
}


// CesiumMan (Z up, facing +X, its left on +Y) in its bind space.
constexpr BodyFrame kCesiumFrame{2, 1, 0, 0.1, 0.02, 0.2, 0.9};
// arnaud (Y up, facing +Z, its left on +X).
constexpr BodyFrame kArnaudFrame{1, 0, 2, 0.1, 0.02, 0.3, 1.2};

// CesiumMan moved by a smooth map (the identity, or a body warp) and remeshed
// by surface nets onto a new topology. The target surface is the mesh of the
// mapped vertices, so a point at barycentric weights w of mapped triangle t
// has its pre-image at w in triangle t; joints and landmarks are mapped too.

// CesiumMan's body with its vertices moved to V (a map, a pose) remeshed by
// surface nets into a static target named cesium_man_NAME; truth gets the
// target's height and, per target vertex, its pre-image on CesiumMan (the
// remesh keeps each vertex's source triangle) and the weights blended there.
Scene RemeshedCesium(const std::string& name, const ReferenceCharacter& cesium, const Eigen::MatrixXd& V,
                     double cell_size_m, CaseTruth* truth) {
  const rigcook::Primitive& body = cesium.scene.meshes[0].primitives[0];
  const Eigen::MatrixXd original = PositionsOf(body);
  const auto start = std::chrono::steady_clock::now();
  const rigcook::bench::RemeshedSurface remeshed = rigcook::bench::RemeshSurface(V, FacesOf(body), cell_size_m);
  std::fprintf(stderr, "quality: %s: %d vertices, %d triangles at %.1f cm cells (%.0f ms)\n", name.c_str(),
               static_cast<int>(remeshed.vertices.rows()), static_cast<int>(remeshed.triangles.rows()), 100 * cell_size_m,
               1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  std::vector<uint32_t> indices;
  for (Eigen::Index t = 0; t < remeshed.triangles.rows(); ++t) {
    for (int k = 0; k < 3; ++k) indices.push_back(static_cast<uint32_t>(remeshed.triangles(t, k)));
  }
  truth->height = BoxHeight(remeshed.vertices, cesium.up_axis);
  truth->pre_images.resize(remeshed.vertices.rows(), 3);
  for (Eigen::Index v = 0; v < remeshed.vertices.rows(); ++v) {
    const int t = remeshed.source_triangle[static_cast<size_t>(v)];
    truth->pre_images.row(v).setZero();
    for (int k = 0; k < 3; ++k) {
      truth->pre_images.row(v) += remeshed.barycentric(v, k) * original.row(body.indices[3 * static_cast<size_t>(t) + k]);
    }
    std::map<uint32_t, float> blend;
    for (int k = 0; k < 3; ++k) {
      const uint32_t corner = body.indices[3 * static_cast<size_t>(t) + k];
      for (int i = 0; i < 4; ++i) blend[body.joints[corner][i]] += static_cast<float>(remeshed.barycentric(v, k) * body.weights[corner][i]);
    }
    std::vector<uint32_t> joints;
    std::vector<float> weights;
    for (const auto& [joint, weight] : blend) {
      joints.push_back(joint);
      weights.push_back(weight);
    }
    rigcook::clone::Influences influences;
    rigcook::ReduceInfluences(joints.data(), weights.data(), joints.size(), 0, &influences.joints, &influences.weights);
    truth->influences.push_back(influences);
  }
  return StaticScene("cesium_man_" + name, remeshed.vertices, indices);
}

std::optional<CaseInput> CesiumCase(const std::string& name, const ReferenceCharacter& cesium, const PointMap& map,
                                    double cell_size_m) {
  const Eigen::MatrixXd original = PositionsOf(cesium.scene.meshes[0].primitives[0]);
  Eigen::MatrixXd V(original.rows(), 3);
  for (Eigen::Index v = 0; v < V.rows(); ++v) V.row(v) = map(original.row(v).transpose()).transpose();
  CaseTruth truth;
  const Scene target = RemeshedCesium(name, cesium, V, cell_size_m, &truth);
  for (const Eigen::Vector3d& joint : BindJointPositions(cesium.scene.skins[0])) truth.joints.push_back(map(joint));
  // The landmarks where the map puts them.
  rigcook::clone::LandmarkSet target_landmarks = cesium.landmarks;
  target_landmarks.file = "cesium_" + name + ".landmarks.json";
  for (rigcook::clone::Landmark& landmark : target_landmarks.landmarks) landmark.position = map(landmark.position);
  return CaseInput{"cesium_" + name, &cesium, target, std::move(truth), std::move(target_landmarks), map, std::nullopt, nullptr};
}

// A pose as a person would set it in a DCC tool: world-space turns of joints
// (skin indices), applied parents first. A zero axis bends the bone forward
// (about its direction crossed with the body's front), a negative angle back.
struct PoseTurn {
  int joint = -1;
  Eigen::Vector3d axis = Eigen::Vector3d::Zero();
  double degrees = 0;
};

struct PosedCaseSpec {
  std::string name;   // e.g. "tpose", "armsdown_heavy"
  std::string warp;   // a body warp preset, or "" for none
  std::vector<PoseTurn> turns;
};

rigcook::clone::JointRotations PoseFromTurns(const rigcook::clone::SkeletonBind& skeleton, const std::vector<PoseTurn>& turns,
                                             const Eigen::Vector3d& forward) {
  rigcook::clone::JointRotations pose(skeleton.bind.size(), Eigen::Matrix3d::Identity());
  for (int j : skeleton.order) {
    for (const PoseTurn& turn : turns) {
      if (turn.joint != j) continue;
      const std::vector<Eigen::Matrix4d> bind = rigcook::clone::PosedBind(skeleton, pose);
      Eigen::Vector3d axis = turn.axis;
      if (axis.norm() == 0) {
        // Forward bend: the bone runs to the joint's (first) child.
        Eigen::Vector3d bone = Eigen::Vector3d::Zero();
        for (size_t k = 0; k < skeleton.parent.size(); ++k) {
          if (skeleton.parent[k] == j) {
            bone = bind[k].block<3, 1>(0, 3) - bind[static_cast<size_t>(j)].block<3, 1>(0, 3);
            break;
          }
        }
        axis = bone.cross(forward);
      }
      if (axis.norm() < 1e-12) continue;
      const Eigen::Matrix3d world_turn(Eigen::AngleAxisd(turn.degrees * M_PI / 180, axis.normalized()));
      pose[static_cast<size_t>(j)] = rigcook::clone::TurnedInBindSpace(pose[static_cast<size_t>(j)], bind[static_cast<size_t>(j)], world_turn);
    }
  }
  return pose;
}

// The poses of the posed cases on CesiumMan (Z up, facing +X, its left on +Y;
// its arms hang about 27 degrees below horizontal).
std::vector<PosedCaseSpec> CesiumPosedCases(const rigcook::bench::JointRoles& roles) {
  const Eigen::Vector3d front = Eigen::Vector3d::UnitX();
  auto arms = [&](double raise) {  // both arms raised (negative: lowered), about the front axis
    return std::vector<PoseTurn>{{roles.shoulder[0], front, raise}, {roles.shoulder[1], front, -raise}};
  };
  auto legs_apart = [&](double each) {
    return std::vector<PoseTurn>{{roles.upper_leg[0], front, each}, {roles.upper_leg[1], front, -each}};
  };
  auto joined = [](std::vector<PoseTurn> a, const std::vector<PoseTurn>& b) {
    a.insert(a.end(), b.begin(), b.end());
    return a;
  };
  const std::vector<PoseTurn> tpose = joined(arms(27), legs_apart(4));
  const std::vector<PoseTurn> apose = arms(-15);
  const std::vector<PoseTurn> arms_down_bent =
      joined(arms(-40), {{roles.elbow[0], Eigen::Vector3d::Zero(), 20}, {roles.elbow[1], Eigen::Vector3d::Zero(), 20}});
  const std::vector<PoseTurn> bent_knee = {{roles.upper_leg[0], Eigen::Vector3d::Zero(), 20},
                                           {roles.knee[0], Eigen::Vector3d::Zero(), -35}};
  return {{"tpose", "", tpose},
          {"apose", "", apose},
          {"armsdown_bent", "", arms_down_bent},
          {"bentknee", "", bent_knee},
          {"legsapart", "", legs_apart(12)},
          {"tpose_heavier", "heavier", tpose},
          {"armsdown_bent_heavy", "heavy", arms_down_bent},
          {"bentknee_child", "child", bent_knee}};
}

// CesiumMan moved by a smooth map (a body warp, or none), then posed by its
// own skin about the mapped joints, and remeshed. Truth: the pre-images and
// weights as for CesiumCase, the posed joints and their rotations as the
// bind, and the reference posed so for the clips.
std::optional<CaseInput> PosedCesiumCase(const PosedCaseSpec& spec, const ReferenceCharacter& cesium, const PointMap& map,
                                         double cell_size_m) {
  const rigcook::Primitive& body = cesium.scene.meshes[0].primitives[0];
  const Eigen::MatrixXd original = PositionsOf(body);
  const Eigen::MatrixXi F = FacesOf(body);
  Eigen::MatrixXd warped(original.rows(), 3);
  for (Eigen::Index v = 0; v < warped.rows(); ++v) warped.row(v) = map(original.row(v).transpose()).transpose();
  // The warped skeleton: the bind rotations at the mapped joints.
  rigcook::clone::SkeletonBind skeleton = rigcook::clone::SkeletonBind::Of(cesium.scene, 0);
  const rigcook::clone::SkeletonBind reference_skeleton = skeleton;
  std::vector<Eigen::Vector3d> warped_joints;
  for (size_t j = 0; j < skeleton.bind.size(); ++j) {
    warped_joints.push_back(map(skeleton.bind[j].block<3, 1>(0, 3)));
    skeleton.bind[j].block<3, 1>(0, 3) = warped_joints.back();
  }
  const rigcook::clone::JointRotations pose = PoseFromTurns(skeleton, spec.turns, cesium.frame.forward);
  const std::vector<Eigen::Matrix4d> skinning = rigcook::clone::SkinningMatrices(skeleton, pose);
  const std::vector<Eigen::Matrix4d> posed_bind = rigcook::clone::PosedBind(skeleton, pose);
  std::vector<rigcook::clone::Influences> vertex_influences(body.vertex_count());
  for (size_t v = 0; v < body.vertex_count(); ++v) vertex_influences[v] = {body.joints[v], body.weights[v]};
  Eigen::MatrixXd posed(original.rows(), 3);
  for (Eigen::Index v = 0; v < posed.rows(); ++v) {
    posed.row(v) = rigcook::clone::SkinPoint(skinning, vertex_influences[static_cast<size_t>(v)], warped.row(v).transpose()).transpose();
  }
  CaseInput input;
  input.name = "cesium_" + spec.name;
  input.reference = &cesium;
  CaseTruth& truth = input.truth;
  input.target = RemeshedCesium(spec.name, cesium, posed, cell_size_m, &truth);
  for (size_t j = 0; j < posed_bind.size(); ++j) {
    truth.joints.push_back(posed_bind[j].block<3, 1>(0, 3));
    truth.joint_rotations.push_back(rigcook::clone::Orthonormalize(posed_bind[j].topLeftCorner<3, 3>()));
  }
  truth.posed_reference = std::make_shared<const Scene>(rigcook::clone::PoseScene(cesium.scene, 0, reference_skeleton, pose));
  truth.pose = pose;
  // A point of the warped body, posed with the body (the weights at its closest point).
  auto unposed = std::make_shared<CaseInput::Unposed>();
  unposed->V = warped;
  unposed->F = F;
  unposed->joints = warped_joints;
  unposed->pose_point = [warped, F, vertex_influences, skinning](const Eigen::Vector3d& p) {
    std::vector<int> nearest;
    const std::vector<rigcook::clone::Influences> at = rigcook::clone::InfluencesAtClosestPoints(
        Eigen::MatrixXd(p.transpose()), warped, F, vertex_influences, &nearest);
    return rigcook::clone::SkinPoint(skinning, at[0], p);
  };
  input.unposed = unposed;
  // The landmarks where the map and the pose put them.
  input.map = [map, unposed](const Eigen::Vector3d& p) { return unposed->pose_point(map(p)); };
  input.landmarks = cesium.landmarks;
  input.landmarks.file = input.name + ".landmarks.json";
  for (rigcook::clone::Landmark& landmark : input.landmarks.landmarks) landmark.position = input.map(landmark.position);
  return input;
}

struct LimbJointError {
  std::string name;             // arnaud's joint
  int reference_joint = -1;     // CesiumMan skin index
  double error_percent = 0;     // of arnaud's height
  double baseline_percent = 0;  // the closest-point baseline's joint (the affine landmark fit)
  Eigen::Vector3d cloned, artist;
};

struct ArnaudResult {
  std::string label;
  bool ok = false;
  std::string error;
  int vertices = 0;
  double height = 0, clone_seconds = 0, residual = 0;
  int foldovers = 0;
  std::vector<LimbJointError> joints;
};


// CesiumMan cloned onto arnaud with its rig stripped; limb joints against the artist's.

ArnaudResult CesiumOntoArnaudCase(const ReferenceCharacter& cesium, const Scene& arnaud,
                                  const rigcook::clone::LandmarkSet& reference_landmarks,
                                  const std::optional<rigcook::clone::LandmarkSet>& given_target_landmarks,
                                  const std::string& label, const rigcook::clone::CloneOptions& clone_options,
                                  const std::string& out) {
  ArnaudResult result;
  const rigcook::Primitive& skinned = arnaud.meshes[0].primitives[0];
  const Eigen::MatrixXd positions = PositionsOf(skinned);  // world space already: World * IBM is the identity
  Scene target = StaticScene("arnaud_static", positions, skinned.indices);
  target.meshes[0].primitives[0].normals = skinned.normals.empty() ? target.meshes[0].primitives[0].normals : skinned.normals;
  target.meshes[0].primitives[0].texcoords = skinned.texcoords;
  target.materials = arnaud.materials;
  target.textures = arnaud.textures;
  target.samplers = arnaud.samplers;
  target.images = arnaud.images;
  target.meshes[0].primitives[0].material = skinned.material;
  result.vertices = static_cast<int>(skinned.vertex_count());
  result.height = BoxHeight(positions, kArnaudFrame.up);
  result.label = label;
  const rigcook::clone::LandmarkSet target_landmarks =
      given_target_landmarks ? *given_target_landmarks : SilhouetteLandmarks(positions, kArnaudFrame, "arnaud.landmarks.json");
  std::printf("\narnaud landmarks, %s (m):", label.c_str());
  for (const auto& landmark : target_landmarks.landmarks) {
    std::printf(" %s (%+.3f %+.3f %+.3f)", landmark.name.c_str(), landmark.position.x(), landmark.position.y(), landmark.position.z());
  }
  std::printf("\n");
  rigcook::plugin::Host host(nullptr);
  Json report;
  const auto start = std::chrono::steady_clock::now();
  rigcook::StatusOr<Scene> cloned =
      rigcook::clone::CloneRig(cesium.scene, target, reference_landmarks, target_landmarks, clone_options, host, &report);
  result.clone_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!cloned.ok()) {
    result.error = cloned.status().message();
    std::fprintf(stderr, "quality: cesium_on_arnaud: CloneRig failed: %s\n", result.error.c_str());
    return result;
  }
  CookAndReadBack("cesium_on_arnaud." + label, *cloned);
  const PointMap baseline_map = AffineLandmarkMap(reference_landmarks, target_landmarks);
  const std::vector<Eigen::Vector3d> reference_joints = BindJointPositions(cesium.scene.skins[0]);
  result.ok = true;
  result.foldovers = report["foldovers"].get<int>();
  result.residual = report["max_landmark_residual"].get<double>();
  const std::vector<rigcook::Matrix4> cloned_world = rigcook::ComputeWorldMatrices(*cloned);
  const std::vector<Eigen::Vector3d> artist = BindJointPositions(arnaud.skins[0]);
  // CesiumMan's unnamed limb joints (skin indices, identified by their bind
  // positions and parents, printed above) and arnaud's names for them.
  const std::vector<std::pair<int, std::string>> limbs = {
      {5, "LeftArm"},   {6, "RightArm"},   {7, "LeftForeArm"}, {8, "RightForeArm"}, {9, "LeftHand"},  {10, "RightHand"},
      {11, "LeftUpLeg"}, {12, "RightUpLeg"}, {13, "LeftLeg"},    {14, "RightLeg"},     {15, "LeftFoot"}, {16, "RightFoot"}};
  for (const auto& [reference_joint, name] : limbs) {
    LimbJointError joint;
    joint.name = name;
    joint.reference_joint = reference_joint;
    const int artist_joint = SkinJointNamed(arnaud, name);
    if (artist_joint < 0) {
      std::fprintf(stderr, "quality: arnaud has no joint %s\n", name.c_str());
      continue;
    }
    const rigcook::Matrix4& m = cloned_world[cloned->skins[0].joints[static_cast<size_t>(reference_joint)]];
    joint.cloned = Eigen::Vector3d(m[12], m[13], m[14]);
    joint.artist = artist[static_cast<size_t>(artist_joint)];
    joint.error_percent = 100 * (joint.cloned - joint.artist).norm() / result.height;
    joint.baseline_percent = 100 * (baseline_map(reference_joints[static_cast<size_t>(reference_joint)]) - joint.artist).norm() / result.height;
    result.joints.push_back(joint);
  }
  // The cloned arnaud posed at a few times of the first clip, as OBJ files
  // to look at.
  if (!cloned->animations.empty()) {
    const rigcook::Animation& clip = cloned->animations[0];
    float duration = 0;
    for (const rigcook::Channel& channel : clip.channels) {
      if (!channel.times.empty()) duration = std::max(duration, channel.times.back());
    }
    for (int k = 0; k <= 4; ++k) {
      const float time_s = duration * static_cast<float>(k) / 4;
      const std::vector<rigcook::Matrix4> world = rigcook::PoseWorldMatrices(*cloned, &clip, time_s);
      const std::vector<rigcook::Float3> posed = rigcook::SkinPositions(*cloned, MeshNode(*cloned), 0, world);
      std::string text;
      for (const rigcook::Float3& p : posed) text += "v " + std::to_string(p[0]) + " " + std::to_string(p[1]) + " " + std::to_string(p[2]) + "\n";
      const std::vector<uint32_t>& faces = cloned->meshes[cloned->nodes[MeshNode(*cloned)].mesh].primitives[0].indices;
      for (size_t t = 0; t + 2 < faces.size(); t += 3) {
        text += "f " + std::to_string(faces[t] + 1) + " " + std::to_string(faces[t + 1] + 1) + " " + std::to_string(faces[t + 2] + 1) + "\n";
      }
      std::ofstream(out + "/cesium_on_arnaud." + label + ".posed" + std::to_string(k) + ".obj") << text;
    }
  }
  std::fprintf(stderr, "quality: cesium_on_arnaud done (%.0f ms)\n", 1e3 * result.clone_seconds);
  return result;
}

// The targets a case must meet (issue-level figures): reshaped bodies beside
// the baseline, the pure remesh, the reference onto its own mesh. Returns the
// missed ones, comma-separated, or "ok".
std::string MissedTargets(const CaseResult& r) {
  std::string missed;
  auto check = [&](bool ok, const char* what) {
    if (!ok) missed += std::string(missed.empty() ? "" : ",") + what;
  };
  check(r.foldovers == 0, "folds");
  const bool self = r.name.find("self") != std::string::npos;
  const bool remesh = r.name.find("remesh") != std::string::npos;
  if (self) {
    check(r.clone.animated_max <= 0.1, "anim max");
    check(r.clone.weight_mean <= 0.002, "weights");
  } else if (remesh) {
    check(r.clone.joint_mean < 0.1, "joint mean");
    check(r.clone.animated_mean < 0.05, "anim mean");
  } else {
    check(r.clone.joint_mean <= 0.25, "joint mean");
    check(r.clone.joint_max <= 0.75, "joint max");
    check(r.clone.weight_mean <= 0.03, "weights");
    check(r.clone.animated_mean <= 0.15, "anim mean");
    check(r.clone.animated_p95 <= 0.5, "anim p95");
    check(r.clone.animated_max <= 2.0, "anim max");
    check(r.baseline.joint_mean >= 2 * r.clone.joint_mean, "2x joint");
    check(r.baseline.animated_mean >= 2 * r.clone.animated_mean, "2x anim mean");
    check(r.baseline.animated_p95 >= 2 * r.clone.animated_p95, "2x anim p95");
  }
  if (r.pose_error_max >= 0) check(r.pose_error_max <= 3.0, "pose");
  return missed.empty() ? "ok" : missed;
}

// One table per layout: the clone, the baseline beside it, their ratios, the
// correspondence against the known pre-images, and the targets missed.
void PrintTables(const std::vector<CaseResult>& results, int reference_vertices) {
  std::printf("\nrig cloning quality (%% of target height; weights: mean 0.5*L1); humanoid reference %d vertices\n", reference_vertices);
  int cases = 0, met = 0;
  for (const std::string& layout : LayoutNames()) {
    bool header = false;
    for (const CaseResult& r : results) {
      if (r.layout != layout) continue;
      if (!header) {
        std::printf("\nlayout %s\n", layout.c_str());
        std::printf("%-17s %6s | %-36s | %-36s | %-17s | %5s | %-21s | %8s | %s\n", "case", "verts",
                    "rigcook: joint mean/max weight anim mean/p95/max", "baseline: joint mean/max weight anim mean/p95",
                    "ratio joint anim p95", "folds", "corresp. mean/p95/max", "clone ms", "targets");
        header = true;
      }
      ++cases;
      if (r.failed) {
        std::printf("%-17s FAILED (error above)\n", r.name.c_str());
        continue;
      }
      const std::string missed = MissedTargets(r);
      met += missed == "ok";
      std::printf("%-17s %6d | %5.3f %5.3f %6.4f %5.3f %5.3f %5.3f | %5.3f %5.3f %6.4f %5.3f %5.3f       | %5.1f %5.1f %5.1f | %5d | %6.3f %6.3f %6.3f  | %8.0f | %s\n",
                  r.name.c_str(), r.vertices, r.clone.joint_mean, r.clone.joint_max, r.clone.weight_mean, r.clone.animated_mean,
                  r.clone.animated_p95, r.clone.animated_max, r.baseline.joint_mean, r.baseline.joint_max, r.baseline.weight_mean,
                  r.baseline.animated_mean, r.baseline.animated_p95, r.baseline.joint_mean / std::max(1e-12, r.clone.joint_mean),
                  r.baseline.animated_mean / std::max(1e-12, r.clone.animated_mean),
                  r.baseline.animated_p95 / std::max(1e-12, r.clone.animated_p95), r.foldovers, r.correspondence_mean,
                  r.correspondence_p95, r.correspondence_max, 1e3 * r.clone_seconds, missed.c_str());
    }
  }
  std::printf("\nposed targets: the fitted pose against the true one (degrees per joint, mean / max)\n");
  for (const CaseResult& r : results) {
    if (!r.failed && r.pose_error_max >= 0) {
      std::printf("%-27s %-7s | pose %5.2f %6.2f\n", r.name.c_str(), r.layout.c_str(), r.pose_error_mean, r.pose_error_max);
    }
  }
  std::printf("\ncorrespondence against the closest point on the reference as fitted (%% of height, mean / p95)\n");
  for (const CaseResult& r : results) {
    if (!r.failed) std::printf("%-17s %-7s | overlay %6.3f %6.3f | closest %6.3f %6.3f\n", r.name.c_str(), r.layout.c_str(),
                               r.correspondence_mean, r.correspondence_p95, r.closest_mean, r.closest_p95);
  }
  std::printf("\nthe root joint's share of the animated error (%% of height): root offset, animated mean as measured"
              " / with the root's bind offset taken out\n");
  for (const CaseResult& r : results) {
    if (!r.failed) {
      std::printf("%-27s %-7s | root %6.3f | animated %6.3f %6.3f\n", r.name.c_str(), r.layout.c_str(),
                  r.clone.root_error, r.clone.animated_mean, r.clone.animated_mean_true_root);
    }
  }
  std::printf("\ncases meeting every target: %d of %d\n", met, cases);
}


// The reference's own anatomical landmarks (with the loop), from its mesh and bind joints.
bool MarkAnatomically(ReferenceCharacter* reference, const std::string& file) {
  const rigcook::Primitive& body = reference->scene.meshes[0].primitives[0];
  std::string error;
  std::optional<rigcook::clone::LandmarkSet> set = rigcook::bench::PlaceAnatomicalLandmarks(
      PositionsOf(body), FacesOf(body), rigcook::bench::JointsByRole(reference->roles, BindJointPositions(reference->scene.skins[0])),
      reference->frame, true, file, &error);
  if (!set) {
    std::fprintf(stderr, "quality: %s: %s\n", file.c_str(), error.c_str());
    return false;
  }
  reference->anatomical = std::move(*set);
  return true;
}

// A humanoid case's target rebuilt of overlapping open pieces, as game
// characters are: "pieces" (a head, a shirt with the arms 4 mm out over the
// skin, trousers up to the hips; each piece runs 3% of the height past its
// seam under the next), or "shells" (the whole body with a shirt 6 mm and
// trousers 4 mm out over it). Every piece vertex keeps the truth of the body
// vertex it was copied from.
CaseInput PiecesCase(const CaseInput& whole, const std::string& kind) {
  const ReferenceCharacter& reference = *whole.reference;
  const rigcook::Primitive& body = whole.target.meshes[0].primitives[0];
  const Eigen::Vector3d up = reference.frame.up;
  const double neck = up.dot(whole.truth.joints[static_cast<size_t>(reference.roles.neck)]);
  const double waist = up.dot(whole.truth.joints[static_cast<size_t>(reference.roles.hips)]);
  const double band = 0.03 * whole.truth.height;
  struct Piece {
    std::function<bool(double)> keeps;  // by the face's centroid height
    double offset_m;
  };
  std::vector<Piece> pieces;
  if (kind == "pieces") {
    pieces = {{[&](double h) { return h > neck - band; }, 0.0},
              {[&](double h) { return h > waist - band && h < neck + band; }, 0.004},
              {[&](double h) { return h < waist + band; }, 0.0}};
  } else {
    pieces = {{[](double) { return true; }, 0.0},
              {[&](double h) { return h > waist - band && h < neck; }, 0.006},
              {[&](double h) { return h < waist + band; }, 0.004}};
  }
  std::vector<Eigen::Vector3d> positions;
  std::vector<rigcook::Float3> normals;
  std::vector<uint32_t> indices;
  std::vector<int> source;
  for (const Piece& piece : pieces) {
    std::vector<int> copy_of(body.vertex_count(), -1);
    for (size_t t = 0; t < body.triangle_count(); ++t) {
      double height = 0;
      for (int k = 0; k < 3; ++k) {
        const rigcook::Float3& p = body.positions[body.indices[3 * t + k]];
        height += up.dot(Eigen::Vector3d(p[0], p[1], p[2])) / 3;
      }
      if (!piece.keeps(height)) continue;
      for (int k = 0; k < 3; ++k) {
        const uint32_t v = body.indices[3 * t + k];
        if (copy_of[v] < 0) {
          copy_of[v] = static_cast<int>(positions.size());
          const rigcook::Float3& p = body.positions[v];
          const rigcook::Float3& n = body.normals[v];
          positions.push_back(Eigen::Vector3d(p[0], p[1], p[2]) + piece.offset_m * Eigen::Vector3d(n[0], n[1], n[2]));
          normals.push_back(n);
          source.push_back(static_cast<int>(v));
        }
        indices.push_back(static_cast<uint32_t>(copy_of[v]));
      }
    }
  }
  Eigen::MatrixXd V(static_cast<Eigen::Index>(positions.size()), 3);
  for (size_t v = 0; v < positions.size(); ++v) V.row(static_cast<Eigen::Index>(v)) = positions[v].transpose();
  CaseInput input;
  input.name = whole.name + "_" + kind;
  input.reference = whole.reference;
  input.target = StaticScene(input.name, V, indices);
  input.target.meshes[0].primitives[0].normals = normals;
  input.truth.height = whole.truth.height;
  input.truth.joints = whole.truth.joints;
  input.truth.pre_images.resize(V.rows(), 3);
  for (size_t v = 0; v < source.size(); ++v) {
    input.truth.influences.push_back(whole.truth.influences[static_cast<size_t>(source[v])]);
    input.truth.pre_images.row(static_cast<Eigen::Index>(v)) = whole.truth.pre_images.row(source[v]);
  }
  input.landmarks = whole.landmarks;
  input.map = whole.map;
  return input;
}

// The reference cloned onto its own mesh, stripped of its rig and exported in
// world space as a user would (CesiumMan's node turns it Z up to Y up): the
// truth is the reference itself.
CaseInput SelfCase(const std::string& name, const ReferenceCharacter& reference) {
  const rigcook::Primitive& body = reference.scene.meshes[0].primitives[0];
  const rigcook::Skin& skin = reference.scene.skins[0];
  const Eigen::Matrix4d bind_to_world = rigcook::clone::ToEigen(rigcook::ComputeWorldMatrices(reference.scene)[skin.joints[0]]) *
                                        rigcook::clone::ToEigen(skin.inverse_bind_matrices[0]);
  const PointMap map = [bind_to_world](const Eigen::Vector3d& p) { return Eigen::Vector3d((bind_to_world * p.homogeneous()).head<3>()); };
  CaseInput input;
  input.name = name;
  input.reference = &reference;
  input.map = map;
  const Eigen::MatrixXd bind_positions = PositionsOf(body);
  Eigen::MatrixXd positions(bind_positions.rows(), 3);
  for (Eigen::Index v = 0; v < positions.rows(); ++v) positions.row(v) = map(bind_positions.row(v).transpose()).transpose();
  input.target = StaticScene(name, positions, body.indices);
  input.truth.height = BoxHeight(bind_positions, reference.up_axis);
  for (const Eigen::Vector3d& joint : BindJointPositions(skin)) input.truth.joints.push_back(map(joint));
  input.truth.pre_images = bind_positions;
  for (size_t v = 0; v < body.vertex_count(); ++v) {
    rigcook::clone::Influences influences;
    influences.joints = body.joints[v];
    influences.weights = body.weights[v];
    input.truth.influences.push_back(influences);
  }
  const Eigen::Matrix3d rotation = bind_to_world.topLeftCorner<3, 3>();
  input.frame = rigcook::bench::AnatomicalFrame{(rotation * reference.frame.up).normalized(), (rotation * reference.frame.left).normalized(),
                                                (rotation * reference.frame.forward).normalized()};
  input.landmarks = reference.landmarks;
  for (rigcook::clone::Landmark& landmark : input.landmarks.landmarks) landmark.position = map(landmark.position);
  return input;
}

void PrintArnaud(const ArnaudResult& arnaud) {
  std::printf("\nCesiumMan onto arnaud (rig stripped), %s landmarks: %d vertices, height %.4f m\n", arnaud.label.c_str(),
              arnaud.vertices, arnaud.height);
  if (!arnaud.ok) {
    std::printf("  FAILED: CloneRig returned: %s\n", arnaud.error.c_str());
    return;
  }
  std::printf("  folds %d, landmark residual %.0e, clone %.0f ms\n", arnaud.foldovers, arnaud.residual, 1e3 * arnaud.clone_seconds);
  std::printf("%-13s %5s | %-25s | %-25s | %-14s | %s\n", "arnaud joint", "cesium", "cloned (m)", "artist (m)", "error % height",
              "baseline error %");
  double sum = 0, worst = 0, baseline_sum = 0, baseline_worst = 0;
  // Elbows, wrists, knees and ankles: where both rigs agree on what a joint is.
  double limb_sum = 0, limb_baseline_sum = 0;
  int limb_count = 0;
  for (const LimbJointError& j : arnaud.joints) {
    std::printf("%-13s %5d | %+.3f %+.3f %+.3f    | %+.3f %+.3f %+.3f    | %14.2f | %6.2f\n", j.name.c_str(), j.reference_joint,
                j.cloned.x(), j.cloned.y(), j.cloned.z(), j.artist.x(), j.artist.y(), j.artist.z(), j.error_percent, j.baseline_percent);
    sum += j.error_percent;
    worst = std::max(worst, j.error_percent);
    baseline_sum += j.baseline_percent;
    baseline_worst = std::max(baseline_worst, j.baseline_percent);
    if (j.name.find("Arm") == std::string::npos && j.name.find("UpLeg") == std::string::npos) {
      limb_sum += j.error_percent;
      limb_baseline_sum += j.baseline_percent;
      ++limb_count;
    }
  }
  if (!arnaud.joints.empty()) {
    std::printf("%-13s       | mean %.2f, max %.2f; baseline mean %.2f, max %.2f\n", "limb joints", sum / arnaud.joints.size(), worst,
                baseline_sum / arnaud.joints.size(), baseline_worst);
  }
  if (limb_count > 0) {
    std::printf("%-13s       | elbows, wrists, knees, ankles: mean %.2f vs baseline %.2f (%.2fx)\n", "", limb_sum / limb_count,
                limb_baseline_sum / limb_count, limb_sum / std::max(1e-12, limb_baseline_sum));
  }
}

}  // namespace

int main(int argc, char** argv) {
  namespace procedural = rigcook::procedural;
  std::string cases = Argument(argc, argv, "--cases", "");
  std::vector<std::string> layouts;
  {
    std::stringstream list(Argument(argc, argv, "--layouts", "given,sparse,nocuts,auto"));
    for (std::string name; std::getline(list, name, ',');) {
      if (std::find(LayoutNames().begin(), LayoutNames().end(), name) == LayoutNames().end()) {
        std::fprintf(stderr, "quality: unknown layout '%s' (given, sparse, nocuts, auto)\n", name.c_str());
        return 2;
      }
      layouts.push_back(name);
    }
  }
  rigcook::clone::CloneOptions clone_options;
  clone_options.correspondence.boundary_smoothing_sweeps =
      std::stoi(Argument(argc, argv, "--boundary-smoothing", std::to_string(clone_options.correspondence.boundary_smoothing_sweeps)));
  clone_options.correspondence.silhouette_floor =
      std::stod(Argument(argc, argv, "--silhouette-floor", std::to_string(clone_options.correspondence.silhouette_floor)));
  clone_options.warp_reference_metric = Argument(argc, argv, "--warp-reference", "1") == "1";
  clone_options.fit_reference_surface = Argument(argc, argv, "--fit-reference", "1") == "1";
  clone_options.estimate_pose = Argument(argc, argv, "--estimate-pose", clone_options.estimate_pose ? "1" : "0") == "1";
  clone_options.min_pose_gain = std::stod(Argument(argc, argv, "--min-pose-gain", std::to_string(clone_options.min_pose_gain)));
  clone_options.min_pose_bone = std::stod(Argument(argc, argv, "--min-pose-bone", std::to_string(clone_options.min_pose_bone)));
  clone_options.min_bone_pose_degrees =
      std::stod(Argument(argc, argv, "--min-bone-pose-degrees", std::to_string(clone_options.min_bone_pose_degrees)));
  clone_options.pose_from_cloned_bones = Argument(argc, argv, "--pose-from-bones", clone_options.pose_from_cloned_bones ? "1" : "0") == "1";
  clone_options.pose_search_from_landmarks =
      Argument(argc, argv, "--pose-search-from-landmarks", clone_options.pose_search_from_landmarks ? "1" : "0") == "1";
  clone_options.pose_pass_vertices =
      std::stoi(Argument(argc, argv, "--pose-pass-vertices", std::to_string(clone_options.pose_pass_vertices)));
  clone_options.pose_search_min_vertices = std::stoi(
      Argument(argc, argv, "--pose-search-min-vertices", std::to_string(clone_options.pose_search_min_vertices)));
  clone_options.min_pose_degrees = std::stod(Argument(argc, argv, "--min-pose-degrees", std::to_string(clone_options.min_pose_degrees)));
  clone_options.pose_fit.surface_weight = std::stod(Argument(argc, argv, "--pose-surface-weight", std::to_string(clone_options.pose_fit.surface_weight)));
  clone_options.pose_fit.rest_prior = std::stod(Argument(argc, argv, "--pose-prior", std::to_string(clone_options.pose_fit.rest_prior)));
  clone_options.pose_fit.surface_samples = std::stoi(Argument(argc, argv, "--pose-samples", std::to_string(clone_options.pose_fit.surface_samples)));
  clone_options.pose_fit.max_sweeps = std::stoi(Argument(argc, argv, "--pose-sweeps", std::to_string(clone_options.pose_fit.max_sweeps)));
  clone_options.correspondence.resolve_loop_landmarks = Argument(argc, argv, "--resolve-loops", "1") == "1";
  clone_options.correspondence.refine_by_closest_point = Argument(argc, argv, "--refine-closest", "1") == "1";
  clone_options.correspondence.refine_radius =
      std::stod(Argument(argc, argv, "--refine-radius", std::to_string(clone_options.correspondence.refine_radius)));
  clone_options.base_fit_max_edge = std::stod(Argument(argc, argv, "--base-fit-max-edge", std::to_string(clone_options.base_fit_max_edge)));
  clone_options.surface_fit.follow_fitted_shape = Argument(argc, argv, "--fit-follow", "0") == "1";
  clone_options.surface_fit.rounds = std::stoi(Argument(argc, argv, "--fit-rounds", std::to_string(clone_options.surface_fit.rounds)));
  clone_options.surface_fit.initial_stiffness =
      std::stod(Argument(argc, argv, "--fit-initial-stiffness", std::to_string(clone_options.surface_fit.initial_stiffness)));
  clone_options.surface_fit.final_stiffness =
      std::stod(Argument(argc, argv, "--fit-final-stiffness", std::to_string(clone_options.surface_fit.final_stiffness)));
  clone_options.correspondence.guide_reference_cut = Argument(argc, argv, "--guide-cut", "1") == "1";
  clone_options.correspondence.project_reference_boundary = Argument(argc, argv, "--project-boundary", "1") == "1";
  clone_options.warp_stiffness = std::stod(Argument(argc, argv, "--warp-stiffness", std::to_string(clone_options.warp_stiffness)));
  clone_options.refine_ratio = std::stod(Argument(argc, argv, "--refine-ratio", std::to_string(clone_options.refine_ratio)));
  clone_options.refine_floor = std::stod(Argument(argc, argv, "--refine-floor", std::to_string(clone_options.refine_floor)));
  clone_options.exact_landmarks = Argument(argc, argv, "--exact-landmarks", "1") == "1";
  clone_options.landmark_fit_sigma =
      std::stod(Argument(argc, argv, "--landmark-fit-sigma", std::to_string(clone_options.landmark_fit_sigma)));
  clone_options.landmark_fit_count =
      std::stoi(Argument(argc, argv, "--landmark-fit-count", std::to_string(clone_options.landmark_fit_count)));
  clone_options.correspondence.silhouette_plane_weight =
      std::stod(Argument(argc, argv, "--plane-weight", std::to_string(clone_options.correspondence.silhouette_plane_weight)));
  clone_options.correspondence.conformal.chi_weight =
      std::stod(Argument(argc, argv, "--chi-weight", std::to_string(clone_options.correspondence.conformal.chi_weight)));
  const double cesium_cell_size_m = std::stod(Argument(argc, argv, "--cesium-cell-size", "0.012"));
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
  g_cooked.registry = &registry;
  g_cooked.folder = out;
  rigcook::Reporter reporter;
  ReferenceCharacter humanoid;
  humanoid.scene = *rigcook::ReadScene(registry, out + "/reference.gltf", {}, reporter);
  humanoid.landmarks = *rigcook::clone::ReadLandmarks(out + "/reference.landmarks.json");
  humanoid.up_axis = 1;
  const Eigen::MatrixXd reference_positions = PositionsOf(humanoid.scene.meshes[0].primitives[0]);
  humanoid.hip_height = HipHeight(BindJointPositions(humanoid.scene.skins[0])[0], reference_positions, humanoid.up_axis);

  std::string missing_joint;
  const std::optional<rigcook::bench::JointRoles> humanoid_roles =
      rigcook::bench::RolesByName(humanoid.scene, rigcook::bench::HumanoidRoleNames(), &missing_joint);
  if (!humanoid_roles) {
    std::fprintf(stderr, "quality: the humanoid reference has no joint %s\n", missing_joint.c_str());
    return 1;
  }
  humanoid.roles = *humanoid_roles;
  if (!MarkAnatomically(&humanoid, "reference.anatomical.landmarks.json")) return 1;

  std::vector<CaseInput> inputs;
  for (const std::string& name : files.variants) {
    CaseInput input;
    input.name = name;
    input.reference = &humanoid;
    input.target = *rigcook::ReadScene(registry, out + "/" + name + ".obj", {}, reporter);
    input.landmarks = *rigcook::clone::ReadLandmarks(out + "/" + name + ".landmarks.json");
    const Truth truth = ReadTruth(out + "/" + name + ".truth.json", out + "/" + name + ".obj");
    const procedural::HumanoidCharacter variant = procedural::MakeHumanoidVariant(*procedural::MakeBodyWarp(name), files.variant_meshing);
    input.truth = HumanoidCaseTruth(truth, input.target, humanoid.scene, variant);
    input.map = [warp = *procedural::MakeBodyWarp(name)](const Eigen::Vector3d& p) { return warp.Apply(p); };
    inputs.push_back(std::move(input));
  }
  // Characters in pieces, from the taller and the heavier body.
  for (size_t i = 0, count = inputs.size(); i < count; ++i) {
    if (inputs[i].name != "tall_thin" && inputs[i].name != "heavy") continue;
    inputs.push_back(PiecesCase(inputs[i], "pieces"));
    inputs.push_back(PiecesCase(inputs[i], "shells"));
  }
  if (cases.empty()) inputs.push_back(SelfCase("self", humanoid));

  // The real-asset cases, when the shared assets are present.
  const std::string cesium_path = std::string(RIGCOOK_BENCH_SHARED_DIR) + "/assets/khronos/cesium_man.gltf";
  const std::string arnaud_path = std::string(RIGCOOK_BENCH_SHARED_DIR) + "/assets/pab/arnaud.glb";
  std::vector<ArnaudResult> arnaud_results;
  ReferenceCharacter cesium, marked;
  if (HasFlag(argc, argv, "--no-real-assets")) {
    std::fprintf(stderr, "quality: real-asset cases skipped (--no-real-assets)\n");
  } else if (!std::filesystem::exists(cesium_path)) {
    std::fprintf(stderr, "quality: %s is absent; skipping the CesiumMan remesh and CesiumMan onto arnaud cases\n", cesium_path.c_str());
  } else {
    cesium.scene = *rigcook::ReadScene(registry, cesium_path, {}, reporter);
    cesium.up_axis = kCesiumFrame.up;
    const Eigen::MatrixXd cesium_positions = PositionsOf(cesium.scene.meshes[0].primitives[0]);
    cesium.landmarks = SilhouetteLandmarks(cesium_positions, kCesiumFrame, "cesium.landmarks.json");

    cesium.hip_height = HipHeight(BindJointPositions(cesium.scene.skins[0])[0], cesium_positions, cesium.up_axis);
    std::printf("\nCesiumMan: %zu vertices, %zu distinct positions, height %.4f m\n", static_cast<size_t>(cesium_positions.rows()),
                DistinctPositions(cesium.scene.meshes[0].primitives[0]), BoxHeight(cesium_positions, cesium.up_axis));
    PrintSkinJoints(cesium.scene, "CesiumMan");
    // The remesh case marks the front and back of every joint too (the same
    // positions on both sides: the remesh is the identity map); arnaud, a
    // different character, gets the silhouette landmarks alone.
    cesium.roles = rigcook::bench::CesiumRoles();
    cesium.frame = {Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitX()};
    if (!MarkAnatomically(&cesium, "cesium.anatomical.landmarks.json")) return 1;
    marked = cesium;
    if (!HasFlag(argc, argv, "--cesium-silhouette-only") &&
        !MarkCesiumLandmarks(cesium.scene.skins[0], cesium_positions, cesium.scene.meshes[0].primitives[0].indices, kCesiumFrame,
                             0.03, &marked.landmarks)) {
      std::fprintf(stderr, "quality: CesiumMan's joint landmarks could not all be placed; the remesh case uses the silhouette six\n");
    }
    // The procedural body warps act in the humanoid's frame (Y up, facing +Z,
    // 1.75 m tall): CesiumMan (Z up, facing +X) is carried there and back.
    // Only their trunk stage (heights, widths and depths by height band): the
    // arm stage stretches along x, an arm's length only in a T-pose, and would
    // push CesiumMan's hanging hands into its thighs.
    const double scale = 1.75 / BoxHeight(cesium_positions, cesium.up_axis);
    const auto to_humanoid = [scale](const Eigen::Vector3d& p) { return Eigen::Vector3d(scale * p.y(), scale * p.z(), scale * p.x()); };
    const auto from_humanoid = [scale](const Eigen::Vector3d& q) { return Eigen::Vector3d(q.z() / scale, q.x() / scale, q.y() / scale); };
    std::vector<procedural::BodyWarp> cesium_warps;
    {
      std::stringstream list(Argument(argc, argv, "--cesium-cases", "remesh,tall_thin,heavy,child,heavier,young"));
      for (std::string name; std::getline(list, name, ',');) {
        if (name == "none") continue;
        std::optional<procedural::BodyWarp> warp = procedural::MakeBodyWarp(name);
        if (!warp) {
          std::fprintf(stderr, "quality: unknown CesiumMan case '%s' (a body warp preset, or none)\n", name.c_str());
          return 2;
        }
        cesium_warps.push_back(std::move(*warp));
      }
    }
    for (procedural::BodyWarp warp : cesium_warps) {  // a copy: its arm stage is dropped
      if (warp.stages.size() == 2) warp.stages.erase(warp.stages.begin());  // arm stage, then trunk stage
      const PointMap map = [warp, to_humanoid, from_humanoid](const Eigen::Vector3d& p) { return from_humanoid(warp.Apply(to_humanoid(p))); };
      if (std::optional<CaseInput> input = CesiumCase(warp.name, marked, map, cesium_cell_size_m)) inputs.push_back(std::move(*input));
    }
    // Targets in other rest poses, alone and with the reshapes.
    std::vector<std::string> posed_names;
    {
      std::stringstream list(Argument(argc, argv, "--posed-cases", "all"));
      for (std::string name; std::getline(list, name, ',');) posed_names.push_back(name);
    }
    for (const PosedCaseSpec& spec : CesiumPosedCases(cesium.roles)) {
      if (posed_names != std::vector<std::string>{"all"} &&
          std::find(posed_names.begin(), posed_names.end(), spec.name) == posed_names.end()) {
        continue;
      }
      PointMap map = [](const Eigen::Vector3d& p) { return p; };
      if (!spec.warp.empty()) {
        procedural::BodyWarp warp = *procedural::MakeBodyWarp(spec.warp);
        if (warp.stages.size() == 2) warp.stages.erase(warp.stages.begin());
        map = [warp, to_humanoid, from_humanoid](const Eigen::Vector3d& p) { return from_humanoid(warp.Apply(to_humanoid(p))); };
      }
      if (std::optional<CaseInput> input = PosedCesiumCase(spec, marked, map, cesium_cell_size_m)) inputs.push_back(std::move(*input));
    }
    inputs.push_back(SelfCase("cesium_self", marked));
    if (!std::filesystem::exists(arnaud_path)) {
      std::fprintf(stderr, "quality: %s is absent; skipping the CesiumMan onto arnaud case\n", arnaud_path.c_str());
    } else {
      const Scene arnaud = *rigcook::ReadScene(registry, arnaud_path, {}, reporter);
      PrintSkinJoints(arnaud, "arnaud");
      arnaud_results.push_back(CesiumOntoArnaudCase(cesium, arnaud, cesium.landmarks, std::nullopt, "silhouette", clone_options, out));
      // The sparse layout placed by anatomical rules from arnaud's artist joints.
      const rigcook::Primitive& skinned = arnaud.meshes[0].primitives[0];
      std::string placement_error = "its joints are not named as expected";
      const std::optional<rigcook::bench::JointRoles> arnaud_roles = rigcook::bench::RolesByName(arnaud, rigcook::bench::ArnaudRoleNames());
      const std::optional<rigcook::clone::LandmarkSet> arnaud_landmarks = !arnaud_roles ? std::nullopt : rigcook::bench::PlaceAnatomicalLandmarks(
          PositionsOf(skinned), FacesOf(skinned), rigcook::bench::JointsByRole(*arnaud_roles, BindJointPositions(arnaud.skins[0])),
          rigcook::bench::AnatomicalFrame{}, true, "arnaud.anatomical.landmarks.json", &placement_error);
      if (!arnaud_landmarks) {
        std::fprintf(stderr, "quality: arnaud: the sparse layout cannot be placed: %s\n", placement_error.c_str());
      } else {
        arnaud_results.push_back(
            CesiumOntoArnaudCase(cesium, arnaud, cesium.anatomical, arnaud_landmarks, "sparse", clone_options, out));
      }
      // No landmarks given: placed on CesiumMan from its skeleton, on arnaud
      // (its rig stripped) from its shape with CesiumMan's proportions.
      if (std::find(layouts.begin(), layouts.end(), "auto") != layouts.end()) {
        const rigcook::StatusOr<rigcook::clone::PlacedLandmarks>& on_cesium = cesium.Automatic();
        const Scene arnaud_static = StaticScene("arnaud_static", PositionsOf(skinned), skinned.indices);
        const rigcook::StatusOr<rigcook::clone::PlacedLandmarks> on_arnaud =
            on_cesium.ok() ? rigcook::clone::PlaceLandmarks(arnaud_static, -1, &on_cesium->proportions)
                           : rigcook::StatusOr<rigcook::clone::PlacedLandmarks>(on_cesium.status());
        if (!on_arnaud.ok()) {
          std::fprintf(stderr, "quality: arnaud: the auto layout cannot be placed: %s\n", on_arnaud.status().message().c_str());
        } else {
          arnaud_results.push_back(CesiumOntoArnaudCase(cesium, arnaud, on_cesium->landmarks, on_arnaud->landmarks, "auto",
                                                        clone_options, out));
        }
      }
    }
  }

  std::vector<CaseResult> results;
  for (const std::string& layout : layouts) {
    for (const CaseInput& input : inputs) {
      const auto landmarks = LayoutLandmarks(layout, input);
      std::optional<CaseResult> result;
      if (landmarks) {
        result = EvaluateCase(input.name + (layout == "given" ? "" : "." + layout), *input.reference, input.target,
                              landmarks->first, landmarks->second, input.truth, clone_options,
                              layout == "auto" ? &landmarks->first : nullptr);
      }
      if (!result) {
        CaseResult failed;
        failed.name = input.name;
        failed.failed = true;
        result = failed;
      }
      result->name = input.name;
      result->layout = layout;
      results.push_back(*result);
    }
  }
  PrintTables(results, static_cast<int>(reference_positions.rows()));
  if (!g_placement.empty()) PrintPlacement();
  for (const ArnaudResult& arnaud : arnaud_results) PrintArnaud(arnaud);
  std::printf("\ncooked files written and read back: %d, failed: %d\n", g_cooked.written, g_cooked.failed);
  std::printf("files in %s\n", out.c_str());
  return g_cooked.failed == 0 ? 0 : 1;
}
