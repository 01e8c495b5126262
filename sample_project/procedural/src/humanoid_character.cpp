// humanoid_character.cpp: meshes the reference body and its warped variants and
// attaches their exact ground truth (humanoid.h).
//
// A variant's implicit function is g(q) = f(phi^-1(q)), with gradient
// J(p)^-T grad f(p) at p = phi^-1(q); its vertices are projected onto g = 0, and
// everything the reference knows is carried over through p.
#include <Eigen/LU>
#include <algorithm>
#include <functional>
#include <string>
#include <vector>

#include "rigcook/procedural/humanoid.h"
#include "surface_nets.h"

namespace rigcook::procedural {
namespace {

using Eigen::Vector3d;

constexpr int kGridMarginCells = 2;

MeshingOptions Clamped(const MeshingOptions& meshing) {
  MeshingOptions clamped = meshing;
  clamped.cell_size_m = std::clamp(meshing.cell_size_m, kMinCellSize_m, kMaxCellSize_m);
  return clamped;
}

FieldSample WarpedField(const BodyWarp& warp, const Vector3d& q) {
  const Vector3d p = warp.Inverse(q);
  const FieldSample reference = HumanoidField(p);
  FieldSample sample;
  sample.value_m = reference.value_m;
  sample.gradient = warp.Jacobian(p).transpose().partialPivLu().solve(reference.gradient);
  return sample;
}

// Surface nets of `field` over the box, projected onto its zero set, split into
// triangles: fills mesh.V and mesh.F. `value` is the field's value alone (cheaper,
// for sampling the lattice); lower_bound (optional) bounds it over boxes.
void MeshImplicitSurface(const std::function<double(const Vector3d&)>& value,
                         const internal::BoxLowerBound& lower_bound,
                         const std::function<FieldSample(const Vector3d&)>& field,
                         const Vector3d& box_min_m, const Vector3d& box_max_m,
                         const MeshingOptions& meshing, SurfaceMesh& mesh) {
  const internal::SampleGrid grid = internal::GridCovering(
      box_min_m, box_max_m, meshing.cell_size_m, meshing.grid_offset_m, kGridMarginCells);
  const std::vector<double> values = internal::SampleField(grid, value, lower_bound);
  std::vector<Vector3d> vertices;
  std::vector<std::array<int, 4>> quads;
  internal::ExtractSurfaceNets(grid, values, vertices, quads);
  internal::ProjectOntoSurface(field, meshing.cell_size_m, vertices);
  mesh.F = internal::TriangulateQuads(vertices, quads);
  mesh.V.resize(static_cast<Eigen::Index>(vertices.size()), 3);
  for (size_t v = 0; v < vertices.size(); ++v) {
    mesh.V.row(static_cast<Eigen::Index>(v)) = vertices[v].transpose();
  }
}

// Normals, pre-images, weights and height from mesh.V; joints and landmarks
// mapped by `forward`.
void AttachGroundTruth(const std::function<FieldSample(const Vector3d&)>& field,
                       const std::function<Vector3d(const Vector3d&)>& forward,
                       const std::function<Vector3d(const Vector3d&)>& inverse,
                       HumanoidCharacter& character) {
  SurfaceMesh& mesh = character.mesh;
  const Eigen::Index vertex_count = mesh.V.rows();
  mesh.N.resize(vertex_count, 3);
  character.reference_points_m.resize(vertex_count, 3);
  character.vertex_weights.resize(static_cast<size_t>(vertex_count));
  for (Eigen::Index v = 0; v < vertex_count; ++v) {
    const Vector3d position = mesh.V.row(v).transpose();
    mesh.N.row(v) = field(position).gradient.normalized().transpose();
    const Vector3d preimage = inverse(position);
    character.reference_points_m.row(v) = preimage.transpose();
    character.vertex_weights[static_cast<size_t>(v)] = HumanoidSkinWeights(preimage);
  }
  const Eigen::MatrixXd& joints = HumanoidJointPositions();
  character.joint_positions_m.resize(joints.rows(), 3);
  for (Eigen::Index j = 0; j < joints.rows(); ++j) {
    character.joint_positions_m.row(j) = forward(joints.row(j).transpose()).transpose();
  }
  character.landmarks.clear();
  for (const Landmark& landmark : HumanoidLandmarks()) {
    character.landmarks.push_back({landmark.name, forward(landmark.position_m)});
  }
  character.height_m =
      vertex_count == 0 ? 0.0 : mesh.V.col(1).maxCoeff() - mesh.V.col(1).minCoeff();
}

}  // namespace

HumanoidCharacter MakeHumanoidReference(const MeshingOptions& meshing) {
  HumanoidCharacter character;
  character.map_name = "reference";
  character.meshing = Clamped(meshing);
  Vector3d box_min_m, box_max_m;
  HumanoidBounds(box_min_m, box_max_m);
  MeshImplicitSurface(HumanoidFieldValue, HumanoidFieldLowerBound, HumanoidField, box_min_m,
                      box_max_m, character.meshing, character.mesh);
  const auto identity = [](const Vector3d& p) { return p; };
  AttachGroundTruth(HumanoidField, identity, identity, character);
  return character;
}

HumanoidCharacter MakeHumanoidVariant(const BodyWarp& warp, const MeshingOptions& meshing) {
  HumanoidCharacter character;
  character.map_name = warp.name;
  character.meshing = Clamped(meshing);
  // The warped box of a coarse reference mesh, widened by more than the coarse
  // mesh's deviation from the surface.
  static const Eigen::MatrixXd coarse_vertices =
      MakeHumanoidReference({0.02, Vector3d::Zero()}).mesh.V;
  constexpr double kBoxMargin_m = 0.03;
  Vector3d box_min_m = Vector3d::Constant(1e9), box_max_m = Vector3d::Constant(-1e9);
  for (Eigen::Index v = 0; v < coarse_vertices.rows(); ++v) {
    const Vector3d q = warp.Apply(coarse_vertices.row(v).transpose());
    box_min_m = box_min_m.cwiseMin(q);
    box_max_m = box_max_m.cwiseMax(q);
  }
  box_min_m -= Vector3d::Constant(kBoxMargin_m);
  box_max_m += Vector3d::Constant(kBoxMargin_m);
  const auto field = [&warp](const Vector3d& q) { return WarpedField(warp, q); };
  MeshImplicitSurface([&warp](const Vector3d& q) { return HumanoidFieldValue(warp.Inverse(q)); },
                      {}, field, box_min_m, box_max_m, character.meshing, character.mesh);
  AttachGroundTruth(
      field, [&warp](const Vector3d& p) { return warp.Apply(p); },
      [&warp](const Vector3d& q) { return warp.Inverse(q); }, character);
  return character;
}

}  // namespace rigcook::procedural
