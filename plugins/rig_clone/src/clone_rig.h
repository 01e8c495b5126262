// Clones a reference character's rig onto a static target mesh: the whole
// pipeline of Luo, Huang, Chen and Liu, "Cloning Skeleton-driven Animation to
// Other Models", made robust for real assets.
//
//   landmarks -> cut loops -> conformal maps -> fold-over relaxation ->
//   feature alignment -> overlay (correspondence) -> joints -> weights -> clips
//
// The output scene keeps the target's own primitives, materials and UVs (its
// positions baked into its bind-pose scene space), and carries the reference's
// skeleton (names, hierarchy, rest orientations) placed inside the target, one
// skin with fresh inverse bind matrices, the transferred weights and every clip
// of the reference retargeted to the target's proportions.
#pragma once

#include <nlohmann/json.hpp>

#include "correspondence.h"
#include "geometry/fit_surface.h"
#include "landmarks.h"
#include "pose_reference.h"
#include "rigcook/plugin_sdk.h"
#include "rigcook/scene.h"

namespace rigcook::clone {

// How the pose a clone starts from was found.
enum class PoseOrigin { kGiven, kLandmarks, kBones };

struct CloneOptions {
  CorrespondenceOptions correspondence;
  double max_landmark_distance = 0.05;  // landmark snap limit, fraction of the bounding-box diagonal
  // The coarser surface is subdivided (midpoints, so its shape is kept) while
  // its mean edge is longer than refine_ratio times the other's and than
  // refine_floor of its bounding-box diagonal; refine_ratio 0 never refines.
  // Finer than the floor the two maps agree well within the quality targets:
  // on a 93.5k-vertex target, refining the 10k reference a second time (to
  // 160k) changed joint error from 0.085% to 0.088% of height and doubled the
  // time.
  double refine_ratio = 1.0;
  double refine_floor = 0.005;
  // Each landmark's closest surface point becomes a vertex (the face or edge
  // under it is split), so landmarks between vertices correspond exactly; off,
  // a landmark is its nearest vertex.
  bool exact_landmarks = true;
  // Parameterize the reference as warped onto the target's landmarks (a thin-
  // plate spline), so that its conformal maps see the target's proportions.
  bool warp_reference_metric = true;
  // Smoothing of that warp (a fraction of the target's bounding-box diagonal):
  // 0 interpolates the landmarks exactly; a little lets the warp bend less
  // between landmarks far apart (long arms).
  double warp_stiffness = 0.01;
  // Then fit the warped reference the rest of the way onto the target's
  // surface (fit_surface.h), the landmarks held.
  bool fit_reference_surface = true;
  SurfaceFitOptions surface_fit;
  // A refined reference is fitted at the coarsest of its resolutions whose
  // mean edge is at most this fraction of its bounding-box diagonal (the
  // vertices inserted since follow their parents): fine enough to carry the
  // shape, and on a 100k-vertex target the fit takes 0.17 s instead of 0.5 s.
  // CesiumMan's own 3.3k vertices (2%) are too coarse: it is fitted refined.
  double base_fit_max_edge = 0.01;
  // A target of two or more large pieces (each at least 5% of its faces) is
  // cloned on one closed envelope around them (envelope_surface.h).
  bool envelope_pieces = true;
  // Each joint found by the chords is fused with the joint carried by the
  // affine map that best fits its landmark_fit_count nearest landmark pairs,
  // weighted by their uncertainties: landmark_fit_sigma (a fraction of the
  // target's bounding-box diagonal) for the chords, the fit's own residual for
  // the affine estimate (TransferJoints). 0 keeps the chords alone.
  double landmark_fit_sigma = 0.0005;
  int landmark_fit_count = 8;
  // Clone from the reference posed like the target (pose_reference.h): its
  // joint rotations fitted to the landmarks (at least min_pose_landmarks of
  // them) and the surface, used when some joint turns by at least
  // min_pose_degrees and the fit cuts the landmarks' misfit by min_pose_gain
  // at least. A body reshaped in the reference's own pose also fits better
  // posed (its girth taken for bending): on the quality benchmark's cases the
  // misfit fell 1.5-11x for those, 16-78x for bodies in another pose. Off by
  // default on the first clone (its surface term makes every clone 1.5-4x
  // slower); pose_from_cloned_bones turns it on for the clones after one
  // whose bones show another pose.
  bool estimate_pose = false;
  int min_pose_landmarks = 12;
  double min_pose_degrees = 5;
  double min_pose_gain = 15;
  PoseFitOptions pose_fit;
  // A pose chosen by the user instead (SPEC.md's --reference-pose CLIP:SECONDS):
  // the reference at that time of that clip (an index into its animations).
  int reference_pose_clip = -1;
  float reference_pose_seconds = 0;
  // A fitted pose is then turned along the bones of the skeleton cloned from
  // it (which the target's shape does not mislead), and the target cloned
  // again from that pose when it moved some joint by more than a degree.
  bool refine_pose_by_joints = true;
  // Without a fitted pose: when a bone of the rest-pose clone at least
  // min_pose_bone of the reference joints' extent long turns by
  // min_bone_pose_degrees or more from the reference's, the target is in
  // another pose. It is then cloned again from the reference posed by the
  // landmark fit (when its gain passes) or else along those bones, and that
  // pose straightened along each clone's bones, up to max_pose_passes clones
  // after the first. A target in the reference's pose costs nothing more.
  bool pose_from_cloned_bones = true;
  double min_pose_bone = 0.08;
  double min_bone_pose_degrees = 8;
  // A pose to clone from as it is (the refinement's later passes), how it
  // was first found, and which pass it is: up to max_pose_passes clones in
  // all, each from the pose the one before found.
  JointRotations fixed_pose;
  PoseOrigin fixed_pose_origin = PoseOrigin::kGiven;
  JointRotations bones_pose;  // the pose the rest-pose clone's bones showed (pose_from_cloned_bones)
  int pose_pass = 0;
  int max_pose_passes = 3;
  // On a target of more than pose_search_min_vertices, the clones after the
  // first that only look for the pose run on the target simplified to about
  // pose_pass_vertices; the last runs on the target as given, from the pose
  // the search settled on (a landmark fit in the search is measured against
  // the target's own surface). A search clone costs much the same whatever
  // the target's size (the reference is refined to its edge length and
  // fitted to it), so it pays on large targets only: on a 90k-vertex posed
  // body the whole clone takes 0.82x the time, its joints within 1 mm; on a
  // 57k-vertex one it would take 1.09x. 0: every clone on the target as given.
  int pose_pass_vertices = 10000;
  int pose_search_min_vertices = 80000;
  // On such a target, when the landmarks fitted by themselves already show
  // another pose (they fit 2.5x better posed, a long bone turned
  // min_bone_pose_degrees or more), the search starts from the rest pose on
  // the simplified target, without the first clone on the target as given:
  // the 90k-vertex real-like body in a T-pose 4.23 -> 3.63 s, an 89k-vertex
  // CesiumMan remesh in its own pose unchanged (the landmarks show no pose).
  bool pose_search_from_landmarks = true;
};

// What a quality measurement needs beyond the report: where each target input
// vertex landed on the reference surface (its correspondence), in the
// reference's bind space; NaN for vertices off the main body.
struct CloneDiagnostics {
  Eigen::MatrixXd target_vertex_on_reference;  // target input vertices by 3
  // The same through the closest point of the reference as shaped for the
  // correspondence (warped and fitted onto the target), for comparison.
  Eigen::MatrixXd target_vertex_closest_on_shaped_reference;
};

// The skin the reference's skinned mesh uses; an error when it has none.
StatusOr<int> ChooseSkin(const Scene& scene);

// report gets the JSON report: per-stage timings, patches, fold-over counts,
// landmark residuals, joints found outside the target, warnings are added by
// the caller.
StatusOr<Scene> CloneRig(const Scene& reference, const Scene& target,
                         const LandmarkSet& reference_landmarks, const LandmarkSet& target_landmarks,
                         const CloneOptions& options, plugin::Host& host, nlohmann::json* report,
                         CloneDiagnostics* diagnostics = nullptr);

}  // namespace rigcook::clone
