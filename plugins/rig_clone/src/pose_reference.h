// The reference in another pose: the paper clones from a source pose "similar
// to that of the target", picked by the user from an animation, and leaves
// finding it automatically as future work. Here it is found by fitting the
// reference skeleton's joint rotations to the target's landmarks:
//
//   the reference landmarks are skinned (linear blend skinning, the weights at
//   their closest surface points) under a pose; the pose minimizes the
//   distance between them and the target's landmarks after the similarity that
//   best maps one set onto the other (so the target's units, axes and place do
//   not matter), optionally the distance of each segment's own vertices to the
//   target's surface, plus priors towards the rest pose. All joints' turns
//   (and a log scale of each joint's subtree, so that a longer limb is not
//   taken for a bend) are solved together by Levenberg-Marquardt.
//
// The posed reference (PoseScene) is a rigged scene bound in that pose: its
// mesh skinned into it, its joints' rest rotations and inverse bind matrices
// the posed ones, its clips unchanged. Cloned from it, the target is bound in
// its own pose and every clip still plays the reference's motion.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "geometry/surface_closest_points.h"
#include "rigcook/scene.h"
#include "transfer_weights.h"

namespace rigcook::clone {

// A skin's joints at bind, in bind space.
struct SkeletonBind {
  std::vector<int> parent;            // skin index of the nearest joint ancestor, -1 for roots
  std::vector<Eigen::Matrix4d> bind;  // each joint's bind matrix (the inverse of its inverse bind matrix)
  std::vector<int> order;             // every joint once, parents before children

  static SkeletonBind Of(const Scene& scene, int skin);
};

// Per joint: a rotation in the joint's own frame, applied after its rest
// rotation (identity: the bind pose).
using JointRotations = std::vector<Eigen::Matrix3d>;

// The bind matrices of the skeleton in a pose.
std::vector<Eigen::Matrix4d> PosedBind(const SkeletonBind& skeleton, const JointRotations& pose);

// Per joint: posed bind matrix times the inverse of the bind matrix, which
// takes a bind-space point carried by that joint to its posed place.
std::vector<Eigen::Matrix4d> SkinningMatrices(const SkeletonBind& skeleton, const JointRotations& pose);

Eigen::Vector3d SkinPoint(const std::vector<Eigen::Matrix4d>& skinning, const Influences& influences,
                          const Eigen::Vector3d& p);

// The influences' blend of their joints' skinning matrices (weights
// normalized; the identity when no influence names a joint of `skinning`).
Eigen::Matrix4d BlendedSkinning(const std::vector<Eigen::Matrix4d>& skinning, const Influences& influences);

// A joint's rotation (an entry of a JointRotations) after a turn given in the
// skeleton's bind space, about the joint: posed_bind is the joint's bind
// matrix in the pose the rotation belongs to (PosedBind's entry).
Eigen::Matrix3d TurnedInBindSpace(const Eigen::Matrix3d& rotation, const Eigen::Matrix4d& posed_bind,
                                  const Eigen::Matrix3d& turn);

// A rotation's angle, in degrees.
double RotationDegrees(const Eigen::Matrix3d& rotation);

// Each joint's rotation from rest, in degrees.
std::vector<double> PoseDegrees(const JointRotations& pose);

struct PoseFitOptions {
  int max_sweeps = 100;
  // Sweeps stop when no joint turns by more than this (degrees).
  double settle_degrees = 0.01;
  // The prior towards rest: each joint's squared turn (radians) times this
  // times the body's squared extent. Where the landmarks do not fix a rotation
  // (a twist about a bone with one landmark beyond it) the joint stays at rest;
  // elsewhere it moves a fitted turn by about rest_prior * (extent / lever)^2
  // of itself (0.5% for an upper arm).
  double rest_prior = 1e-4;
  // Each joint's subtree may also scale about the joint (a limb longer or
  // shorter than the reference's), with this prior on its log scale: the
  // misfit a reshaped body leaves is not taken for a bend.
  double scale_prior = 1e-4;
  // The surface term: up to this many reference vertices (evenly picked), each
  // turning the joint that carries at least min_segment_weight of it, towards
  // its closest target point when nearer than max_surface_distance (a fraction
  // of the landmarks' extent). Its weight per joint, against one landmark's.
  int surface_samples = 4000;
  double min_segment_weight = 0.6;
  double max_surface_distance = 0.05;
  double surface_weight = 4;
};

struct PoseFit {
  JointRotations pose;
  int sweeps = 0;
  // Root-mean-square landmark distance after the best similarity, as a
  // fraction of the target landmarks' extent: in the rest pose, and posed.
  double rest_residual = 0, posed_residual = 0;
};

// The reference's surface for the fit's surface term: a limb whose landmarks
// leave its bend open (one landmark beyond an elbow, a wrist and a hand) is
// turned by its own vertices' closest points on the target.
struct PoseSurfaces {
  const Eigen::MatrixXd* reference_V = nullptr;                 // bind space
  const std::vector<Influences>* reference_influences = nullptr;  // per row of reference_V
  const SurfaceClosestPoints* target = nullptr;                 // the target's surface, its space
};

// reference_points: N by 3, bind space, each carried by `influences` (N);
// target_points: N by 3, the same landmarks on the target. surfaces (optional)
// adds the surface term.
PoseFit FitPoseToLandmarks(const SkeletonBind& skeleton, const Eigen::MatrixXd& reference_points,
                           const std::vector<Influences>& influences, const Eigen::MatrixXd& target_points,
                           const PoseFitOptions& options = {}, const PoseSurfaces* surfaces = nullptr);

// The pose of the skin's joints at time_s of a clip (rotations only; the
// clip's translations are not part of a rest pose).
JointRotations PoseOfClip(const Scene& scene, int skin, const SkeletonBind& skeleton, const Animation& clip,
                          float time_s);

// The reference bound in `pose`: every primitive skinned by `skin` has its
// positions (and normals) skinned into the pose, in bind space; the skin's
// joints get the posed rest rotations and inverse bind matrices. A clip that
// does not turn a posed joint gets a constant key holding its rest rotation
// (so it still plays the reference's motion); weights, materials and every
// other node are kept.
Scene PoseScene(const Scene& reference, int skin, const SkeletonBind& skeleton, const JointRotations& pose);

}  // namespace rigcook::clone
