#include "assemble_rigged_scene.h"

#include <cmath>
#include <functional>
#include <map>

#include <Eigen/Geometry>

#include "retarget_animation.h"
#include "rig_math.h"

namespace rigcook::clone {
namespace {

void SetLocalTransform(const Eigen::Matrix4d& local, Node* node) {
  const Eigen::Matrix3d linear = local.topLeftCorner<3, 3>();
  Eigen::Vector3d scale(linear.col(0).norm(), linear.col(1).norm(), linear.col(2).norm());
  Eigen::Matrix3d unscaled = linear;
  for (int k = 0; k < 3; ++k) unscaled.col(k) /= scale[k] > 0 ? scale[k] : 1.0;
  Eigen::Quaterniond rotation(Orthonormalize(unscaled));
  rotation.normalize();
  node->matrix.reset();
  node->translation = {static_cast<float>(local(0, 3)), static_cast<float>(local(1, 3)),
                       static_cast<float>(local(2, 3))};
  node->rotation = {static_cast<float>(rotation.x()), static_cast<float>(rotation.y()),
                    static_cast<float>(rotation.z()), static_cast<float>(rotation.w())};
  // So do unturned joints: the arithmetic's noise (turns of 1e-17 radians)
  // is no rotation, and an identity is not written at all.
  for (int k = 0; k < 3; ++k) {
    if (std::fabs(node->rotation[k]) < 1e-9f) node->rotation[k] = 0.0f;
  }
  if (node->rotation[0] == 0.0f && node->rotation[1] == 0.0f && node->rotation[2] == 0.0f) node->rotation[3] = 1.0f;
  // Unit scales stay exactly 1 so clean rigs stay clean.
  for (int k = 0; k < 3; ++k) {
    node->scale[k] = std::fabs(scale[k] - 1.0) < 1e-6 ? 1.0f : static_cast<float>(scale[k]);
  }
}

}  // namespace

StatusOr<Scene> AssembleRiggedScene(const Scene& reference, const Scene& target,
                                    const RigPlacement& placement,
                                    const std::vector<TargetMeshBinding>& bindings,
                                    plugin::Host& host) {
  const Skin& reference_skin = reference.skins[placement.skin];
  const size_t node_count = reference.nodes.size();
  std::vector<int> joint_of_node(node_count, -1);
  for (size_t j = 0; j < reference_skin.joints.size(); ++j) joint_of_node[reference_skin.joints[j]] = static_cast<int>(j);
  // Keep the joints and every node above them.
  std::vector<char> keep(node_count, 0);
  for (int joint : reference_skin.joints) {
    for (int n = joint; n >= 0 && !keep[n]; n = reference.nodes[n].parent) keep[n] = 1;
  }
  std::vector<int> remap(node_count, -1);
  std::vector<int> source_of;  // output node -> reference node
  Scene out;
  for (size_t n = 0; n < node_count; ++n) {
    if (!keep[n]) continue;
    remap[n] = static_cast<int>(out.nodes.size());
    source_of.push_back(static_cast<int>(n));
    Node node = reference.nodes[n];
    node.mesh = -1;
    node.skin = -1;
    out.nodes.push_back(node);
  }
  for (Node& node : out.nodes) node.parent = node.parent >= 0 ? remap[node.parent] : -1;

  // Place the joints, parents first.
  const std::vector<Matrix4> reference_world = ComputeWorldMatrices(reference);
  std::vector<Eigen::Matrix4d> world(out.nodes.size(), Eigen::Matrix4d::Identity());
  std::vector<char> placed(out.nodes.size(), 0);
  std::vector<RetargetRule> rules(out.nodes.size());
  std::vector<char> has_rule(out.nodes.size(), 0);
  const Eigen::Matrix3d world_rotation_of_bind = Orthonormalize(placement.bind_to_world.topLeftCorner<3, 3>());
  std::function<void(int)> place = [&](int n) {
    if (placed[n]) return;
    const int parent = out.nodes[n].parent;
    if (parent >= 0) place(parent);
    const Eigen::Matrix4d parent_world = parent >= 0 ? world[parent] : Eigen::Matrix4d::Identity();
    const int source = source_of[n];
    const int joint = joint_of_node[source];
    if (joint < 0) {
      world[n] = parent_world * ToEigen(LocalMatrix(out.nodes[n]));
    } else {
      Eigen::Matrix4d joint_world = Eigen::Matrix4d::Identity();
      joint_world.topLeftCorner<3, 3>() = placement.joint_rotations[joint];
      joint_world.block<3, 1>(0, 3) = placement.joint_positions[joint];
      SetLocalTransform(parent_world.inverse() * joint_world, &out.nodes[n]);
      world[n] = parent_world * ToEigen(LocalMatrix(out.nodes[n]));
      // The retargeting rule for this joint's translation keys.
      RetargetRule& rule = rules[n];
      const int source_parent = reference.nodes[source].parent;
      const bool parent_is_joint = source_parent >= 0 && joint_of_node[source_parent] >= 0;
      const Eigen::Matrix4d reference_bind = ToEigen(reference_skin.inverse_bind_matrices[joint]).inverse();
      Eigen::Matrix4d reference_local;
      if (parent_is_joint) {
        const Eigen::Matrix4d parent_bind =
            ToEigen(reference_skin.inverse_bind_matrices[joint_of_node[source_parent]]).inverse();
        reference_local = parent_bind.inverse() * reference_bind;
      } else {
        const Eigen::Matrix4d reference_parent_world =
            source_parent >= 0 ? ToEigen(reference_world[source_parent]) : Eigen::Matrix4d::Identity();
        reference_local = reference_parent_world.inverse() * placement.bind_to_world * reference_bind;
        const Eigen::Matrix3d parent_rotation = Orthonormalize(reference_parent_world.topLeftCorner<3, 3>());
        const Eigen::Matrix3d target_parent_rotation = Orthonormalize(parent_world.topLeftCorner<3, 3>());
        rule.frame = target_parent_rotation.transpose() * placement.frame_rotation *
                     world_rotation_of_bind.transpose() * parent_rotation;
      }
      rule.reference_rest = reference_local.block<3, 1>(0, 3);
      rule.target_rest = Eigen::Vector3d(out.nodes[n].translation[0], out.nodes[n].translation[1],
                                         out.nodes[n].translation[2]);
      if (parent_is_joint) {
        const double length = rule.reference_rest.norm();
        rule.translation_scale = length > 1e-9 ? rule.target_rest.norm() / length : 1.0;
      } else {
        rule.translation_scale = placement.root_motion_scale;
      }
      has_rule[n] = 1;
    }
    placed[n] = 1;
  };
  for (int n = 0; n < static_cast<int>(out.nodes.size()); ++n) place(n);

  // The skin, with inverse bind matrices from the placed (float) skeleton.
  out.skins.emplace_back();
  Skin& skin = out.skins.back();
  skin.name = reference_skin.name;
  skin.skeleton = reference_skin.skeleton >= 0 ? remap[reference_skin.skeleton] : -1;
  const std::vector<Matrix4> output_world = ComputeWorldMatrices(out);
  for (int joint : reference_skin.joints) {
    skin.joints.push_back(remap[joint]);
    skin.inverse_bind_matrices.push_back(FromEigen(ToEigen(output_world[remap[joint]]).inverse()));
  }

  // Roots: the kept reference roots, then one node per target mesh instance.
  for (int root : reference.roots) {
    if (root >= 0 && keep[root]) out.roots.push_back(remap[root]);
  }
  const std::vector<Matrix4> target_world = ComputeWorldMatrices(target);
  std::map<int, int> mesh_of_target_node;
  for (const TargetMeshBinding& binding : bindings) {
    auto found = mesh_of_target_node.find(binding.node);
    if (found == mesh_of_target_node.end()) {
      found = mesh_of_target_node.emplace(binding.node, static_cast<int>(out.meshes.size())).first;
      Mesh mesh;
      mesh.name = target.meshes[binding.mesh].name;
      out.meshes.push_back(mesh);
      Node node;
      node.name = target.nodes[binding.node].name.empty() ? mesh.name : target.nodes[binding.node].name;
      node.mesh = found->second;
      node.skin = 0;
      out.roots.push_back(static_cast<int>(out.nodes.size()));
      out.nodes.push_back(node);
    }
    Primitive primitive = target.meshes[binding.mesh].primitives[binding.primitive];
    const Eigen::Matrix3d normal_matrix =
        ToEigen(target_world[binding.node]).topLeftCorner<3, 3>().inverse().transpose();
    for (size_t v = 0; v < primitive.vertex_count(); ++v) {
      for (int k = 0; k < 3; ++k) primitive.positions[v][k] = static_cast<float>(binding.positions(static_cast<Eigen::Index>(v), k));
      if (!primitive.normals.empty()) {
        const Eigen::Vector3d n =
            (normal_matrix * Eigen::Vector3d(primitive.normals[v][0], primitive.normals[v][1], primitive.normals[v][2])).normalized();
        for (int k = 0; k < 3; ++k) primitive.normals[v][k] = static_cast<float>(n[k]);
      }
    }
    primitive.joints.resize(primitive.vertex_count());
    primitive.weights.resize(primitive.vertex_count());
    for (size_t v = 0; v < primitive.vertex_count(); ++v) {
      primitive.joints[v] = binding.influences[v].joints;
      primitive.weights[v] = binding.influences[v].weights;
    }
    out.meshes[found->second].primitives.push_back(std::move(primitive));
  }

  // Every clip, retargeted; channels on nodes that were not kept are dropped.
  size_t dropped = 0;
  for (const Animation& animation : reference.animations) {
    Animation clip;
    clip.name = animation.name;
    for (const Channel& channel : animation.channels) {
      const int n = remap[channel.node];
      if (n < 0) {
        ++dropped;
        continue;
      }
      Channel moved = has_rule[n] ? RetargetChannel(channel, rules[n]) : channel;
      moved.node = n;
      clip.channels.push_back(std::move(moved));
    }
    out.animations.push_back(std::move(clip));
  }
  if (dropped > 0) {
    host.Warn(reference.source.path, "animations",
              std::to_string(dropped) + " channels animate nodes outside the skeleton; dropped");
  }
  out.materials = target.materials;
  out.textures = target.textures;
  out.samplers = target.samplers;
  out.images = target.images;
  out.source = target.source;
  RIGCOOK_RETURN_IF_ERROR(out.Validate());
  return out;
}

}  // namespace rigcook::clone
