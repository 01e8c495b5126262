// Landmarks placed on a body the way a person places them by eye, by
// anatomical rules on that body alone: where rays from its joints leave the
// surface (the front of a knee, the top of a shoulder) and extremal vertices
// (a hand's tip, a toe). Two bodies marked this way carry landmarks with the
// same names at anatomically corresponding places, but not at exact images of
// each other under the map between them, which is how users' landmarks differ
// from a benchmark's exact ones.
//
// The layout is the one a new user writes from SPEC.md's example (27
// landmarks): head_top, chin, neck_front, neck_back, chest, upper_back, navel,
// lower_back, crotch, and on each side (l_, r_) shoulder_top, elbow_back,
// wrist_front, hand_tip, hip_side, knee_cap, ankle_outer, heel, toe.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "humanoid_landmarks.h"
#include "landmarks.h"
#include "rigcook/scene.h"

namespace rigcook::bench {

// A body's joints by anatomical role, in the mesh's space (metres).
using AnatomicalJoints = clone::HumanoidJoints;

// A skeleton's joints by anatomical role: skin indices ([0] left, [1] right).
struct JointRoles {
  int hips = -1, spine = -1, chest = -1, neck = -1, head = -1;
  int shoulder[2] = {-1, -1}, elbow[2] = {-1, -1}, wrist[2] = {-1, -1};
  int upper_leg[2] = {-1, -1}, knee[2] = {-1, -1}, ankle[2] = {-1, -1};
};

// The joints of those roles at the given positions (skin order).
AnatomicalJoints JointsByRole(const JointRoles& roles, const std::vector<Eigen::Vector3d>& positions);

// CesiumMan's unnamed joints (identified by their bind positions and parents).
JointRoles CesiumRoles();

// A skeleton's joint names by role: the trunk's, then each limb joint's name
// after the side's prefix ([0] left, [1] right).
struct RoleNames {
  std::string hips, spine, chest, neck, head;
  std::string side_prefix[2];
  std::string shoulder, elbow, wrist, upper_leg, knee, ankle;
};
// The procedural humanoid's (hips, ..., l_shoulder, l_elbow, l_wrist, l_hip, l_knee, l_ankle).
const RoleNames& HumanoidRoleNames();
// arnaud's artist's (Pelvis, Spine1, Spine3, Neck, Head, LeftArm, LeftForeArm,
// LeftHand, LeftUpLeg, LeftLeg, LeftFoot and the right side's).
const RoleNames& ArnaudRoleNames();
// The joints by role, at(name) giving the position of the joint of each
// name (a limb's after its side's prefix).
AnatomicalJoints JointsNamed(const RoleNames& names, const std::function<Eigen::Vector3d(const std::string&)>& at);
// The roles of the scene's first skin by those names, ignoring case; nullopt
// (with the first name missing in *missing) when one is absent.
std::optional<JointRoles> RolesByName(const Scene& scene, const RoleNames& names, std::string* missing = nullptr);

// The body's axes in the mesh's space: unit vectors, up, its left, its front.
using AnatomicalFrame = clone::BodyFrame;

// The 27 landmarks on the closed surface V (V by 3), F (F by 3, counter-
// clockwise seen from outside), in the order above; cuts gets SPEC.md's
// example loop when with_loop is set and stays empty otherwise. nullopt (with
// the landmark in *error) when a ray misses the body.
std::optional<clone::LandmarkSet> PlaceAnatomicalLandmarks(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                                                           const AnatomicalJoints& joints, const AnatomicalFrame& frame,
                                                           bool with_loop, const std::string& file, std::string* error);

// How far placed landmarks lie from the truth's of the same names, % of the
// height: the median, the largest and whose it is (names in only one set are
// skipped).
struct LandmarkErrors {
  double median = 0, max = 0;
  std::string worst;
};
LandmarkErrors CompareLandmarks(const clone::LandmarkSet& placed, const clone::LandmarkSet& truth, double height);

}  // namespace rigcook::bench
