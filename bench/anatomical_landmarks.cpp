#include "anatomical_landmarks.h"

#include <cmath>
#include <limits>

#include "bench_scene.h"
#include "geometry/ray_caster.h"

namespace rigcook::bench {
namespace {

// The tip of the vertices for which keep holds along score: the kept vertex
// nearest the centroid of those within tip_depth of the highest score (a
// single extremal vertex jumps about on a flat fingertip); nullopt when none
// is kept.
template <typename Keep, typename Score>
std::optional<Eigen::Vector3d> Tip(const Eigen::MatrixXd& V, Keep keep, Score score, double tip_depth) {
  double best = -std::numeric_limits<double>::infinity();
  for (Eigen::Index v = 0; v < V.rows(); ++v) {
    const Eigen::Vector3d p = V.row(v).transpose();
    if (keep(p)) best = std::max(best, score(p));
  }
  if (!std::isfinite(best)) return std::nullopt;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  int count = 0;
  for (Eigen::Index v = 0; v < V.rows(); ++v) {
    const Eigen::Vector3d p = V.row(v).transpose();
    if (keep(p) && score(p) >= best - tip_depth) centroid += p, ++count;
  }
  centroid /= count;
  std::optional<Eigen::Vector3d> nearest;
  for (Eigen::Index v = 0; v < V.rows(); ++v) {
    const Eigen::Vector3d p = V.row(v).transpose();
    if (keep(p) && score(p) >= best - tip_depth && (!nearest || (p - centroid).norm() < (*nearest - centroid).norm())) nearest = p;
  }
  return nearest;
}

// Layers (clothes over a body) closer than this count as one surface.
constexpr double kLayerDepth_m = 0.03;

}  // namespace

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
  const clone::RayCaster caster(V, F);
  clone::LandmarkSet set;
  set.file = file;
  bool ok = true;
  auto add = [&](const std::string& name, const std::optional<Eigen::Vector3d>& p) {
    if (!p) {
      if (ok && error != nullptr) *error = "landmark " + name + " misses the body";
      ok = false;
      return;
    }
    set.landmarks.push_back({name, *p});
  };
  // Where the ray from a joint leaves the body: its last crossing of a
  // surface within kLayerDepth_m of the first, the outermost of layers (a
  // shirt over the skin), which is the one a person clicks.
  auto exit = [&](const Eigen::Vector3d& origin, const Eigen::Vector3d& direction) -> std::optional<Eigen::Vector3d> {
    const Eigen::Vector3d unit = direction.normalized();
    std::optional<clone::RayHit> hit = caster.Cast(origin, unit);
    if (!hit) return std::nullopt;
    double distance = hit->distance;
    for (std::optional<clone::RayHit> next = caster.Cast(origin, unit, distance + 1e-5);
         next && next->distance < distance + kLayerDepth_m; next = caster.Cast(origin, unit, distance + 1e-5)) {
      distance = next->distance;
    }
    return origin + distance * unit;
  };
  const Eigen::Vector3d& up = frame.up;
  const Eigen::Vector3d& forward = frame.forward;
  add("head_top", exit(joints.head, up));
  // The front of the face, a third of the way from the head joint to the top.
  const std::optional<Eigen::Vector3d> head_top = exit(joints.head, up);
  add("chin", head_top ? exit(joints.head + (*head_top - joints.head) / 3, forward) : std::nullopt);
  add("neck_front", exit(joints.neck, forward));
  add("neck_back", exit(joints.neck, -forward));
  add("chest", exit(joints.chest, forward));
  add("upper_back", exit(joints.chest, -forward));
  add("navel", exit(joints.spine, forward));
  add("lower_back", exit(joints.spine, -forward));
  add("crotch", exit(joints.hips, -up));
  for (int side = 0; side < 2; ++side) {
    const std::string prefix = side == 0 ? "l_" : "r_";
    const Eigen::Vector3d outward = side == 0 ? frame.left : Eigen::Vector3d(-frame.left);
    add(prefix + "shoulder_top", exit(joints.shoulder[side], up));
    add(prefix + "elbow_back", exit(joints.elbow[side], -forward));
    add(prefix + "wrist_front", exit(joints.wrist[side], forward));
    // The hand's tip: the vertex farthest along the forearm beyond the wrist,
    // within a forearm's length of the wrist.
    const Eigen::Vector3d forearm = joints.wrist[side] - joints.elbow[side];
    const Eigen::Vector3d along = forearm.normalized();
    add(prefix + "hand_tip", Tip(
                                 V,
                                 [&](const Eigen::Vector3d& p) {
                                   const Eigen::Vector3d d = p - joints.wrist[side];
                                   return d.dot(along) > 0 && d.norm() < forearm.norm();
                                 },
                                 [&](const Eigen::Vector3d& p) { return (p - joints.wrist[side]).dot(along); },
                                 0.05 * forearm.norm()));
    add(prefix + "hip_side", exit(joints.upper_leg[side], outward));
    add(prefix + "knee_cap", exit(joints.knee[side], forward));
    add(prefix + "ankle_outer", exit(joints.ankle[side], outward));
    add(prefix + "heel", exit(joints.ankle[side], -forward - 0.5 * up));
    // The toe: the foremost vertex below the ankle and nearer this ankle than the other.
    const Eigen::Vector3d& ankle = joints.ankle[side];
    const Eigen::Vector3d& other_ankle = joints.ankle[1 - side];
    add(prefix + "toe", Tip(
                            V,
                            [&](const Eigen::Vector3d& p) {
                              return (p - ankle).dot(up) < 0 && (p - ankle).norm() < (p - other_ankle).norm();
                            },
                            [&](const Eigen::Vector3d& p) { return p.dot(forward); },
                            0.02 * (joints.knee[side] - ankle).norm()));
  }
  if (!ok) return std::nullopt;
  if (with_loop) set.cuts = {{"head_top", "l_hand_tip", "l_toe", "crotch", "r_toe", "r_hand_tip"}};
  return set;
}

}  // namespace rigcook::bench
