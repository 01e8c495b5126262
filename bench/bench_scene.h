// Plain arrays out of the scene model, for the benchmarks that measure
// cloning: a primitive's positions and triangles, a skin's bind-pose joints,
// a skin joint by name.
#pragma once

#include <cctype>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/LU>

#include "rig_math.h"
#include "rigcook/scene.h"

namespace rigcook::bench {

// V by 3.
inline Eigen::MatrixXd PositionsOf(const Primitive& primitive) {
  Eigen::MatrixXd positions(static_cast<Eigen::Index>(primitive.vertex_count()), 3);
  for (size_t v = 0; v < primitive.vertex_count(); ++v) {
    for (int k = 0; k < 3; ++k) positions(static_cast<Eigen::Index>(v), k) = primitive.positions[v][k];
  }
  return positions;
}

// T by 3.
inline Eigen::MatrixXi FacesOf(const Primitive& primitive) {
  Eigen::MatrixXi F(static_cast<Eigen::Index>(primitive.triangle_count()), 3);
  for (Eigen::Index t = 0; t < F.rows(); ++t) {
    for (int k = 0; k < 3; ++k) F(t, k) = static_cast<int>(primitive.indices[3 * static_cast<size_t>(t) + k]);
  }
  return F;
}

// Bind-pose joint positions of a skin: the translation of each inverse bind
// matrix's full inverse (the matrices may hold scale), in skin order.
inline std::vector<Eigen::Vector3d> BindJointPositions(const Skin& skin) {
  std::vector<Eigen::Vector3d> positions;
  for (const Matrix4& inverse_bind : skin.inverse_bind_matrices) {
    positions.push_back(clone::ToEigen(inverse_bind).inverse().block<3, 1>(0, 3));
  }
  return positions;
}

// The index in the scene's first skin of the joint of that name, ignoring
// case (arnaud spells "Lefthand"); -1 when absent.
inline int SkinJointNamed(const Scene& scene, const std::string& name) {
  auto lower = [](std::string text) {
    for (char& c : text) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return text;
  };
  if (scene.skins.empty()) return -1;
  const Skin& skin = scene.skins[0];
  for (size_t j = 0; j < skin.joints.size(); ++j) {
    if (lower(scene.nodes[static_cast<size_t>(skin.joints[j])].name) == lower(name)) return static_cast<int>(j);
  }
  return -1;
}

}  // namespace rigcook::bench
