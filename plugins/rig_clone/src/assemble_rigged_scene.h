// Builds the cloned character: the reference's skeleton (the joints of one skin
// and the nodes above them) placed at the transferred joint positions with the
// reference's rest orientations, the target's meshes skinned to it with fresh
// inverse bind matrices, and every clip retargeted.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "rigcook/plugin_sdk.h"
#include "rigcook/scene.h"
#include "transfer_weights.h"

namespace rigcook::clone {

struct RigPlacement {
  int skin = -1;                                 // the reference's skin
  Eigen::Matrix3d frame_rotation = Eigen::Matrix3d::Identity();  // reference bind space -> target space
  Eigen::Matrix4d bind_to_world = Eigen::Matrix4d::Identity();   // reference bind space -> reference world
  std::vector<Eigen::Vector3d> joint_positions;  // target space, skin order
  std::vector<Eigen::Matrix3d> joint_rotations;  // world rotations in target space, skin order
  double root_motion_scale = 1;                  // target hip height / reference hip height
};

// One target primitive with its vertices in the target's bind-pose scene space.
struct TargetMeshBinding {
  int node = -1, mesh = -1, primitive = -1;  // in the target scene
  Eigen::MatrixXd positions;                 // vertex_count by 3
  std::vector<Influences> influences;        // vertex_count
};

StatusOr<Scene> AssembleRiggedScene(const Scene& reference, const Scene& target,
                                    const RigPlacement& placement,
                                    const std::vector<TargetMeshBinding>& bindings,
                                    plugin::Host& host);

}  // namespace rigcook::clone
