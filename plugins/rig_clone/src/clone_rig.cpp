#include "clone_rig.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>

#include <Eigen/Geometry>
#include <Eigen/SVD>

#include "assemble_rigged_scene.h"
#include "character_surface.h"
#include "geometry/envelope_surface.h"
#include "geometry/fit_surface.h"
#include "geometry/landmark_warp.h"
#include "geometry/parallel_for.h"
#include "geometry/point_tree.h"
#include "geometry/ray_caster.h"
#include "geometry/simplify_surface.h"
#include "geometry/surface_closest_points.h"
#include "rig_math.h"
#include "transfer_joints.h"
#include "transfer_weights.h"

namespace rigcook::clone {
namespace {

using Json = nlohmann::json;
using Clock = std::chrono::steady_clock;

double Since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// Nearest main-body vertex of a surface for each landmark. A landmark must lie
// within max_distance of the surface (any part of it); one that lies on a
// separate part is snapped to the body's nearest vertex all the same, with a
// note, so that a loop through it can still be cut on the body.
StatusOr<std::vector<int>> Snap(const LandmarkSet& landmarks, const CharacterSurface& surface, double max_distance,
                                plugin::Host& host) {
  std::vector<int> candidates;
  for (int v = 0; v < static_cast<int>(surface.on_main_body.size()); ++v) {
    if (surface.on_main_body[v]) candidates.push_back(v);
  }
  Eigen::MatrixXd V(static_cast<Eigen::Index>(candidates.size()), 3);
  for (size_t i = 0; i < candidates.size(); ++i) V.row(static_cast<Eigen::Index>(i)) = surface.V.row(candidates[i]);
  RIGCOOK_ASSIGN_OR_RETURN(std::vector<int> snapped,
                           SnapLandmarks(landmarks, V, std::numeric_limits<double>::infinity()));
  for (size_t i = 0; i < snapped.size(); ++i) {
    const double distance = (V.row(snapped[i]).transpose() - landmarks.landmarks[i].position).norm();
    if (distance > max_distance) {
      // Far from the body: it must at least lie on some other part (the
      // whole surface is searched only for these few).
      LandmarkSet one;
      one.file = landmarks.file;
      one.landmarks = {landmarks.landmarks[i]};
      RIGCOOK_RETURN_IF_ERROR(SnapLandmarks(one, surface.welded.V, max_distance).status());
      host.Warn(landmarks.file, "landmark \"" + landmarks.landmarks[i].name + "\"",
                "lies on a separate part, " + std::to_string(distance) +
                    " from the main body; the body's correspondence uses the body's nearest point");
    }
    snapped[i] = candidates[static_cast<size_t>(snapped[i])];
  }
  return snapped;
}

// A separate part needs this many landmarks of its own to be mapped through
// the warped reference rather than take the nearest weighted vertex's weights.
constexpr int kLandmarksForSeparatePart = 3;
// A part with fewer landmarks is mapped the same way when the warped reference
// lies within this fraction of the diagonal of its vertices, on average.
constexpr double kPartOnWarpFraction = 0.005;

// Per part of the target: how many of its landmarks lie closer to that part
// than to any other (0 for the main body, which the correspondence covers).
std::vector<int> LandmarksPerSeparatePart(const LandmarkSet& landmarks, const CharacterSurface& surface,
                                          double max_distance) {
  std::vector<int> count(static_cast<size_t>(std::max(surface.part_count, 0)), 0);
  if (surface.part_count <= 1) return count;
  const Eigen::MatrixXd& V = surface.welded.V;
  const PointTree tree(V);
  for (const Landmark& landmark : landmarks.landmarks) {
    double distance_squared = 0;
    const Eigen::Index nearest = tree.Nearest(landmark.position.data(), &distance_squared);
    const int part = surface.part_of_vertex[static_cast<size_t>(nearest)];
    if (part < 0 || part == surface.main_part || std::sqrt(distance_squared) > max_distance) continue;
    ++count[static_cast<size_t>(part)];
  }
  return count;
}

// Rows of V at the given vertices.
Eigen::MatrixXd RowsAt(const Eigen::MatrixXd& V, const std::vector<int>& vertices) {
  Eigen::MatrixXd rows(static_cast<Eigen::Index>(vertices.size()), 3);
  for (size_t i = 0; i < vertices.size(); ++i) rows.row(static_cast<Eigen::Index>(i)) = V.row(vertices[i]);
  return rows;
}

Eigen::MatrixXd Transformed(const Eigen::MatrixXd& V, const Eigen::Matrix4d& transform) {
  return (V * transform.topLeftCorner<3, 3>().transpose()).rowwise() + transform.topRightCorner<3, 1>().transpose();
}

struct ReferenceRig {
  int skin = -1;
  std::vector<int> joint_nodes;       // skin order
  std::vector<int> parent_joint;      // skin index of the nearest joint ancestor, -1 for roots
  std::vector<Eigen::Matrix4d> bind;  // inverse of each inverse bind matrix, bind space
  Eigen::MatrixXd positions;          // J by 3
  Eigen::MatrixXd bone_directions;    // J by 3
  Eigen::Matrix4d bind_to_world = Eigen::Matrix4d::Identity();
};

ReferenceRig DescribeRig(const Scene& scene, int skin_index) {
  ReferenceRig rig;
  rig.skin = skin_index;
  const Skin& skin = scene.skins[skin_index];
  rig.joint_nodes = skin.joints;
  const size_t count = skin.joints.size();
  SkeletonBind skeleton = SkeletonBind::Of(scene, skin_index);
  rig.parent_joint = std::move(skeleton.parent);
  rig.bind = std::move(skeleton.bind);
  rig.positions.resize(static_cast<Eigen::Index>(count), 3);
  for (size_t j = 0; j < count; ++j) rig.positions.row(static_cast<Eigen::Index>(j)) = rig.bind[j].block<3, 1>(0, 3).transpose();
  // Bone directions: towards the child joint when there is exactly one, else
  // along the bone from the parent.
  rig.bone_directions = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(count), 3);
  std::vector<std::vector<int>> children(count);
  for (size_t j = 0; j < count; ++j) {
    if (rig.parent_joint[j] >= 0) children[rig.parent_joint[j]].push_back(static_cast<int>(j));
  }
  for (size_t j = 0; j < count; ++j) {
    Eigen::Vector3d direction = Eigen::Vector3d::Zero();
    if (children[j].size() == 1) {
      direction = rig.positions.row(children[j][0]) - rig.positions.row(static_cast<Eigen::Index>(j));
    } else if (rig.parent_joint[j] >= 0) {
      direction = rig.positions.row(static_cast<Eigen::Index>(j)) - rig.positions.row(rig.parent_joint[j]);
    }
    if (direction.norm() > 1e-9) rig.bone_directions.row(static_cast<Eigen::Index>(j)) = direction.normalized();
  }
  // World = bind_to_world * bind space, read off the first root joint in its
  // rest pose (exact when the rest pose is the bind pose).
  const std::vector<Matrix4> world = ComputeWorldMatrices(scene);
  for (size_t j = 0; j < count; ++j) {
    if (rig.parent_joint[j] >= 0) continue;
    rig.bind_to_world = ToEigen(world[skin.joints[j]]) * ToEigen(skin.inverse_bind_matrices[j]);
    break;
  }
  return rig;
}

// A surface as it was before a refinement: its vertex count, faces, how many
// vertices had been inserted, and its mean edge.
struct SurfaceLevel {
  Eigen::Index vertices = 0;
  Eigen::MatrixXi F;
  size_t inserted = 0;
  double mean_edge = 0;

  static SurfaceLevel Of(const CharacterSurface& surface) {
    return {surface.V.rows(), surface.F, surface.inserted.size(), MeanEdgeLength(surface)};
  }
};

// FitSurface on a refined surface, at the resolution it had before: the
// first base_vertices rows of V (faces base_F) are fitted, every vertex
// inserted since (refinement midpoints, landmarks) moves by the interpolated
// displacement of its parents, and the landmark vertices are then placed on
// their targets. The refined surface has four or sixteen times the vertices
// and no more shape to fit than its parents.
SurfaceFitResult FitRefinedSurface(const SurfaceClosestPoints& target, const Eigen::MatrixXi& base_F, Eigen::Index base_vertices,
                                   const std::vector<InsertedVertex>& inserted, const std::vector<int>& pinned,
                                   const Eigen::MatrixXd& pinned_positions, const SurfaceFitOptions& options,
                                   Eigen::MatrixXd* V) {
  Eigen::MatrixXd base = V->topRows(base_vertices);
  const SurfaceFitResult result = FitSurface(target, base_F, {}, Eigen::MatrixXd(0, 3), options, &base);
  Eigen::MatrixXd displacement = Eigen::MatrixXd::Zero(V->rows(), 3);
  displacement.topRows(base_vertices) = base - V->topRows(base_vertices);
  for (const InsertedVertex& vertex : inserted) {
    Eigen::RowVector3d d = Eigen::RowVector3d::Zero();
    for (int k = 0; k < 3; ++k) {
      if (vertex.corners[k] >= 0) d += vertex.barycentric[k] * displacement.row(vertex.corners[k]);
    }
    displacement.row(vertex.vertex) = d;
  }
  *V += displacement;
  for (size_t p = 0; p < pinned.size(); ++p) V->row(pinned[p]) = pinned_positions.row(static_cast<Eigen::Index>(p));
  return result;
}

// Lowest point along the world's up axis (+Y) of a surface, given the map from
// its space to world.
double FloorHeight(const CharacterSurface& surface, const Eigen::Matrix4d& to_world) {
  double lowest = std::numeric_limits<double>::max();
  for (Eigen::Index v = 0; v < surface.welded.V.rows(); ++v) {
    const Eigen::Vector4d p = to_world * surface.welded.V.row(v).transpose().homogeneous();
    lowest = std::min(lowest, p.y());
  }
  return lowest;
}

Json PatchReportJson(const PatchPairReport& report) {
  return {{"anchors", report.anchors},
          {"reference_triangles", report.reference_triangles},
          {"target_triangles", report.target_triangles},
          {"foldovers_after_conformal_map", {{"reference", report.reference_foldovers}, {"target", report.target_foldovers}}},
          {"relaxed_vertices", report.relaxed_vertices},
          {"relaxation_fallback", report.relaxation_fallback},
          {"foldovers", report.remaining_foldovers},
          {"aligned_landmarks", report.aligned_landmarks},
          {"max_landmark_residual", report.max_landmark_residual}};
}

// A reference (aligned or warped) lies on the target when its mean distance to
// the target's vertices is below this fraction of the target's diagonal: the
// procedural body variants warp to 0.25-0.45%, CesiumMan onto arnaud (six
// landmarks, A-pose onto T-pose) only to 2.3%.
constexpr double kOnSurfaceFraction = 0.01;

// Midpoint subdivisions of either surface at most (each quadruples its faces).
constexpr int kMaxRefinements = 3;

// LandmarksShowAnotherPose: how much better the landmarks must fit posed
// than at rest (CesiumMan's landmarks on arnaud, a T-pose: 3.8; on CesiumMan
// posed: 30-130; a remesh in the same pose: about 1).
constexpr double kPosedLandmarkGain = 2.5;

// Mean distance from the rows of a point set to the nearest vertex of a
// surface, over every stride-th point, at most kDistanceSamples of them (the
// mean only decides whether the reference lies on the target).
constexpr Eigen::Index kDistanceSamples = 20000;

double MeanDistanceToVertices(const SurfaceClosestPoints& surface, const Eigen::MatrixXd& points) {
  const Eigen::Index stride = std::max<Eigen::Index>(1, points.rows() / kDistanceSamples);
  const Eigen::Index count = (points.rows() + stride - 1) / stride;
  // Measured on all cores, summed in one order: the same mean on any machine.
  std::vector<double> distances(static_cast<size_t>(count));
  ParallelFor(count, 1024, [&](int64_t begin, int64_t end) {
    for (int64_t i = begin; i < end; ++i) {
      distances[static_cast<size_t>(i)] = surface.NearestVertexDistance(points.row(i * stride).transpose());
    }
  });
  double sum = 0;
  for (double d : distances) sum += d;
  return count > 0 ? sum / static_cast<double>(count) : 0.0;
}

// A piece is large when it holds at least this fraction of the target's faces.
constexpr double kLargePieceFraction = 0.05;
// The envelope's cell, as a fraction of the bounding-box diagonal: pieces up
// to about two cells apart are enclosed together, a part farther off (a head
// lifted 6 cm off the neck) stays separate. The scales are tried in turn.
constexpr double kEnvelopeCellFraction = 0.004;
constexpr double kEnvelopeCellScales[] = {1.0, 1.25, 0.8, 1.5};
constexpr int kEnvelopeClosingRadii[] = {0, 1};  // voxels, tried in turn (EnvelopeFor)
// Envelope components smaller than this fraction of its faces (an eye in
// front of the face) are left out; the vertices around them project onto the body.
constexpr double kEnvelopeMinComponentFraction = 0.05;

// Two or more parts of at least kLargePieceFraction of the faces each.
bool HasLargePieces(const CharacterSurface& surface) {
  if (surface.part_count < 2) return false;
  std::vector<int> faces(static_cast<size_t>(surface.part_count), 0);
  for (Eigen::Index f = 0; f < surface.welded.F.rows(); ++f) {
    const int part = surface.part_of_vertex[static_cast<size_t>(surface.welded.F(f, 0))];
    if (part >= 0) ++faces[static_cast<size_t>(part)];
  }
  const double total = static_cast<double>(surface.welded.F.rows());
  return std::count_if(faces.begin(), faces.end(), [&](int n) { return n >= kLargePieceFraction * total; }) >= 2;
}

// The envelope of the pieces, or nullopt (with a warning) when they enclose
// no single body (a head floating well off the neck).
std::optional<Envelope> EnvelopeFor(const CharacterSurface& surface, const std::string& file, plugin::Host& host) {
  // A crease finer than the cells (an armpit under a sleeve) can leave a
  // handle through the envelope, which no cut makes a disk: the next cell
  // size is tried until the envelope is one sphere. The envelope is first
  // traced without the morphological closing, which also fills the creases
  // between the thighs and under the arms (the crotch of the envelope then
  // lies lower than the body's, and the correspondence slides up the legs
  // by up to a cell); with the closing only when the envelope without it
  // leaves the pieces apart or keeps a handle at every cell size.
  std::string error;
  std::optional<Envelope> envelope;
  EnvelopeOptions options;
  options.min_component_fraction = kEnvelopeMinComponentFraction;
  for (const int closing : kEnvelopeClosingRadii) {
    options.closing_radius = closing;
    for (const double scale : kEnvelopeCellScales) {
      options.cell_size = scale * kEnvelopeCellFraction * surface.diagonal;
      envelope = EnvelopeOfPieces(surface.welded.V, surface.welded.F, options, &error);
      if (!envelope) {
        host.Warn(file, "mesh", "its pieces could not be enclosed (" + error + "); cloned as separate parts");
        return std::nullopt;
      }
      if (envelope->euler_characteristic == 2 * envelope->components) break;
    }
    if (envelope->euler_characteristic == 2 && envelope->components == 1) break;
  }
  if (envelope->euler_characteristic != 2 * envelope->components) {
    host.Warn(file, "mesh", "the envelope of its pieces has handles at every cell size tried; cloned as separate parts");
    return std::nullopt;
  }
  if (envelope->components != 1) {
    host.Warn(file, "mesh", "its " + std::to_string(envelope->components) +
                                " large pieces do not enclose one body (they lie more than a cell of " +
                                std::to_string(options.cell_size) + " apart); cloned as separate parts");
    return std::nullopt;
  }
  host.Info(file, "mesh", std::to_string(surface.part_count) + " pieces cloned on one envelope of " +
                              std::to_string(envelope->V.rows()) + " vertices (cells of " +
                              std::to_string(envelope->cell_size) + "); every piece's vertices take their weights from it");
  return envelope;
}

}  // namespace

StatusOr<int> ChooseSkin(const Scene& scene) {
  for (const Node& node : scene.nodes) {
    if (node.mesh < 0 || node.skin < 0) continue;
    for (const Primitive& primitive : scene.meshes[node.mesh].primitives) {
      if (primitive.skinned()) return node.skin;
    }
  }
  return InvalidInput(scene.source.path, "reference", "has no skinned mesh to take the rig from");
}

namespace {

// The reference in the target's pose, and its landmarks carried along.
struct PosedReference {
  Scene scene;
  LandmarkSet landmarks;
  SkeletonBind skeleton;  // the reference's, unposed
  JointRotations pose;
  PoseOrigin origin = PoseOrigin::kGiven;
  bool refine = false;  // StraightensPose: straightened along the cloned bones, and cloned again if it turns
};

// The pose turned, joint by joint from the root, so that each posed bone (to
// its children) points as the cloned skeleton's does: the joints found inside
// the target by the correspondence, which a reshaped body (a thicker trunk, a
// shorter leg) does not mislead as it misleads the landmark fit. cloned:
// J by 3, target space.
JointRotations PoseAlongClonedBones(const SkeletonBind& skeleton, JointRotations pose, const Eigen::MatrixXd& cloned,
                                    double min_bone = 0.0) {
  const size_t joints = skeleton.bind.size();
  // Posed reference joints -> target: the best similarity of all joints.
  Eigen::MatrixXd posed_joints(static_cast<Eigen::Index>(joints), 3);
  const std::vector<Eigen::Matrix4d> start = PosedBind(skeleton, pose);
  for (size_t j = 0; j < joints; ++j) posed_joints.row(static_cast<Eigen::Index>(j)) = start[j].block<3, 1>(0, 3).transpose();
  const Eigen::Matrix3d to_reference = Orthonormalize(BestSimilarity(posed_joints, cloned).topLeftCorner<3, 3>()).transpose();
  std::vector<std::vector<int>> children(joints);
  for (size_t j = 0; j < joints; ++j) {
    if (skeleton.parent[j] >= 0) children[static_cast<size_t>(skeleton.parent[j])].push_back(static_cast<int>(j));
  }
  for (int j : skeleton.order) {
    const size_t joint = static_cast<size_t>(j);
    if (skeleton.parent[joint] < 0 || children[joint].empty()) continue;
    const std::vector<Eigen::Matrix4d> bind = PosedBind(skeleton, pose);
    // Child offsets: posed now (a) and as cloned (b), in the reference's frame.
    Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
    Eigen::Vector3d single_a = Eigen::Vector3d::Zero(), single_b = Eigen::Vector3d::Zero();
    int used_children = 0;  // bones at least min_bone long
    for (int child : children[joint]) {
      const Eigen::Vector3d a = bind[static_cast<size_t>(child)].block<3, 1>(0, 3) - bind[joint].block<3, 1>(0, 3);
      if (a.norm() < std::max(1e-9, min_bone)) continue;
      ++used_children;
      const Eigen::Vector3d b = to_reference * (cloned.row(child) - cloned.row(j)).transpose();
      if (b.norm() < 1e-9) continue;
      H += a.norm() * b.normalized() * a.normalized().transpose();
      single_a = a, single_b = b;
    }
    if (used_children == 0) continue;
    // One bone: the least turn onto it; several: the rotation that best maps
    // them (orthogonal Procrustes, the polar factor of H).
    Eigen::Matrix3d turn = Eigen::Matrix3d::Identity();
    if (used_children == 1) {
      if (single_a.norm() > 0) turn = Eigen::Quaterniond::FromTwoVectors(single_a, single_b).toRotationMatrix();
    } else {
      turn = Orthonormalize(H);
    }
    pose[joint] = TurnedInBindSpace(pose[joint], bind[joint], turn);
  }
  return pose;
}

// The length from which a bone counts as long for the pose (the reference's units).
double LongBone(const SkeletonBind& skeleton, const CloneOptions& options) {
  Eigen::Vector3d low = Eigen::Vector3d::Constant(std::numeric_limits<double>::max()), high = -low;
  for (const Eigen::Matrix4d& bind : skeleton.bind) {
    low = low.cwiseMin(bind.block<3, 1>(0, 3)), high = high.cwiseMax(bind.block<3, 1>(0, 3));
  }
  return options.min_pose_bone * (high - low).norm();
}

// How a pose was found, for the report; refined: then straightened along
// the cloned bones.
std::string PoseSource(PoseOrigin origin, bool refined) {
  switch (origin) {
    case PoseOrigin::kLandmarks:
      return refined ? "fitted to the landmarks, then along the cloned bones" : "fitted to the landmarks";
    case PoseOrigin::kBones:
      return "along the cloned bones";
    case PoseOrigin::kGiven:
      break;
  }
  return "given";
}

// The reference's landmarks as the pose fit takes them: their positions and
// influences (those of their closest reference points), and the landmarks
// both characters have, on each side.
struct PoseLandmarks {
  Eigen::MatrixXd reference_points;  // every reference landmark, bind space
  std::vector<Influences> influences;
  Eigen::MatrixXd from, to;          // the shared ones: reference, target
  std::vector<Influences> carried;
};

PoseLandmarks PairPoseLandmarks(const CharacterSurface& reference_surface,
                                const std::vector<Influences>& vertex_influences, const LandmarkSet& reference_landmarks,
                                const LandmarkSet& target_landmarks) {
  PoseLandmarks result;
  std::vector<int> shared;  // reference landmarks the target has too
  for (size_t i = 0; i < reference_landmarks.landmarks.size(); ++i) {
    if (target_landmarks.IndexOf(reference_landmarks.landmarks[i].name) >= 0) shared.push_back(static_cast<int>(i));
  }
  result.reference_points.resize(static_cast<Eigen::Index>(reference_landmarks.landmarks.size()), 3);
  for (size_t i = 0; i < reference_landmarks.landmarks.size(); ++i) {
    result.reference_points.row(static_cast<Eigen::Index>(i)) = reference_landmarks.landmarks[i].position.transpose();
  }
  std::vector<int> nearest_vertex;
  result.influences = InfluencesAtClosestPoints(result.reference_points, reference_surface.V, reference_surface.F,
                                                vertex_influences, &nearest_vertex);
  result.from.resize(static_cast<Eigen::Index>(shared.size()), 3);
  result.to.resize(result.from.rows(), 3);
  for (size_t k = 0; k < shared.size(); ++k) {
    const size_t i = static_cast<size_t>(shared[k]);
    result.from.row(static_cast<Eigen::Index>(k)) = result.reference_points.row(static_cast<Eigen::Index>(i));
    result.to.row(static_cast<Eigen::Index>(k)) =
        target_landmarks.landmarks[static_cast<size_t>(target_landmarks.IndexOf(reference_landmarks.landmarks[i].name))]
            .position.transpose();
    result.carried.push_back(result.influences[i]);
  }
  return result;
}

// Whether a pass clones from the reference as it is, with no pose to choose:
// none given (a clip's, a fixed one, the bones') and none to fit.
bool ClonesFromRest(const CloneOptions& options) {
  return options.fixed_pose.empty() && options.reference_pose_clip < 0 && !options.estimate_pose && options.bones_pose.empty();
}

// Whether a pass straightens a pose it clones from along the bones it clones:
// one found here (not given), with clones to spare.
bool StraightensPose(PoseOrigin origin, const CloneOptions& options) {
  return origin != PoseOrigin::kGiven && options.pose_pass < options.max_pose_passes && options.refine_pose_by_joints;
}

// The pose to clone from: the user's (a clip at a time), or the one fitted to
// the landmarks when it matters (CloneOptions::estimate_pose); nullopt keeps
// the reference as it is. The report gets what was fitted and chosen.
StatusOr<std::optional<PosedReference>> ChoosePose(const Scene& reference, int skin,
                                                   const CharacterSurface& reference_surface,
                                                   const LandmarkSet& reference_landmarks,
                                                   const LandmarkSet& target_landmarks,
                                                   const CharacterSurface& target_surface, const CloneOptions& options,
                                                   plugin::Host& host, Json* report) {
  if (ClonesFromRest(options)) {
    if (report != nullptr) (*report)["reference_pose"] = {{"source", "rest"}, {"fit", Json::object()}};
    return std::optional<PosedReference>();
  }
  const SkeletonBind skeleton = SkeletonBind::Of(reference, skin);
  const std::vector<Influences> vertex_influences = ReferenceInfluences(reference, reference_surface);
  const PoseLandmarks paired =
      PairPoseLandmarks(reference_surface, vertex_influences, reference_landmarks, target_landmarks);
  const Eigen::MatrixXd& reference_points = paired.reference_points;
  const std::vector<Influences>& influences = paired.influences;
  JointRotations pose;
  std::string source;
  Json fitted = Json::object();
  PoseOrigin origin = PoseOrigin::kGiven;
  if (!options.fixed_pose.empty()) {
    pose = options.fixed_pose;
    origin = options.fixed_pose_origin;
    source = PoseSource(origin, true);
  } else if (options.reference_pose_clip >= 0) {
    if (options.reference_pose_clip >= static_cast<int>(reference.animations.size())) {
      return InvalidInput(reference.source.path, "animations",
                          "no clip " + std::to_string(options.reference_pose_clip) + " to take the reference pose from");
    }
    const Animation& clip = reference.animations[static_cast<size_t>(options.reference_pose_clip)];
    pose = PoseOfClip(reference, skin, skeleton, clip, options.reference_pose_seconds);
    source = "clip '" + clip.name + "' at " + std::to_string(options.reference_pose_seconds) + " s";
  } else if (options.estimate_pose && paired.from.rows() >= std::max(4, options.min_pose_landmarks)) {
    const Eigen::MatrixXd& from = paired.from;
    const Eigen::MatrixXd& to = paired.to;
    const std::vector<Influences>& carried = paired.carried;
    // First to the landmarks alone (a few milliseconds): the surface term
    // only pulls the fit away from them, so a pose that cannot fit the
    // landmarks well enough alone cannot with it, and the surface fit (about
    // half a second on a 90k-vertex target) is not run for a pose it would
    // not use.
    PoseFit fit = FitPoseToLandmarks(skeleton, from, carried, to, options.pose_fit, nullptr);
    const bool can_fit = fit.posed_residual * options.min_pose_gain <= fit.rest_residual;
    if (can_fit) {
      // The surface term: each reference segment's own vertices against the target's surface.
      const SurfaceClosestPoints target_closest(target_surface.V, target_surface.F, target_surface.fill_face_begin);
      PoseSurfaces surfaces;
      surfaces.reference_V = &reference_surface.V;
      surfaces.reference_influences = &vertex_influences;
      surfaces.target = &target_closest;
      fit = FitPoseToLandmarks(skeleton, from, carried, to, options.pose_fit, &surfaces);
    }
    const std::vector<double> degrees = PoseDegrees(fit.pose);
    const double largest = degrees.empty() ? 0.0 : *std::max_element(degrees.begin(), degrees.end());
    const bool used = can_fit && largest >= options.min_pose_degrees &&
                      fit.posed_residual * options.min_pose_gain <= fit.rest_residual;
    fitted = {{"largest_turn_degrees", largest},
              {"landmark_misfit_at_rest", fit.rest_residual},
              {"landmark_misfit_posed", fit.posed_residual},
              {"sweeps", fit.sweeps},
              {"surface_term", can_fit},
              {"used", used}};
    if (used) {
      pose = fit.pose;
      origin = PoseOrigin::kLandmarks;
      source = PoseSource(origin, false);
    }
  }
  if (pose.empty() && !options.bones_pose.empty()) {
    pose = options.bones_pose;
    origin = PoseOrigin::kBones;
    source = PoseSource(origin, false);
  }
  if (pose.empty()) {
    if (report != nullptr) (*report)["reference_pose"] = {{"source", "rest"}, {"fit", fitted}};
    return std::optional<PosedReference>();
  }
  PosedReference posed;
  posed.scene = PoseScene(reference, skin, skeleton, pose);
  posed.landmarks = reference_landmarks;
  posed.skeleton = skeleton;
  posed.pose = pose;
  posed.origin = origin;
  posed.refine = StraightensPose(origin, options);
  const std::vector<Eigen::Matrix4d> skinning = SkinningMatrices(skeleton, pose);
  for (size_t i = 0; i < posed.landmarks.landmarks.size(); ++i) {
    posed.landmarks.landmarks[i].position = SkinPoint(skinning, influences[i], reference_points.row(static_cast<Eigen::Index>(i)).transpose());
  }
  const std::vector<double> degrees = PoseDegrees(pose);
  Json joints = Json::array();
  const Skin& reference_skin = reference.skins[static_cast<size_t>(skin)];
  for (size_t j = 0; j < degrees.size(); ++j) {
    const Eigen::Quaterniond q(pose[j]);
    joints.push_back({{"name", reference.nodes[static_cast<size_t>(reference_skin.joints[j])].name},
                      {"degrees", degrees[j]},
                      {"rotation", {q.x(), q.y(), q.z(), q.w()}}});
  }
  if (report != nullptr) (*report)["reference_pose"] = {
      {"source", source}, {"fit", fitted}, {"joints", joints}};
  host.Info(reference.source.path, "pose", "cloned from the reference posed like the target (" + source + ")");
  return std::optional<PosedReference>(std::move(posed));
}

// What every pass of one clone shares, prepared once: the reference's skin and
// its surface at rest, the target's surface as given and as cloned (on one
// closed envelope around a target built of large pieces).
struct CloneInputs {
  int skin = -1;
  CharacterSurface reference_surface;
  CharacterSurface input_surface;
  std::optional<Envelope> envelope;
  CharacterSurface target_surface;
  // The surface the pose is fitted against (the landmark fit's surface
  // term): the target's own, also when the clone runs on a simplified one.
  const CharacterSurface* pose_surface = nullptr;
  double seconds = 0;
};

StatusOr<CloneInputs> PrepareClone(const Scene& reference, const Scene& target, const CloneOptions& options,
                                   plugin::Host& host) {
  const auto start = Clock::now();
  CloneInputs inputs;
  RIGCOOK_ASSIGN_OR_RETURN(inputs.skin, ChooseSkin(reference));
  RIGCOOK_ASSIGN_OR_RETURN(inputs.reference_surface, ReferenceSurface(reference, inputs.skin, host));
  RIGCOOK_ASSIGN_OR_RETURN(inputs.input_surface, TargetSurface(target, host));
  // The target's own vertices take their weights from the envelope afterwards.
  if (options.envelope_pieces && HasLargePieces(inputs.input_surface)) {
    inputs.envelope = EnvelopeFor(inputs.input_surface, target.source.path, host);
  }
  if (inputs.envelope) {
    plugin::Host quiet(nullptr);
    RIGCOOK_ASSIGN_OR_RETURN(inputs.target_surface, TargetSurface(MeshScene("envelope", inputs.envelope->V, inputs.envelope->F), quiet));
  } else {
    inputs.target_surface = inputs.input_surface;
  }
  inputs.seconds = Since(start);
  return inputs;
}

// Whether the pose is searched for on the target simplified: it has more
// than options.pose_search_min_vertices, and more than twice the budget
// (options.pose_pass_vertices).
bool SearchesPoseSimplified(const CloneInputs& inputs, const CloneOptions& options) {
  const Eigen::Index vertices = inputs.target_surface.welded.V.rows();
  return options.pose_pass_vertices > 0 && vertices > options.pose_search_min_vertices &&
         vertices > 2 * static_cast<Eigen::Index>(options.pose_pass_vertices);
}

// The inputs of the clones that only look for the pose: the target (or its
// envelope) simplified to about options.pose_pass_vertices, when
// SearchesPoseSimplified; nullopt otherwise, or when the simplified surface
// does not make a target.
std::optional<CloneInputs> PoseSearchInputs(const CloneInputs& inputs, const CloneOptions& options) {
  const WeldedSurface& welded = inputs.target_surface.welded;
  if (!SearchesPoseSimplified(inputs, options)) return std::nullopt;
  const SimplifiedSurface simplified = SimplifySurface(welded.V, welded.F, options.pose_pass_vertices);
  plugin::Host quiet(nullptr);
  StatusOr<CharacterSurface> surface = TargetSurface(MeshScene("simplified", simplified.V, simplified.F), quiet);
  if (!surface.ok()) return std::nullopt;
  CloneInputs coarse;
  coarse.skin = inputs.skin;
  coarse.reference_surface = inputs.reference_surface;
  coarse.target_surface = std::move(*surface);  // input_surface stays empty: a search pass stops at the joints
  coarse.pose_surface = &inputs.target_surface;
  coarse.seconds = inputs.seconds;
  return coarse;
}

// Whether the landmarks alone show the target in another pose, before any
// clone: fitted by themselves (milliseconds), they fit kPosedLandmarkGain
// times better posed than at rest, and some long bone turns by
// min_bone_pose_degrees or more. (A reshape the fit takes for a pose says
// yes too: a heavier body's first clone shows its bones turned as well.)
bool LandmarksShowAnotherPose(const Scene& reference, const CloneInputs& inputs, const LandmarkSet& reference_landmarks,
                              const LandmarkSet& target_landmarks, const CloneOptions& options) {
  const SkeletonBind skeleton = SkeletonBind::Of(reference, inputs.skin);
  const std::vector<Influences> vertex_influences = ReferenceInfluences(reference, inputs.reference_surface);
  const PoseLandmarks paired =
      PairPoseLandmarks(inputs.reference_surface, vertex_influences, reference_landmarks, target_landmarks);
  if (paired.from.rows() < std::max(4, options.min_pose_landmarks)) return false;
  const PoseFit fit = FitPoseToLandmarks(skeleton, paired.from, paired.carried, paired.to, options.pose_fit, nullptr);
  if (fit.posed_residual * kPosedLandmarkGain > fit.rest_residual) return false;
  const double long_bone = LongBone(skeleton, options);
  const std::vector<double> degrees = PoseDegrees(fit.pose);
  for (size_t k = 0; k < skeleton.bind.size(); ++k) {
    const int j = skeleton.parent[k];
    if (j < 0 || skeleton.parent[static_cast<size_t>(j)] < 0) continue;
    const double bone = (skeleton.bind[k].block<3, 1>(0, 3) - skeleton.bind[static_cast<size_t>(j)].block<3, 1>(0, 3)).norm();
    if (bone >= long_bone && degrees[static_cast<size_t>(j)] >= options.min_bone_pose_degrees) return true;
  }
  return false;
}

// One pass's outcome: the rigged scene, or the options to clone again with
// (the target found in another pose), with the report's reference_pose
// fields of this pass to keep through the next ones.
struct PassOutcome {
  std::optional<Scene> scene;
  std::optional<CloneOptions> again;
  bool settled = false;  // a pose search's pass that would have been the last (again: its pose)
  Json keep = Json::object();
};

StatusOr<PassOutcome> ClonePass(const CloneInputs& inputs, const Scene& given_reference, const Scene& target,
                                const LandmarkSet& given_reference_landmarks, const LandmarkSet& target_landmarks,
                                const CloneOptions& options, bool pose_search, plugin::Host& host, Json* report,
                                CloneDiagnostics* diagnostics) {
  Json timings = Json::object();
  auto start = Clock::now();
  const int skin = inputs.skin;
  const CharacterSurface& input_surface = inputs.input_surface;
  const std::optional<Envelope>& envelope = inputs.envelope;
  CharacterSurface target_surface = inputs.target_surface;
  // The reference posed like the target, when it is not already: the rest of
  // the clone runs on it (and its landmarks, skinned along).
  RIGCOOK_ASSIGN_OR_RETURN(std::optional<PosedReference> posed,
                           ChoosePose(given_reference, skin, inputs.reference_surface, given_reference_landmarks,
                                      target_landmarks, inputs.pose_surface ? *inputs.pose_surface : target_surface,
                                      options, host, report));
  CharacterSurface reference_surface;
  if (posed) {
    RIGCOOK_ASSIGN_OR_RETURN(reference_surface, ReferenceSurface(posed->scene, skin, host));
  } else {
    reference_surface = inputs.reference_surface;
  }
  timings["pose"] = inputs.seconds + Since(start);
  start = Clock::now();
  const Scene& reference = posed ? posed->scene : given_reference;
  const LandmarkSet& reference_landmarks = posed ? posed->landmarks : given_reference_landmarks;
  // The coarser character refined until it is about as fine as the other
  // (only that one, so the two cannot leapfrog), so that both discrete
  // conformal maps resolve the surface alike.
  int reference_refinements = 0, target_refinements = 0;
  // The reference before each refinement: the surface fit runs on the
  // coarsest of them that is fine enough (the vertices inserted since follow
  // their parents).
  std::vector<SurfaceLevel> reference_levels = {SurfaceLevel::Of(reference_surface)};
  if (options.refine_ratio > 0) {
    const bool reference_coarser = MeanEdgeLength(reference_surface) > MeanEdgeLength(target_surface);
    CharacterSurface& coarse = reference_coarser ? reference_surface : target_surface;
    const double fine_edge = MeanEdgeLength(reference_coarser ? target_surface : reference_surface);
    int& refinements = reference_coarser ? reference_refinements : target_refinements;
    while (refinements < kMaxRefinements && MeanEdgeLength(coarse) > options.refine_ratio * fine_edge &&
           MeanEdgeLength(coarse) > options.refine_floor * coarse.diagonal) {
      Refine(&coarse);
      ++refinements;
      if (reference_coarser) reference_levels.push_back(SurfaceLevel::Of(reference_surface));
    }
  }
  timings["prepare_surfaces"] = Since(start);

  start = Clock::now();
  RIGCOOK_ASSIGN_OR_RETURN(std::vector<std::vector<std::string>> loop_names,
                           MatchLandmarks(reference_landmarks, target_landmarks));
  Landmarks3 landmarks;
  for (const Landmark& landmark : reference_landmarks.landmarks) landmarks.names.push_back(landmark.name);
  RIGCOOK_ASSIGN_OR_RETURN(
      landmarks.reference_vertices,
      Snap(reference_landmarks, reference_surface, options.max_landmark_distance * reference_surface.diagonal, host));
  // The target's landmarks in the reference's order.
  LandmarkSet ordered_target = target_landmarks;
  ordered_target.landmarks.clear();
  for (const std::string& name : landmarks.names) {
    ordered_target.landmarks.push_back(target_landmarks.landmarks[target_landmarks.IndexOf(name)]);
  }
  RIGCOOK_ASSIGN_OR_RETURN(
      landmarks.target_vertices,
      Snap(ordered_target, target_surface, options.max_landmark_distance * target_surface.diagonal, host));
  if (options.exact_landmarks) {
    std::vector<Eigen::Vector3d> reference_points, target_points;
    for (const Landmark& landmark : reference_landmarks.landmarks) reference_points.push_back(landmark.position);
    for (const Landmark& landmark : ordered_target.landmarks) target_points.push_back(landmark.position);
    landmarks.reference_vertices = InsertLandmarks(reference_points, &reference_surface);
    landmarks.target_vertices = InsertLandmarks(target_points, &target_surface);
  }
  std::vector<std::vector<int>> loops;
  for (const auto& names : loop_names) {
    std::vector<int> loop;
    for (const std::string& name : names) loop.push_back(reference_landmarks.IndexOf(name));
    loops.push_back(std::move(loop));
  }
  timings["landmarks"] = Since(start);

  // The reference as the correspondence sees it, in the target's space: moved
  // by the similarity that best fits the landmarks (which changes no conformal
  // map), or warped onto the target's landmarks when that brings it closer to
  // the target's surface. Same connectivity, so points carry over as they are.
  const Eigen::MatrixXd reference_points = RowsAt(reference_surface.V, landmarks.reference_vertices);
  const Eigen::MatrixXd target_points = RowsAt(target_surface.V, landmarks.target_vertices);
  const Eigen::Matrix4d similarity = BestSimilarity(reference_points, target_points);
  CharacterSurface shaped_reference = reference_surface;
  shaped_reference.V = Transformed(reference_surface.V, similarity);
  const double on_target_limit = kOnSurfaceFraction * target_surface.diagonal;
  // One closest-point query of the target for all that measures against it:
  // the distances here, the surface fit, the correspondence's refinement.
  const SurfaceClosestPoints target_closest(target_surface.V, target_surface.F);
  double distance = MeanDistanceToVertices(target_closest, shaped_reference.V);
  bool warped = false;
  if (options.warp_reference_metric) {
    Eigen::MatrixXd warped_V = shaped_reference.V;
    double warped_distance = distance;
    if (const std::optional<LandmarkWarp> warp =
            LandmarkWarp::Fit(reference_points, target_points, options.warp_stiffness * target_surface.diagonal)) {
      Eigen::MatrixXd landmark_warped = warp->Apply(reference_surface.V);
      const double landmark_distance = MeanDistanceToVertices(target_closest, landmark_warped);
      if (report != nullptr) {
        (*report)["reference_warp"] = {{"mean_distance_to_target", landmark_distance},
                                       {"similarity_mean_distance_to_target", distance}};
      }
      if (landmark_distance < warped_distance) warped_V = std::move(landmark_warped), warped_distance = landmark_distance;
    }
    // The rest of the way onto the target's surface, the landmarks held.
    if (options.fit_reference_surface) {
      const auto fit_start = Clock::now();
      // The coarsest level fine enough, if coarser than the surface itself.
      const SurfaceLevel* fit_level = nullptr;
      for (size_t level = 0; level + 1 < reference_levels.size() && fit_level == nullptr; ++level) {
        if (reference_levels[level].mean_edge <= options.base_fit_max_edge * reference_surface.diagonal) fit_level = &reference_levels[level];
      }
      const SurfaceFitResult fit =
          fit_level != nullptr
              ? FitRefinedSurface(target_closest, fit_level->F, fit_level->vertices,
                                  {reference_surface.inserted.begin() + static_cast<std::ptrdiff_t>(fit_level->inserted),
                                   reference_surface.inserted.end()},
                                  landmarks.reference_vertices, target_points, options.surface_fit, &warped_V)
              : FitSurface(target_closest, reference_surface.F, landmarks.reference_vertices, target_points,
                           options.surface_fit, &warped_V);
      const double fitted_distance = MeanDistanceToVertices(target_closest, warped_V);
      timings["fit_reference"] = Since(fit_start);
      if (report != nullptr) {
        (*report)["reference_fit"] = {{"mean_distance_to_target", fitted_distance},
                                      {"vertices", fit_level != nullptr ? fit_level->vertices : reference_surface.V.rows()},
                                      {"mean_distance_to_surface_before", fit.mean_distance_before},
                                      {"mean_distance_to_surface_after", fit.mean_distance_after},
                                      {"trusted_vertices", fit.trusted_vertices}};
      }
      warped_distance = fitted_distance;
    }
    // Only a reference brought onto the target's surface lends the target
    // its metric; otherwise it is parameterized unwarped.
    if (warped_distance < distance) {
      distance = warped_distance;
      if (warped_distance <= on_target_limit) {
        shaped_reference.V = std::move(warped_V);
        warped = true;
      }
    }
    if (!warped) {
      host.Info(reference_landmarks.file, "landmarks",
                "cannot warp the reference onto the target (mean distance " + std::to_string(distance) +
                    "); it is parameterized and cut unwarped");
    }
  }
  const Eigen::Vector3d low = shaped_reference.V.colwise().minCoeff(), high = shaped_reference.V.colwise().maxCoeff();
  shaped_reference.diagonal = (high - low).norm();
  CorrespondenceOptions correspondence_options = options.correspondence;
  // and only a reference on the target's surface can follow the target's cut.
  correspondence_options.reference_in_target_space = distance <= on_target_limit;
  RIGCOOK_ASSIGN_OR_RETURN(std::unique_ptr<SurfaceCorrespondence> correspondence,
                           SurfaceCorrespondence::Build(shaped_reference, target_surface, target_closest, landmarks, loops,
                                                        correspondence_options, host));
  for (const auto& [stage, seconds] : correspondence->stage_seconds()) timings[stage] = seconds;

  start = Clock::now();
  const ReferenceRig rig = DescribeRig(reference, skin);
  const RayCaster reference_caster(reference_surface.V, reference_surface.F);
  const RayCaster target_caster(target_surface.V, target_surface.F);
  const std::vector<JointRecord> records =
      RecordJoints(reference_surface, reference_caster, rig.positions, rig.bone_directions);
  LandmarkFit landmark_fit;
  landmark_fit.reference_points = &reference_points;
  landmark_fit.target_points = &target_points;
  // The target's landmarks where the user put them: on a target in pieces
  // they lie on the pieces, not on the envelope their snapped points are on.
  Eigen::MatrixXd given_target_points;
  if (envelope) {
    given_target_points.resize(static_cast<Eigen::Index>(ordered_target.landmarks.size()), 3);
    for (size_t i = 0; i < ordered_target.landmarks.size(); ++i) {
      given_target_points.row(static_cast<Eigen::Index>(i)) = ordered_target.landmarks[i].position.transpose();
    }
    landmark_fit.target_points = &given_target_points;
  }
  landmark_fit.count = options.landmark_fit_count;
  landmark_fit.chord_sigma = options.landmark_fit_sigma * target_surface.diagonal;
  const std::vector<TransferredJoint> joints = TransferJoints(
      records, *correspondence, target_surface, target_caster, options.landmark_fit_sigma > 0 ? &landmark_fit : nullptr);
  const Eigen::Matrix3d frame_rotation = Orthonormalize(similarity.topLeftCorner<3, 3>());
  Eigen::MatrixXd cloned(static_cast<Eigen::Index>(joints.size()), 3);
  for (size_t j = 0; j < joints.size(); ++j) cloned.row(static_cast<Eigen::Index>(j)) = joints[j].position.transpose();
  if (posed && posed->refine) {
    // The fitted pose, straightened along the bones the clone found; cloned
    // again from it when that turns some joint by more than a degree. A pose
    // from the bones alone turns long bones only (short ones, a hand or a
    // foot, stay as the reference holds them); one from the landmarks has
    // turned every joint already.
    const bool from_bones = posed->origin == PoseOrigin::kBones;
    const JointRotations refined =
        PoseAlongClonedBones(posed->skeleton, posed->pose, cloned, from_bones ? LongBone(posed->skeleton, options) : 0.0);
    double change = 0;
    for (size_t j = 0; j < refined.size(); ++j) {
      change = std::max(change, RotationDegrees(refined[j].transpose() * posed->pose[j]));
    }
    if (change > 1.0) {
      PassOutcome outcome;
      outcome.again = options;
      outcome.again->fixed_pose = refined;
      outcome.again->fixed_pose_origin = posed->origin;
      ++outcome.again->pose_pass;
      if (report != nullptr) outcome.keep["fit"] = (*report)["reference_pose"].value("fit", Json::object());
      return outcome;
    }
  }
  if (!posed && options.pose_from_cloned_bones) {
    // Cloned from the rest pose: the pose the cloned bones show, cloned
    // again from when some long bone turns by min_bone_pose_degrees or more,
    // from the pose fitted to the landmarks when that fits them well (as
    // estimate_pose), else from this one.
    const SkeletonBind skeleton = SkeletonBind::Of(given_reference, skin);
    const JointRotations rest(skeleton.bind.size(), Eigen::Matrix3d::Identity());
    const JointRotations along = PoseAlongClonedBones(skeleton, rest, cloned, LongBone(skeleton, options));
    const std::vector<double> degrees = PoseDegrees(along);
    const double largest = degrees.empty() ? 0.0 : *std::max_element(degrees.begin(), degrees.end());
    if (largest >= options.min_bone_pose_degrees) {
      PassOutcome outcome;
      outcome.again = options;
      outcome.again->estimate_pose = true;
      outcome.again->bones_pose = along;
      outcome.again->pose_pass = 1;
      outcome.keep["rest_clone_largest_turn_degrees"] = largest;
      return outcome;
    }
    if (report != nullptr) (*report)["reference_pose"]["rest_clone_largest_turn_degrees"] = largest;
  }
  if (pose_search) {
    // The pose this pass was cloned from is the one the last clone takes.
    PassOutcome outcome;
    outcome.settled = true;
    outcome.again = options;
    if (posed) {
      outcome.again->fixed_pose = posed->pose;
      outcome.again->fixed_pose_origin = posed->origin;
      if (report != nullptr) outcome.keep["fit"] = (*report)["reference_pose"].value("fit", Json::object());
    }
    return outcome;
  }
  timings["transfer_joints"] = Since(start);

  start = Clock::now();
  // Separate parts with landmarks of their own are mapped through the
  // reference warped onto the landmarks as given (not as snapped to the body);
  // so is a part with fewer landmarks that the warped reference lies on (its
  // vertices within kPartOnWarpFraction of the diagonal of it, on average):
  // an eye, a hand or a leg modelled apart where the warp already fits.
  SeparatePartMapping part_mapping;
  Eigen::MatrixXd part_warped_reference;
  const std::vector<int> landmarks_per_part = LandmarksPerSeparatePart(
      ordered_target, target_surface, options.max_landmark_distance * target_surface.diagonal);
  part_mapping.mapped_part.assign(landmarks_per_part.size(), 0);
  int mapped_parts = 0, fitted_parts = 0;
  for (size_t part = 0; part < landmarks_per_part.size(); ++part) {
    if (landmarks_per_part[part] >= kLandmarksForSeparatePart) part_mapping.mapped_part[part] = 1, ++mapped_parts;
  }
  if (target_surface.part_count > 1) {
    Eigen::MatrixXd from(static_cast<Eigen::Index>(landmarks.names.size()), 3), to(from.rows(), 3);
    for (size_t i = 0; i < landmarks.names.size(); ++i) {
      from.row(static_cast<Eigen::Index>(i)) = reference_landmarks.landmarks[i].position.transpose();
      to.row(static_cast<Eigen::Index>(i)) = ordered_target.landmarks[i].position.transpose();
    }
    if (const std::optional<LandmarkWarp> part_warp = LandmarkWarp::Fit(from, to, options.warp_stiffness * target_surface.diagonal)) {
      part_warped_reference = part_warp->Apply(reference_surface.V);
    } else {
      part_warped_reference = Transformed(reference_surface.V, BestSimilarity(from, to));
    }
    // The mean distance from each unmapped part's vertices to the warped reference.
    std::vector<double> distance_sum(landmarks_per_part.size(), 0.0);
    std::vector<int> vertex_count(landmarks_per_part.size(), 0);
    const SurfaceClosestPoints on_warp(part_warped_reference.topRows(reference_surface.welded.V.rows()),
                                       reference_surface.welded.F);
    for (Eigen::Index v = 0; v < target_surface.welded.V.rows(); ++v) {
      const int part = target_surface.part_of_vertex[static_cast<size_t>(v)];
      if (part < 0 || part == target_surface.main_part || static_cast<size_t>(part) >= landmarks_per_part.size() ||
          part_mapping.mapped_part[static_cast<size_t>(part)]) {
        continue;
      }
      const Eigen::Vector3d p = target_surface.welded.V.row(v).transpose();
      const SurfaceClosestPoint found = on_warp.Find(p);
      distance_sum[static_cast<size_t>(part)] += found.face >= 0 ? (found.point - p).norm() : target_surface.diagonal;
      ++vertex_count[static_cast<size_t>(part)];
    }
    for (size_t part = 0; part < landmarks_per_part.size(); ++part) {
      if (vertex_count[part] == 0 ||
          distance_sum[part] / vertex_count[part] > kPartOnWarpFraction * target_surface.diagonal) {
        continue;
      }
      part_mapping.mapped_part[part] = 1;
      ++fitted_parts;
    }
    if (mapped_parts + fitted_parts > 0) {
      part_mapping.warped_reference_V = &part_warped_reference;
      host.Info(target_landmarks.file, "mesh", std::to_string(mapped_parts) + " separate parts carry landmarks and " +
                                                   std::to_string(fitted_parts) +
                                                   " more lie on the reference warped onto the landmarks; their "
                                                   "weights come from that warped reference");
    }
  }
  WeightTransferReport weight_report;
  const std::vector<Influences> weights =
      TransferWeights(ReferenceInfluences(reference, reference_surface), reference_surface, *correspondence,
                      target_surface, &part_mapping, &weight_report);
  timings["transfer_weights"] = Since(start);

  start = Clock::now();
  RigPlacement placement;
  placement.skin = skin;
  placement.frame_rotation = frame_rotation;
  placement.bind_to_world = rig.bind_to_world;
  placement.joint_positions.resize(joints.size());
  placement.joint_rotations.resize(joints.size());
  for (size_t j = 0; j < joints.size(); ++j) {
    placement.joint_positions[j] = joints[j].position;
    placement.joint_rotations[j] = placement.frame_rotation * Orthonormalize(rig.bind[j].topLeftCorner<3, 3>());
  }
  // Hip heights above each character's floor, for the root's motion.
  size_t root = 0;
  while (root < rig.parent_joint.size() && rig.parent_joint[root] >= 0) ++root;
  const Eigen::Vector4d reference_root_world = rig.bind_to_world * rig.positions.row(static_cast<Eigen::Index>(root)).transpose().homogeneous();
  const double reference_hip = reference_root_world.y() - FloorHeight(reference_surface, rig.bind_to_world);
  const double target_hip = joints[root].position.y() - FloorHeight(target_surface, Eigen::Matrix4d::Identity());
  placement.root_motion_scale = reference_hip > 1e-9 && target_hip > 0 ? target_hip / reference_hip : 1.0;

  // Each welded vertex of the target as given: its weights, and (for the
  // diagnostics) the envelope vertex it takes them from.
  std::vector<Influences> input_weights = weights;
  std::vector<int> envelope_vertex_of_input;
  if (envelope) {
    input_weights = InfluencesAtClosestPoints(input_surface.welded.V, target_surface.welded.V, target_surface.welded.F,
                                              weights, &envelope_vertex_of_input);
  }
  // The target's meshes, skinned.
  std::vector<TargetMeshBinding> bindings;
  for (const PrimitiveSpan& span : input_surface.primitives) {
    TargetMeshBinding binding;
    binding.node = span.node;
    binding.mesh = span.mesh;
    binding.primitive = span.primitive;
    binding.positions = input_surface.input_V.middleRows(span.first_vertex, span.vertex_count);
    binding.influences.resize(static_cast<size_t>(span.vertex_count));
    for (int v = 0; v < span.vertex_count; ++v) {
      binding.influences[v] = input_weights[input_surface.welded.welded_of_input[span.first_vertex + v]];
    }
    bindings.push_back(std::move(binding));
  }
  RIGCOOK_ASSIGN_OR_RETURN(Scene output, AssembleRiggedScene(reference, target, placement, bindings, host));
  timings["retarget_and_assemble"] = Since(start);

  if (diagnostics != nullptr) {
    // Points of the reference surface in the reference's own bind space: a
    // posed reference's are taken back out of the pose (the inverse of their
    // blended skinning matrix).
    std::vector<Influences> surface_influences;
    std::vector<Eigen::Matrix4d> pose_skinning;
    if (posed) {
      surface_influences = ReferenceInfluences(reference, reference_surface);
      pose_skinning = SkinningMatrices(posed->skeleton, posed->pose);
    }
    auto in_bind_space = [&](const SurfacePoint& point) {
      const Eigen::Vector3d p = PositionOf(reference_surface, point);
      if (!posed) return p;
      Eigen::Matrix4d blend = Eigen::Matrix4d::Zero();
      for (int c = 0; c < 3; ++c) {
        blend += point.barycentric[c] *
                 BlendedSkinning(pose_skinning, surface_influences[static_cast<size_t>(reference_surface.F(point.face, c))]);
      }
      return Eigen::Vector3d((blend.inverse() * p.homogeneous()).head<3>());
    };
    const Eigen::Index count = input_surface.input_V.rows();
    diagnostics->target_vertex_on_reference.setConstant(count, 3, std::numeric_limits<double>::quiet_NaN());
    for (Eigen::Index v = 0; v < count; ++v) {
      const int welded = input_surface.welded.welded_of_input[v];
      const SurfacePoint& point = correspondence->TargetVertexOnReference(
          envelope ? envelope_vertex_of_input[static_cast<size_t>(welded)] : welded);
      if (point.face >= 0) diagnostics->target_vertex_on_reference.row(v) = in_bind_space(point).transpose();
    }
    // The closest point of the reference as fitted onto the target, for comparison.
    const SurfaceClosestPoints on_shaped(shaped_reference.V, shaped_reference.F);
    diagnostics->target_vertex_closest_on_shaped_reference.setConstant(count, 3, std::numeric_limits<double>::quiet_NaN());
    for (Eigen::Index v = 0; v < count; ++v) {
      const SurfaceClosestPoint found = on_shaped.Find(input_surface.input_V.row(v).transpose());
      if (found.face >= 0) {
        diagnostics->target_vertex_closest_on_shaped_reference.row(v) =
            in_bind_space(SurfacePoint{found.face, found.barycentric}).transpose();
      }
    }
  }
  if (report != nullptr) {
    Json patches = Json::array();
    int foldovers = 0;
    double residual = 0;
    for (const PatchPairReport& patch : correspondence->reports()) {
      patches.push_back(PatchReportJson(patch));
      foldovers += patch.remaining_foldovers;
      residual = std::max(residual, patch.max_landmark_residual);
    }
    Json outside = Json::array();
    Json joint_list = Json::array();
    const Skin& reference_skin = reference.skins[skin];
    for (size_t j = 0; j < joints.size(); ++j) {
      const std::string& name = reference.nodes[reference_skin.joints[j]].name;
      joint_list.push_back({{"name", name},
                            {"position", {joints[j].position.x(), joints[j].position.y(), joints[j].position.z()}},
                            {"chords", joints[j].chords_used},
                            {"inside_reference", records[j].inside},
                            {"inside_target", joints[j].inside_target}});
      if (!joints[j].inside_target && records[j].inside) outside.push_back(name);
    }
    if (!outside.empty()) {
      host.Warn(target.source.path, "skeleton", std::to_string(outside.size()) +
                                                    " cloned joints lie outside the target mesh");
    }
    Json landmark_list = Json::array();
    for (size_t i = 0; i < landmarks.names.size(); ++i) {
      const std::string& role = correspondence->landmark_roles()[i];
      landmark_list.push_back({{"name", landmarks.names[i]}, {"constrains", role.empty() ? "nothing: off the cut patches" : role}});
    }
    Json cut_loops = Json::array();
    for (const std::vector<int>& loop : correspondence->loops()) {
      Json names = Json::array();
      for (int landmark : loop) names.push_back(landmarks.names[static_cast<size_t>(landmark)]);
      cut_loops.push_back(names);
    }
    (*report)["landmarks"] = landmark_list;
    (*report)["refined_vertices"] = correspondence->refined_vertices();
    (*report)["cut_loops"] = cut_loops;
    (*report)["seconds"] = timings;
    (*report)["patches"] = patches;
    (*report)["foldovers"] = foldovers;
    (*report)["max_landmark_residual"] = residual;
    (*report)["joints"] = joint_list;
    (*report)["joints_outside_target"] = outside;
    (*report)["weights"] = {{"interpolated_vertices", weight_report.interpolated_vertices},
                            {"warped_part_vertices", weight_report.warped_part_vertices},
                            {"nearest_vertices", weight_report.nearest_vertices}};
    (*report)["root_motion_scale"] = placement.root_motion_scale;
    (*report)["target_parts"] = input_surface.part_count;
    (*report)["target_stitched_seams"] = input_surface.stitched_seams;
    (*report)["target_filled_holes"] = input_surface.filled_holes;
    if (envelope) {
      (*report)["target_envelope"] = {{"vertices", envelope->V.rows()},
                                      {"triangles", envelope->F.rows()},
                                      {"cell_size", envelope->cell_size},
                                      {"closing_radius", envelope->closing_radius}};
    }
    (*report)["refinements"] = {{"reference", reference_refinements}, {"target", target_refinements}};
  }
  PassOutcome done;
  done.scene = std::move(output);
  return done;
}

}  // namespace

StatusOr<Scene> CloneRig(const Scene& given_reference, const Scene& target,
                         const LandmarkSet& given_reference_landmarks, const LandmarkSet& target_landmarks,
                         const CloneOptions& options, plugin::Host& host, Json* report,
                         CloneDiagnostics* diagnostics) {
  RIGCOOK_ASSIGN_OR_RETURN(const CloneInputs inputs, PrepareClone(given_reference, target, options, host));
  CloneOptions pass = options;
  Json keep = Json::object();  // the first pass's word on each field wins
  // Once it shows another pose, that pose is searched for on the target
  // simplified, when the target is large; the last clone, from the pose
  // found, runs on the target as given. Should the simplified target fail a
  // pass, the search goes on with the target as given.
  // The first clone runs on the target as given, so that a target in the
  // reference's pose (the common case) is cloned once and nothing more;
  // unless its landmarks alone already show another pose (below).
  const auto keep_first = [&keep](const Json& fields) {
    for (const auto& [key, value] : fields.items()) {
      if (!keep.contains(key)) keep[key] = value;
    }
  };
  std::optional<CloneInputs> search;
  bool search_prepared = false;
  int search_clones = 0, full_clones = 0;
  // A large target whose landmarks alone show another pose is searched for
  // it on itself simplified from the start: its first clone on the target as
  // given would only show the same (CloneOptions::pose_search_from_landmarks).
  if (options.pose_search_from_landmarks && options.pose_from_cloned_bones && ClonesFromRest(options) &&
      SearchesPoseSimplified(inputs, options) &&
      LandmarksShowAnotherPose(given_reference, inputs, given_reference_landmarks, target_landmarks, options)) {
    search_prepared = true;
    search = PoseSearchInputs(inputs, options);
    if (search) keep["pose_search_from_landmarks"] = true;
  }
  for (;;) {
    // A pass's warnings and notes reach the host only when it is the last
    // (or fails): the earlier passes' would repeat, or speak of a pose the
    // clone left behind.
    plugin::ReportLog messages;
    if (search) {
      // A search clone from a pose it may no longer straighten (the last
      // pass) would only settle on that pose: the search settles on it
      // without cloning.
      bool settled = !pass.fixed_pose.empty() && !StraightensPose(pass.fixed_pose_origin, pass);
      if (!settled) {
        Json scratch = Json::object();
        StatusOr<PassOutcome> result = ClonePass(*search, given_reference, target, given_reference_landmarks,
                                                 target_landmarks, pass, true, messages.host(), &scratch, nullptr);
        if (result.ok() && result->again) {
          ++search_clones;
          keep_first(result->keep);
          pass = std::move(*result->again);
          if (!result->settled) continue;
          settled = true;
        }
      }
      if (settled) {
        // The target as given is cloned from the pose the search settled on,
        // as it is (the landmark fit of that pose measured against the
        // target's own surface).
        pass.pose_from_cloned_bones = false;
        pass.refine_pose_by_joints = false;
        keep["pose_search"] = {{"clones", search_clones}, {"target_vertices", search->target_surface.welded.V.rows()}};
      }
      search.reset();
      continue;
    }
    StatusOr<PassOutcome> result = ClonePass(inputs, given_reference, target, given_reference_landmarks,
                                             target_landmarks, pass, false, messages.host(), report, diagnostics);
    ++full_clones;
    if (!result.ok() || result->scene) messages.ForwardTo(host);
    RIGCOOK_RETURN_IF_ERROR(result.status());
    PassOutcome& outcome = *result;
    keep_first(outcome.keep);
    if (outcome.scene) {
      if (report != nullptr) {
        for (const auto& [key, value] : keep.items()) (*report)["reference_pose"][key] = value;
        // A posed clone: every clone run, the search's on the simplified target included.
        Json& reference_pose = (*report)["reference_pose"];
        if (reference_pose.value("source", "rest") != "rest") reference_pose["clones"] = search_clones + full_clones;
      }
      return std::move(*outcome.scene);
    }
    pass = std::move(*outcome.again);
    if (!search_prepared) {
      search_prepared = true;
      search = PoseSearchInputs(inputs, options);
    }
  }
}

}  // namespace rigcook::clone
