// Landmarks without typing coordinates: rigcook's standard humanoid layout,
// placed automatically on a rigged character (from its skeleton and surface)
// and on a static humanoid mesh (from its shape alone).
//
// The layout (27 landmarks, the same names on every character): head_top,
// chin, neck_front, neck_back, chest, upper_back, navel, lower_back, crotch,
// and on each side (l_, r_) shoulder_top, elbow_back, wrist_front, hand_tip,
// hip_side, knee_cap, ankle_outer, heel, toe; with SPEC.md's silhouette loop
// (head_top, l_hand_tip, l_toe, crotch, r_toe, r_hand_tip). Each is where a
// person marks it by eye: where a ray from a joint leaves the body (the front
// of a knee, the top of a shoulder) or an extremal vertex (a hand's tip, a toe).
//
// The shape analysis (AnalyzeHumanoid) works on the surface alone, in any
// orientation, scale and common rest pose (T, A, arms down):
//   1. geodesic distances (Dijkstra on the welded edges; separate pieces
//      bridged at their closest vertices), whose five farthest-point samples
//      are the extremities: the head is the one nearest the others, the feet
//      the two farthest from the head, the hands the other two;
//   2. the crotch, highest point of the shortest path between the feet; up
//      from the crotch to the head, facing along the toes, left = up x facing
//      (axes within 8 degrees of a coordinate axis snap to it);
//   3. each arm's centreline from the level sets of the distance to its hand
//      (their area-weighted centroids), up to where the level sets spread onto
//      the trunk; legs and trunk by horizontal cross-sections.
// A mesh without that structure (no five limb tips, a body bent at the hips
// like a quadruped's, limbs of very different lengths) is refused with the
// reason: it needs landmarks.
//
// Joints on a static mesh come from proportions (HumanoidProportions): each
// joint's place relative to those centrelines and sections, measured on a
// rigged character (the clone's reference, or --like OTHER) or, without one,
// typical ones. The same rules applied to the reference's own surface and
// skeleton make the two characters' landmarks correspond.
#pragma once

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "clone_rig.h"
#include "landmarks.h"
#include "rigcook/plugin_sdk.h"
#include "rigcook/scene.h"

namespace rigcook::clone {

// The body's axes: unit vectors, up, its left, its front (right-handed:
// left = up x forward).
struct BodyFrame {
  Eigen::Vector3d up = Eigen::Vector3d::UnitY();
  Eigen::Vector3d left = Eigen::Vector3d::UnitX();
  Eigen::Vector3d forward = Eigen::Vector3d::UnitZ();
};

// Joint positions by anatomical role; [0] left, [1] right.
struct HumanoidJoints {
  Eigen::Vector3d hips, spine, chest, neck, head;
  Eigen::Vector3d shoulder[2], elbow[2], wrist[2];
  Eigen::Vector3d upper_leg[2], knee[2], ankle[2];
};

// The layout's names, in order.
const std::vector<std::string>& StandardLandmarkNames();

// The standard layout on the surface V (V by 3), F (F by 3, counter-clockwise
// seen from outside) from the joints and the frame. A ray's exit is the last
// crossing within layer_depth of its first (the outermost of a shirt over the
// skin). with_loop gives the silhouette loop. Fails naming the landmark whose
// ray misses the body.
StatusOr<LandmarkSet> PlaceStandardLandmarks(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                                             const HumanoidJoints& joints, const BodyFrame& frame,
                                             double layer_depth, bool with_loop, const std::string& file);

// What the shape analysis found (see the file comment). Heights are along
// frame.up; `height` is the body's extent along it.
struct HumanoidShape {
  Eigen::MatrixXd V;  // welded vertices
  Eigen::MatrixXi F;
  BodyFrame frame;
  double height = 0;
  Eigen::Vector3d head_tip, crotch;
  Eigen::Vector3d hand_tip[2], foot_tip[2];  // [0] left, [1] right
  double floor[2] = {0, 0};                   // each foot's lowest height
  double top = 0;                             // the head's highest height
  double neck = 0;                            // the height of the neck's narrowest section
  // Each arm's centreline: level-set centroids every `arm_step` of distance
  // from its hand tip, up to the shoulder (where the level sets spread).
  std::vector<Eigen::Vector3d> arm_line[2];
  std::vector<double> arm_radius[2];  // the level set's mean radius at each
  double arm_step = 0;
  double arm_length[2] = {0, 0};  // distance from the tip where the arm meets the trunk
  // Per vertex: 0 trunk and head, 1/2 left/right arm, 3/4 left/right leg, -1 in no piece reached.
  std::vector<int8_t> region;
  std::vector<double> area;  // per vertex, a third of its faces' areas
};

// The analysis of a humanoid surface; file names the asset in errors.
StatusOr<HumanoidShape> AnalyzeHumanoid(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, const std::string& file);

// Each joint role relative to the shape: trunk joints by height (0 at the
// crotch, 1 at the neck's narrowest, 2 at the top), legs by the fraction of the floor-to-crotch height,
// arms by the fraction of the arm's length from the hand tip; with the joint's
// offset from the section's centroid or the arm's centreline (forward,
// outward, up), in units of that section's extent along each axis (of the
// arm's radius), so that it follows the girth. Each side is measured on its own.
struct HumanoidProportions {
  struct Role {
    double fraction = 0;
    double forward = 0, outward = 0, up = 0;
  };
  Role hips, spine, chest, neck, head;
  Role shoulder[2], elbow[2], wrist[2];  // [0] left, [1] right
  Role upper_leg[2], knee[2], ankle[2];
};

HumanoidProportions MeasureProportions(const HumanoidShape& shape, const HumanoidJoints& joints);
// Proportions of a typical adult rig (measured on rigcook's procedural
// humanoid and on CesiumMan), for a mesh placed without a rigged character.
const HumanoidProportions& TypicalProportions();
HumanoidJoints EstimateJoints(const HumanoidShape& shape, const HumanoidProportions& proportions);

// A rigged character's joints by role, found from its skin's skeleton (its
// bind pose, each joint's nearest joint ancestor) and the shape: the chains
// from the root to the joints nearest the head, hand and foot tips; the chest
// where the arms' chains part, the hips where the legs' do; shoulder, elbow
// and wrist (hip, knee, ankle) the joints of the chain's two longest
// consecutive bones.
StatusOr<HumanoidJoints> SkeletonJoints(const HumanoidShape& shape, const Scene& scene, int skin);

// The layer depth PlaceLandmarks gives PlaceStandardLandmarks, as a fraction
// of the body's height: layers closer than this (3 cm on a 1.7 m body) are
// one surface to a ray's exit.
inline constexpr double kStandardLayerDepth = 0.0175;

// The whole placement. On a rigged scene (skin >= 0): its surface and
// skeleton; the proportions measured on it are returned. On a static scene
// (skin < 0): its surface, with the given proportions (nullptr for
// TypicalProportions()).
struct PlacedLandmarks {
  LandmarkSet landmarks;
  HumanoidProportions proportions;
  BodyFrame frame;
  double height = 0;
  Eigen::MatrixXd V;  // the welded surface the landmarks lie on
  Eigen::MatrixXi F;
};
StatusOr<PlacedLandmarks> PlaceLandmarks(const Scene& scene, int skin, const HumanoidProportions* proportions);

// The target's landmarks placed again, by the rigged character's rules, on
// the skeleton its clone was given (`cloned`, the clone's output): the joints a
// clone transfers lie nearer the truth than those the shape alone suggests (a
// bent elbow or knee moves the latter by several percent of the height).
// reference_layout, when not null, is a user's layout on the reference, whose
// standard placement is reference_standard: it is carried over to the new
// placement (TransferLandmarks). The result names `file`.
StatusOr<LandmarkSet> PlaceOnClone(const Scene& cloned, const LandmarkSet* reference_layout,
                                   const LandmarkSet& reference_standard, const std::string& file);

// What became of a twice-cloned target's landmarks placed again (CloneTwice).
struct PlacedAgain {
  bool placed_on_clone = false;
  std::string why;                                           // when not
  double moved_mean_distance = 0, moved_max_distance = 0;  // the target's units
};

// A target whose landmarks were placed automatically, cloned twice: its
// landmarks are placed again on the first clone's skeleton (PlaceOnClone),
// and the second clone is the one kept, its reports alone reaching the host.
// Should the new placement or the second clone fail, the first clone is kept,
// with a warning saying why. reference_from_file: reference_landmarks are a
// user's layout, carried over by reference_standard (the reference's standard
// placement); otherwise they are that placement. target_landmarks gets the
// landmarks of the clone kept; report and diagnostics (either may be null)
// those of the clone kept.
StatusOr<Scene> CloneTwice(const Scene& reference, const Scene& target, const LandmarkSet& reference_landmarks,
                           bool reference_from_file, const LandmarkSet& reference_standard, const CloneOptions& options,
                           plugin::Host& host, LandmarkSet* target_landmarks, nlohmann::json* report,
                           CloneDiagnostics* diagnostics, PlacedAgain* placed_again);

// Landmarks named like `like` (a user's own layout on another character whose
// standard layout is like_standard) on the character placed as `placed`: each
// of like's landmarks is carried by the thin-plate warp between the two
// standard layouts and put on the closest point of placed's surface. like's
// cuts are kept.
StatusOr<LandmarkSet> TransferLandmarks(const LandmarkSet& like, const LandmarkSet& like_standard,
                                        const PlacedLandmarks& placed, const std::string& file);

// The landmarks file's text (SPEC.md), positions at full precision.
std::string LandmarksJson(const LandmarkSet& landmarks);

}  // namespace rigcook::clone
