#include "anatomical_landmarks.h"

#include <algorithm>

#include "bench_scene.h"

namespace rigcook::bench {

AnatomicalJoints JointsByRole(const JointRoles& roles, const std::vector<Eigen::Vector3d>& positions) {
  AnatomicalJoints joints;
  auto at = [&](int j) { return positions.at(static_cast<size_t>(j)); };
  joints.hips = at(roles.hips);
  joints.spine = at(roles.spine);
  joints.chest = at(roles.chest);
  joints.neck = at(roles.neck);
  joints.head = at(roles.head);
  for (int side = 0; side < 2; ++side) {
    joints.shoulder[side] = at(roles.shoulder[side]);
    joints.elbow[side] = at(roles.elbow[side]);
    joints.wrist[side] = at(roles.wrist[side]);
    joints.upper_leg[side] = at(roles.upper_leg[side]);
    joints.knee[side] = at(roles.knee[side]);
    joints.ankle[side] = at(roles.ankle[side]);
  }
  return joints;
}

JointRoles CesiumRoles() {
  JointRoles roles;
  roles.hips = 0;
  roles.spine = 1;
  roles.chest = 2;
  roles.neck = 3;
  roles.head = 4;
  roles.shoulder[0] = 5, roles.shoulder[1] = 6;
  roles.elbow[0] = 7, roles.elbow[1] = 8;
  roles.wrist[0] = 9, roles.wrist[1] = 10;
  roles.upper_leg[0] = 11, roles.upper_leg[1] = 12;
  roles.knee[0] = 13, roles.knee[1] = 14;
  roles.ankle[0] = 15, roles.ankle[1] = 16;
  return roles;
}

const RoleNames& HumanoidRoleNames() {
  static const RoleNames names = {"hips", "spine", "chest", "neck", "head", {"l_", "r_"},
                                  "shoulder", "elbow", "wrist", "hip", "knee", "ankle"};
  return names;
}

const RoleNames& ArnaudRoleNames() {
  static const RoleNames names = {"Pelvis", "Spine1", "Spine3", "Neck", "Head", {"Left", "Right"},
                                  "Arm", "ForeArm", "Hand", "UpLeg", "Leg", "Foot"};
  return names;
}

AnatomicalJoints JointsNamed(const RoleNames& names, const std::function<Eigen::Vector3d(const std::string&)>& at) {
  AnatomicalJoints joints;
  joints.hips = at(names.hips), joints.spine = at(names.spine), joints.chest = at(names.chest);
  joints.neck = at(names.neck), joints.head = at(names.head);
  for (int side = 0; side < 2; ++side) {
    const std::string& prefix = names.side_prefix[side];
    joints.shoulder[side] = at(prefix + names.shoulder), joints.elbow[side] = at(prefix + names.elbow);
    joints.wrist[side] = at(prefix + names.wrist), joints.upper_leg[side] = at(prefix + names.upper_leg);
    joints.knee[side] = at(prefix + names.knee), joints.ankle[side] = at(prefix + names.ankle);
  }
  return joints;
}

std::optional<JointRoles> RolesByName(const Scene& scene, const RoleNames& names, std::string* missing) {
  bool complete = true;
  auto named = [&](const std::string& name) {
    const int joint = SkinJointNamed(scene, name);
    if (joint < 0 && complete) {
      complete = false;
      if (missing != nullptr) *missing = name;
    }
    return joint;
  };
  JointRoles roles;
  roles.hips = named(names.hips);
  roles.spine = named(names.spine);
  roles.chest = named(names.chest);
  roles.neck = named(names.neck);
  roles.head = named(names.head);
  for (int side = 0; side < 2; ++side) {
    const std::string& prefix = names.side_prefix[side];
    roles.shoulder[side] = named(prefix + names.shoulder);
    roles.elbow[side] = named(prefix + names.elbow);
    roles.wrist[side] = named(prefix + names.wrist);
    roles.upper_leg[side] = named(prefix + names.upper_leg);
    roles.knee[side] = named(prefix + names.knee);
    roles.ankle[side] = named(prefix + names.ankle);
  }
  if (!complete) return std::nullopt;
  return roles;
}

std::optional<clone::LandmarkSet> PlaceAnatomicalLandmarks(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                                                           const AnatomicalJoints& joints, const AnatomicalFrame& frame,
                                                           bool with_loop, const std::string& file, std::string* error) {
  // Layers (clothes over a body) closer than 3 cm count as one surface.
  StatusOr<clone::LandmarkSet> set = clone::PlaceStandardLandmarks(V, F, joints, frame, 0.03, with_loop, file);
  if (!set.ok()) {
    if (error != nullptr) *error = set.status().message();
    return std::nullopt;
  }
  return std::move(*set);
}

LandmarkErrors CompareLandmarks(const clone::LandmarkSet& placed, const clone::LandmarkSet& truth, double height) {
  std::vector<double> distances;
  LandmarkErrors errors;
  for (const clone::Landmark& t : truth.landmarks) {
    const int i = placed.IndexOf(t.name);
    if (i < 0) continue;
    const double d = 100 * (placed.landmarks[static_cast<size_t>(i)].position - t.position).norm() / height;
    distances.push_back(d);
    if (d > errors.max) errors.max = d, errors.worst = t.name;
  }
  std::sort(distances.begin(), distances.end());
  if (!distances.empty()) errors.median = distances[distances.size() / 2];
  return errors;
}

}  // namespace rigcook::bench
