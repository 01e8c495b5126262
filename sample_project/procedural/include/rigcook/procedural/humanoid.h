// rigcook/procedural/humanoid.h: a smooth, closed procedural humanoid and body
// variants of it with exact ground truth, the test bed of the rig-cloning
// quality benchmark and the sample crowd.
//
// The reference body is an implicit surface f(p) = 0 (f < 0 inside): the smooth
// union (quadratic polynomial smooth-min, blend radii 2 to 7 cm) of ellipsoids
// and round cones for pelvis, waist, chest, neck, head, shoulders, upper arms,
// forearms, mitten hands, thighs, shins and feet. It is 1.75 m tall, Y up, soles
// on y = 0, facing +Z, in a T-pose with the arms along +-X (the character's left
// on +X), mirror-symmetric in x, and a single closed genus-0 surface: limbs touch
// nothing but their neighbours, the legs stay at least 5 cm apart.
//
// A body variant is the image of the reference under a body warp phi (BodyWarp):
// a C1 bijection of R^3 with an exact inverse. Its surface is
// {q : f(phi^-1(q)) = 0}; its ground truth is exact because every property of
// the reference is a function of position alone:
//   joint positions      phi(J_ref)
//   skin weights         w(phi^-1(q)) per vertex q (HumanoidSkinWeights)
//   landmarks            phi(L_ref), on the variant surface
// Both are meshed with surface nets at a given cell size and grid offset, so a
// variant never shares the reference's topology; vertices are then projected
// onto the exact surface with Newton steps (|f| < 1e-9 m).
//
// Everything is deterministic: the same options give the same bytes. No random
// numbers are used.
//
// Usage (in memory, for the benchmark):
//   namespace hp = rigcook::procedural;
//   const hp::HumanoidCharacter reference = hp::MakeHumanoidReference({0.015, {0, 0, 0}});
//   const std::optional<hp::BodyWarp> warp = hp::MakeBodyWarp("tall_thin");
//   const hp::HumanoidCharacter target =
//       hp::MakeHumanoidVariant(*warp, {0.018, hp::kDefaultVariantGridOffset_m});
//   // target.mesh.V, target.mesh.F, target.joint_positions_m, target.vertex_weights...
// As files (what rigcook-make-humanoids writes):
//   hp::HumanoidFilesOptions options;  // every preset at the default resolutions
//   std::string error;
//   if (!hp::WriteHumanoidFiles(options, "out/humanoids", &error)) { /* report error */ }
#pragma once

#include <tiny_gltf.h>

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>
#include <vector>

namespace rigcook::procedural {

// ------------------------------------------------------------------- skeleton

// Joint indices, parents before children; HumanoidJointNames() in this order.
enum HumanoidJoint : int {
  kHips,
  kSpine,
  kChest,
  kNeck,
  kHead,
  kLeftClavicle,
  kLeftShoulder,
  kLeftElbow,
  kLeftWrist,
  kLeftHand,
  kRightClavicle,
  kRightShoulder,
  kRightElbow,
  kRightWrist,
  kRightHand,
  kLeftHip,
  kLeftKnee,
  kLeftAnkle,
  kLeftToe,
  kRightHip,
  kRightKnee,
  kRightAnkle,
  kRightToe,
  kHumanoidJointCount
};

// hips, spine, chest, neck, head, l_clavicle, l_shoulder, l_elbow, l_wrist,
// l_hand, r_clavicle, ... r_hand, l_hip, l_knee, l_ankle, l_toe, r_hip, ... r_toe.
const std::vector<std::string>& HumanoidJointNames();
// Parent joint of each joint, -1 for hips (the root). Size kHumanoidJointCount.
const std::vector<int>& HumanoidJointParents();
// World bind-pose positions of the reference's joints (J by 3, metres): inside
// the body, at the centres of the limb cross-sections. Rest rotations are the
// identity, so a joint's bind frame is a translation.
const Eigen::MatrixXd& HumanoidJointPositions();

// --------------------------------------------------------------- implicit body

struct FieldSample {
  double value_m = 0;  // about the signed distance near the surface; < 0 inside
  Eigen::Vector3d gradient =
      Eigen::Vector3d::Zero();  // d value / d position, |.| ~ 1 at the surface
};

// The reference body's implicit function and its analytic gradient; C1 near the
// surface. Primitives far from the point are skipped exactly (the result is the
// full smooth union's), so a call costs a few primitive evaluations.
FieldSample HumanoidField(const Eigen::Vector3d& position_m);
// Its value alone, the same number as HumanoidField(position_m).value_m.
double HumanoidFieldValue(const Eigen::Vector3d& position_m);
// A lower bound of the value over the box [box_min_m, box_max_m] (rigorous,
// from the primitives' boxes; far below the minimum near the body).
double HumanoidFieldLowerBound(const Eigen::Vector3d& box_min_m, const Eigen::Vector3d& box_max_m);

// An axis-aligned box containing the reference body with a margin of 2 cm.
void HumanoidBounds(Eigen::Vector3d& box_min_m, Eigen::Vector3d& box_max_m);

// ---------------------------------------------------------------- skin weights

struct JointWeight {
  int joint = 0;  // HumanoidJoint
  double weight = 0;
};
// At most 4 influences, heaviest first (ties by joint), each weight > 0, summing to 1.
using SkinWeights = std::vector<JointWeight>;

// The reference's skin weights as an analytic function of position alone, so
// that a warped variant's true weights are HumanoidSkinWeights(phi^-1(q)).
// Each joint owns segments along its bones (to its children; leaf joints to the
// end of their part; the hips also the pelvic floor). With d_j the distance from
// the point to joint j's segments and d the smallest of them, joint j's raw
// weight is exp(-((d_j - d) / 3 cm)^2): flat where two bones tie, so blends
// across a joint span about sqrt(2 * limb radius * 3 cm) on either side (5 cm at
// the elbow) and never reach the other leg. The 4 heaviest keep
// raw - max(fifth heaviest, 0.02), then are normalized: continuous everywhere,
// at most 4 influences.
SkinWeights HumanoidSkinWeights(const Eigen::Vector3d& position_m);

// -------------------------------------------------------------------- landmarks

struct Landmark {
  std::string name;
  Eigen::Vector3d position_m;
};

// Named points on the reference surface (|f| < 1e-10), each found from an
// interior anchor point: a ray from the anchor to the surface, and for the
// silhouette landmarks the farthest such hit over the anchor's line along Z, so
// that the surface normal there is perpendicular to Z (front-view silhouette).
// In order: the silhouette loop HumanoidCuts()[0] (head_top, l_neck_side,
// l_shoulder_top, l_hand_tip, l_armpit, l_hip_side, l_ankle_outer, l_toe,
// l_knee_inner, crotch, r_knee_inner, r_toe, r_ankle_outer, r_hip_side,
// r_armpit, r_hand_tip, r_shoulder_top, r_neck_side), then the front landmarks
// (nose, chest, navel, l_elbow_front, r_elbow_front, l_knee_front, r_knee_front)
// and the back ones (head_back, back_center, lower_back, l_calf, r_calf,
// l_heel, r_heel). l_toe/r_toe are the front tips of the feet.
const std::vector<Landmark>& HumanoidLandmarks();
// One closed loop through the silhouette, splitting the body into a front and a
// back disk; it contains SPEC.md's example loop in order.
const std::vector<std::vector<std::string>>& HumanoidCuts();

// ------------------------------------------------------------------ body warps

// A strictly increasing C1 map of the real line: cubic Hermite between knots,
// linear with the end slopes beyond them. Plain data; Validate() checks it.
struct MonotoneSpline {
  std::vector<double> knots;   // K >= 1, strictly increasing
  std::vector<double> values;  // K, strictly increasing
  std::vector<double> slopes;  // K, > 0, each piece monotone (slopes <= 3 * secant)

  double Value(double t) const;
  double Slope(double t) const;
  // The t with Value(t) = value, to 1e-13 (Newton with bisection fallback).
  double Inverse(double value) const;
  bool Validate(std::string* error) const;

  static MonotoneSpline Identity();
  // The map whose slope runs linearly between the given (t, slope) points and
  // stays constant beyond them, with Value(anchor_t) = anchor_value. Pieces are
  // quadratic, so it is monotone whenever the slopes are positive.
  static MonotoneSpline FromSlopeProfile(const std::vector<std::array<double, 2>>& profile,
                                         double anchor_t, double anchor_value);
  // An odd map (Value(-t) = -Value(t)) from a profile over t >= 0 whose first
  // point is at t = 0.
  static MonotoneSpline OddFromSlopeProfile(const std::vector<std::array<double, 2>>& profile);
};

// The map of one coordinate whose shape changes with another, the control c:
//   q = sum_i beta_i(c) * splines[i](p),
// beta a partition of unity switching from spline i to i + 1 with a C1
// smoothstep over [transition_starts[i], transition_ends[i]] (ordered, not
// overlapping). mirrored: the control is |c| (then transition_starts[0] > 0).
// For a fixed control it is a convex combination of increasing maps, so it is
// increasing and invertible.
inline constexpr size_t kMaxBands = 8;
struct BandedMap {
  std::vector<MonotoneSpline> splines = {MonotoneSpline::Identity()};  // B in [1, kMaxBands]
  std::vector<double> transition_starts;                               // B - 1
  std::vector<double> transition_ends;                                 // B - 1
  bool mirrored = false;

  double Value(double control, double t) const;
  double Slope(double control, double t) const;         // d q / d t
  double ControlSlope(double control, double t) const;  // d q / d control
  double Inverse(double control, double value) const;
  bool Validate(std::string* error) const;
};

// One triangular stage: the primary axis maps by itself, the two others by
// BandedMaps controlled by the primary coordinate (before the stage):
//   q[a] = primary(p[a]),  q[b] = secondary[0](p[a], p[b]),  q[c] = secondary[1](p[a], p[c])
// with (b, c) the other axes in increasing order. Its Jacobian is triangular with
// a positive diagonal, so the stage is a C1 bijection of R^3; the inverse solves
// the primary axis first, then the two others.
struct WarpStage {
  int primary_axis = 1;  // 0 x, 1 y, 2 z
  MonotoneSpline primary = MonotoneSpline::Identity();
  std::array<BandedMap, 2> secondary;
};

// A body warp phi: its stages applied in order. The presets (MakeBodyWarp) use
// an arm stage (primary x: arm length, arm thickness) followed by a trunk stage
// (primary y: heights; widths and depths varying with height).
struct BodyWarp {
  std::string name;
  std::vector<WarpStage> stages;

  Eigen::Vector3d Apply(const Eigen::Vector3d& p) const;
  // phi^-1, to about 1e-13 m.
  Eigen::Vector3d Inverse(const Eigen::Vector3d& q) const;
  // d phi / d p (rows: output coordinates).
  Eigen::Matrix3d Jacobian(const Eigen::Vector3d& p) const;
  bool Validate(std::string* error) const;
};

// "remesh" (identity), "tall_thin" (height +12%, girth -15%), "heavy" (girth
// +30% on torso and limbs, same height), "child" (height x0.65, head relatively
// bigger, limbs shorter), "long_arms" (arm length +20%), "short_legs" (legs -15%).
const std::vector<std::string>& BodyWarpNames();
// MakeBodyWarp also knows two reshapes that are not sample variants, for the
// quality benchmark: "heavier" (trunk and thigh girth x1.35, arm girth x1.2,
// legs x0.9 long) and "young" (limbs x0.75, trunk x0.85, head x1.3).
// The preset of that name, or nullopt.
std::optional<BodyWarp> MakeBodyWarp(const std::string& name);

// --------------------------------------------------------------------- meshing

// A closed triangle surface.
struct SurfaceMesh {
  Eigen::MatrixXd V;  // V by 3, metres
  Eigen::MatrixXi F;  // F by 3, vertex indices, counter-clockwise seen from outside
  Eigen::MatrixXd N;  // V by 3, unit outward normals of the exact surface
};

inline constexpr double kMinCellSize_m = 0.004;
inline constexpr double kMaxCellSize_m = 0.05;
inline constexpr double kDefaultReferenceCellSize_m = 0.015;
inline constexpr double kDefaultVariantCellSize_m = 0.018;

// The surface-nets lattice is grid_offset_m + cell_size_m * Z^3; two meshes at
// the same cell size but different offsets have different topology.
struct MeshingOptions {
  double cell_size_m = kDefaultReferenceCellSize_m;  // in [kMinCellSize_m, kMaxCellSize_m]
  Eigen::Vector3d grid_offset_m = Eigen::Vector3d::Zero();
};

inline const Eigen::Vector3d kDefaultVariantGridOffset_m = {0.0061, 0.0093, 0.0037};

// ------------------------------------------------------------------ characters

// One meshed body with its ground truth. Joints are in HumanoidJointNames() order.
struct HumanoidCharacter {
  std::string map_name;  // the body warp; "reference" for the reference
  MeshingOptions meshing;
  SurfaceMesh mesh;
  Eigen::MatrixXd reference_points_m;  // V by 3: phi^-1 of each vertex, on the reference surface
  Eigen::MatrixXd joint_positions_m;   // J by 3: phi(J_ref), world bind pose
  std::vector<SkinWeights> vertex_weights;  // V: HumanoidSkinWeights(phi^-1(vertex))
  std::vector<Landmark> landmarks;          // phi(L_ref), HumanoidLandmarks() order
  double height_m = 0;                      // the mesh's bounding-box height
};

// Surface nets of the reference body (one vertex per surface patch of a cell,
// so faces with four crossings stay manifold), projected onto the surface,
// quads split along their shorter diagonal. cell_size_m is clamped into
// [kMinCellSize_m, kMaxCellSize_m]. Vertices: ~1.4k at 4 cm, ~10k at 1.5 cm
// (about 0.1 s), ~63k at 0.6 cm, ~91k at 0.5 cm. Closed genus-0 manifolds
// from 4 cm down (tested at several offsets).
HumanoidCharacter MakeHumanoidReference(const MeshingOptions& meshing);
// The same for the warped body {q : f(phi^-1(q)) = 0}; precondition:
// warp.Validate(). About the reference's cost at the same cell size. Closed
// genus-0 manifolds from 3.5 cm down (at 4 cm the thinner presets' wrists can
// part).
HumanoidCharacter MakeHumanoidVariant(const BodyWarp& warp, const MeshingOptions& meshing);

// ----------------------------------------------------------------------- files

// The animated, skinned reference as a glTF model: one mesh primitive (POSITION
// with min/max, NORMAL, JOINTS_0 as UNSIGNED_BYTE, WEIGHTS_0 as FLOAT, one
// material), joint nodes with identity rest rotations (hips a scene root, the
// mesh node another), one skin, and two clips:
//   "walk"  1 s loop, LINEAR: hips translation bob and rotation; spine, thighs
//           (l_hip, r_hip), knees, ankles and shoulders rotations; the last key
//           equals the first.
//   "dance" 2 s: arms up and swaying (CUBICSPLINE rotations of the shoulders and
//           hips translation, tangents the exact derivatives), spine sway
//           (LINEAR), head nods (STEP).
// Rotation keys are unit quaternions.
tinygltf::Model MakeHumanoidModel(const HumanoidCharacter& reference);

// The landmarks file (SPEC.md) of a character, cuts included.
std::string HumanoidLandmarksJson(const HumanoidCharacter& character);
// OBJ text: v and vn lines in vertex order, then f v//vn faces.
std::string HumanoidObjText(const HumanoidCharacter& character);
// {"map", "height_m", "joint_names", "joint_parents", "joints": {name: [x,y,z]},
//  "vertex_weights": [[[joint_index, weight], ...] per vertex in OBJ v order],
//  "cell_size_m", "grid_offset_m"}.
std::string HumanoidTruthJson(const HumanoidCharacter& character);

struct HumanoidFilesOptions {
  MeshingOptions reference_meshing;
  std::vector<std::string> variants = BodyWarpNames();  // preset names
  MeshingOptions variant_meshing = {kDefaultVariantCellSize_m, kDefaultVariantGridOffset_m};
  bool write_reference = true;  // false: the variants only
};

// Writes into out_dir (created when missing): reference.gltf (embedded base64
// buffer, written with tinygltf) and reference.landmarks.json unless
// write_reference is false, and per variant
// NAME.obj, NAME.landmarks.json, NAME.truth.json. Each file is written beside
// its final path and renamed, so it is complete or absent. Returns false and
// sets *error (when not null) for an unknown variant name, a cell size out of
// range, or a file that cannot be written.
bool WriteHumanoidFiles(const HumanoidFilesOptions& options, const std::string& out_dir,
                        std::string* error);

}  // namespace rigcook::procedural
