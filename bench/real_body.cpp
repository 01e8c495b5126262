#include "real_body.h"

#include <cmath>
#include <map>

// OpenMesh's property containers trip GCC 12's -Wmaybe-uninitialized where
// this file instantiates them (a false positive inside the library).
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <OpenMesh/Tools/Subdivider/Uniform/Sqrt3T.hh>
#include <nlohmann/json.hpp>

#include "anatomical_landmarks.h"
#include "bench_scene.h"
#include "bench_support.h"
#include "rigcook/file_io.h"
#include "rigcook/pipeline.h"

namespace rigcook::bench {
namespace {

using OpenMeshBody = OpenMesh::TriMesh_ArrayKernelT<>;

constexpr int kSubdivisionRounds = 3;  // sqrt(3): each about triples the vertices
constexpr double kEyeRadius_m = 0.012;

std::string Arnaud() { return std::string(RIGCOOK_BENCH_SHARED_DIR) + "/assets/pab/arnaud.glb"; }




// One OpenMesh body from V, F with equal positions merged (arnaud's UV seams).
OpenMeshBody Welded(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F) {
  OpenMeshBody mesh;
  std::map<std::array<double, 3>, OpenMeshBody::VertexHandle> handle_of;
  std::vector<OpenMeshBody::VertexHandle> handles(static_cast<size_t>(V.rows()));
  for (Eigen::Index v = 0; v < V.rows(); ++v) {
    const std::array<double, 3> key = {V(v, 0), V(v, 1), V(v, 2)};
    auto found = handle_of.find(key);
    if (found == handle_of.end()) found = handle_of.emplace(key, mesh.add_vertex(OpenMeshBody::Point(key[0], key[1], key[2]))).first;
    handles[static_cast<size_t>(v)] = found->second;
  }
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    mesh.add_face(handles[static_cast<size_t>(F(f, 0))], handles[static_cast<size_t>(F(f, 1))], handles[static_cast<size_t>(F(f, 2))]);
  }
  return mesh;
}

// An icosahedron refined twice onto a sphere (162 vertices), appended to V, F.
void AppendSphere(const Eigen::Vector3d& centre, double radius, std::vector<Eigen::Vector3d>* V, std::vector<Eigen::Vector3i>* F) {
  const double t = (1 + std::sqrt(5.0)) / 2;
  std::vector<Eigen::Vector3d> points = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                                         {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  std::vector<Eigen::Vector3i> faces = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                                        {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
                                        {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (int round = 0; round < 2; ++round) {
    std::map<std::pair<int, int>, int> middle;
    auto midpoint = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      const auto found = middle.find(key);
      if (found != middle.end()) return found->second;
      points.push_back((points[static_cast<size_t>(a)] + points[static_cast<size_t>(b)]) / 2);
      return middle[key] = static_cast<int>(points.size()) - 1;
    };
    std::vector<Eigen::Vector3i> finer;
    for (const Eigen::Vector3i& f : faces) {
      const int ab = midpoint(f[0], f[1]), bc = midpoint(f[1], f[2]), ca = midpoint(f[2], f[0]);
      finer.insert(finer.end(), {{f[0], ab, ca}, {f[1], bc, ab}, {f[2], ca, bc}, {ab, bc, ca}});
    }
    faces = std::move(finer);
  }
  const int offset = static_cast<int>(V->size());
  for (const Eigen::Vector3d& p : points) V->push_back(centre + radius * p.normalized());
  for (const Eigen::Vector3i& f : faces) F->push_back(f + Eigen::Vector3i::Constant(offset));
}

}  // namespace

bool WriteLandmarksFile(const clone::LandmarkSet& set, const std::string& path, std::string* error) {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& landmark : set.landmarks) {
    list.push_back({{"name", landmark.name}, {"position", {landmark.position.x(), landmark.position.y(), landmark.position.z()}}});
  }
  nlohmann::json file = {{"landmarks", list}};
  if (!set.cuts.empty()) file["cuts"] = set.cuts;
  const std::string text = file.dump(1) + "\n";
  const Status written = WriteFileAtomically(path, text.data(), text.size());
  if (!written.ok() && error != nullptr) *error = written.message();
  return written.ok();
}

bool WriteCesiumLandmarks(const std::string& path, std::string* error) {
  Reporter reporter;
  StatusOr<Scene> cesium = ReadScene(Registry(), CesiumMan(), {}, reporter);
  if (!cesium.ok()) {
    if (error != nullptr) *error = cesium.status().message();
    return false;
  }
  const Primitive& body = cesium->meshes[0].primitives[0];
  const AnatomicalFrame frame{Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitX()};
  const std::optional<clone::LandmarkSet> set = PlaceAnatomicalLandmarks(
      PositionsOf(body), FacesOf(body), JointsByRole(CesiumRoles(), BindJointPositions(cesium->skins[0])), frame, true, path, error);
  return set && WriteLandmarksFile(*set, path, error);
}

std::optional<RealBody> WriteRealBody(const std::string& folder, std::string* error) {
  Reporter reporter;
  StatusOr<Scene> arnaud = ReadScene(Registry(), Arnaud(), {}, reporter);
  if (!arnaud.ok()) {
    if (error != nullptr) *error = arnaud.status().message();
    return std::nullopt;
  }
  const std::optional<JointRoles> roles = RolesByName(*arnaud, ArnaudRoleNames());
  if (!roles) {
    if (error != nullptr) *error = "arnaud's joints are not named as expected";
    return std::nullopt;
  }
  // Bind space is arnaud's world space (its joints' world times inverse bind is the identity).
  const Primitive& skinned = arnaud->meshes[0].primitives[0];
  OpenMeshBody mesh = Welded(PositionsOf(skinned), FacesOf(skinned));
  OpenMesh::Subdivider::Uniform::Sqrt3T<OpenMeshBody> sqrt3;
  sqrt3.attach(mesh);
  sqrt3(kSubdivisionRounds);
  sqrt3.detach();
  std::vector<Eigen::Vector3d> V;
  std::vector<Eigen::Vector3i> F;
  for (const auto vertex : mesh.vertices()) {
    const auto p = mesh.point(vertex);
    V.emplace_back(p[0], p[1], p[2]);
  }
  for (const auto face : mesh.faces()) {
    Eigen::Vector3i f;
    int k = 0;
    for (const auto vertex : mesh.fv_range(face)) f[k++] = vertex.idx();
    F.push_back(f);
  }
  Eigen::MatrixXd body_V(static_cast<Eigen::Index>(V.size()), 3);
  Eigen::MatrixXi body_F(static_cast<Eigen::Index>(F.size()), 3);
  for (size_t v = 0; v < V.size(); ++v) body_V.row(static_cast<Eigen::Index>(v)) = V[v].transpose();
  for (size_t f = 0; f < F.size(); ++f) body_F.row(static_cast<Eigen::Index>(f)) = F[f].transpose();
  const AnatomicalJoints anatomical = JointsByRole(*roles, BindJointPositions(arnaud->skins[0]));
  RealBody body;
  body.landmarks_path = folder + "/arnaud_100k.landmarks.json";
  const std::optional<clone::LandmarkSet> landmarks =
      PlaceAnatomicalLandmarks(body_V, body_F, anatomical, AnatomicalFrame{}, true, body.landmarks_path, error);
  if (!landmarks || !WriteLandmarksFile(*landmarks, body.landmarks_path, error)) return std::nullopt;
  // Two eyes in front of the face (arnaud faces +Z, its left on +X), where
  // the chin landmark's ray leaves the head, a little above it.
  const Eigen::Vector3d face = landmarks->landmarks[static_cast<size_t>(landmarks->IndexOf("chin"))].position;
  for (const double side : {-1.0, 1.0}) {
    AppendSphere(face + Eigen::Vector3d(0.032 * side, 0.035, -0.004), kEyeRadius_m, &V, &F);
  }
  std::string text;
  for (const Eigen::Vector3d& p : V) text += "v " + std::to_string(p.x()) + " " + std::to_string(p.y()) + " " + std::to_string(p.z()) + "\n";
  for (const Eigen::Vector3i& f : F) text += "f " + std::to_string(f[0] + 1) + " " + std::to_string(f[1] + 1) + " " + std::to_string(f[2] + 1) + "\n";
  body.obj_path = folder + "/arnaud_100k.obj";
  const Status written = WriteFileAtomically(body.obj_path, text.data(), text.size());
  if (!written.ok()) {
    if (error != nullptr) *error = written.message();
    return std::nullopt;
  }
  body.vertices = static_cast<int>(V.size());
  return body;
}

}  // namespace rigcook::bench
