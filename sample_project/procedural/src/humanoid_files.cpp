// humanoid_files.cpp: the humanoid characters as files (humanoid.h): the
// skinned, animated reference as a tinygltf model, OBJ text, landmarks and
// ground-truth JSON, and WriteHumanoidFiles.
//
// Geometry is double precision until it is stored: float in glTF, 7 decimals in
// OBJ, shortest round-trip decimals in JSON (nlohmann).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include "rigcook/procedural/humanoid.h"

#include "gltf_buffer_writer.h"

namespace rigcook::procedural {
namespace {

using Eigen::Vector3d;
using Json = nlohmann::json;

constexpr double kPi = 3.14159265358979323846;
constexpr double kRadiansPerDegree = kPi / 180.0;

// ------------------------------------------------------------------ glTF buffer


std::vector<float> RowsAsFloats(const Eigen::MatrixXd& rows) {
  std::vector<float> floats;
  floats.reserve(static_cast<size_t>(rows.size()));
  for (Eigen::Index r = 0; r < rows.rows(); ++r) {
    for (Eigen::Index c = 0; c < rows.cols(); ++c) floats.push_back(static_cast<float>(rows(r, c)));
  }
  return floats;
}

// ---------------------------------------------------------------- glTF mesh

// JOINTS_0 and WEIGHTS_0: unused slots hold joint 0 with weight 0; the heaviest
// weight absorbs the float rounding so that each row sums to 1.
void AddSkinAttributes(const std::vector<SkinWeights>& vertex_weights, BufferWriter& buffer,
                       tinygltf::Primitive& primitive) {
  std::vector<uint8_t> joints;
  std::vector<float> weights;
  for (const SkinWeights& influences : vertex_weights) {
    std::array<float, 4> row = {0, 0, 0, 0};
    double others = 0;
    for (size_t slot = 0; slot < 4; ++slot) {
      joints.push_back(static_cast<uint8_t>(slot < influences.size() ? influences[slot].joint : 0));
      if (slot < influences.size()) row[slot] = static_cast<float>(influences[slot].weight);
      if (slot > 0) others += row[slot];
    }
    row[0] = static_cast<float>(1.0 - others);
    weights.insert(weights.end(), row.begin(), row.end());
  }
  primitive.attributes["JOINTS_0"] = buffer.AddAccessor(joints, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE,
                                                TINYGLTF_TYPE_VEC4, TINYGLTF_TARGET_ARRAY_BUFFER);
  primitive.attributes["WEIGHTS_0"] =
      buffer.AddFloats(weights, TINYGLTF_TYPE_VEC4, TINYGLTF_TARGET_ARRAY_BUFFER, false);
}

void AddMesh(const HumanoidCharacter& reference, BufferWriter& buffer, tinygltf::Model& model) {
  tinygltf::Material material;
  material.name = "humanoid_skin";
  material.pbrMetallicRoughness.baseColorFactor = {0.80, 0.62, 0.50, 1.0};
  material.pbrMetallicRoughness.metallicFactor = 0.0;
  material.pbrMetallicRoughness.roughnessFactor = 0.7;
  model.materials.push_back(material);

  const SurfaceMesh& mesh = reference.mesh;
  tinygltf::Primitive primitive;
  primitive.mode = TINYGLTF_MODE_TRIANGLES;
  primitive.material = 0;
  primitive.attributes["POSITION"] = buffer.AddFloats(RowsAsFloats(mesh.V), TINYGLTF_TYPE_VEC3,
                                                      TINYGLTF_TARGET_ARRAY_BUFFER, true);
  primitive.attributes["NORMAL"] = buffer.AddFloats(RowsAsFloats(mesh.N), TINYGLTF_TYPE_VEC3,
                                                    TINYGLTF_TARGET_ARRAY_BUFFER, false);
  AddSkinAttributes(reference.vertex_weights, buffer, primitive);
  std::vector<uint32_t> indices;
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    for (int corner = 0; corner < 3; ++corner)
      indices.push_back(static_cast<uint32_t>(mesh.F(f, corner)));
  }
  if (mesh.V.rows() <= 0xFFFF) {
    const std::vector<uint16_t> narrow(indices.begin(), indices.end());
    primitive.indices = buffer.AddAccessor(narrow, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT,
                                   TINYGLTF_TYPE_SCALAR, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
  } else {
    primitive.indices = buffer.AddAccessor(indices, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT,
                                   TINYGLTF_TYPE_SCALAR, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
  }
  tinygltf::Mesh gltf_mesh;
  gltf_mesh.name = "humanoid";
  gltf_mesh.primitives.push_back(std::move(primitive));
  model.meshes.push_back(std::move(gltf_mesh));
}

// ------------------------------------------------------------ nodes and skin

// Nodes 0..J-1 are the joints (identity rest rotations), node J the mesh.
constexpr int kMeshNode = kHumanoidJointCount;

Vector3d JointPosition(const HumanoidCharacter& character, int joint) {
  return character.joint_positions_m.row(joint).transpose();
}

Vector3d RestTranslation(const HumanoidCharacter& character, int joint) {
  const int parent = HumanoidJointParents()[static_cast<size_t>(joint)];
  return parent < 0 ? JointPosition(character, joint)
                    : Vector3d(JointPosition(character, joint) - JointPosition(character, parent));
}

std::vector<double> ToDoubles(const Vector3d& v) { return {v.x(), v.y(), v.z()}; }

void AddNodesAndSkin(const HumanoidCharacter& reference, BufferWriter& buffer,
                     tinygltf::Model& model) {
  model.nodes.resize(kMeshNode + 1);
  tinygltf::Skin skin;
  skin.name = "humanoid_skin";
  skin.skeleton = kHips;
  std::vector<float> inverse_bind_matrices;
  for (int joint = 0; joint < kHumanoidJointCount; ++joint) {
    tinygltf::Node& node = model.nodes[static_cast<size_t>(joint)];
    node.name = HumanoidJointNames()[static_cast<size_t>(joint)];
    node.translation = ToDoubles(RestTranslation(reference, joint));
    const int parent = HumanoidJointParents()[static_cast<size_t>(joint)];
    if (parent >= 0) model.nodes[static_cast<size_t>(parent)].children.push_back(joint);
    skin.joints.push_back(joint);
    // The inverse of a pure translation, column-major.
    const Vector3d position = JointPosition(reference, joint);
    const std::array<double, 16> matrix = {
        1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, -position.x(), -position.y(), -position.z(), 1};
    for (double value : matrix) inverse_bind_matrices.push_back(static_cast<float>(value));
  }
  skin.inverseBindMatrices = buffer.AddFloats(inverse_bind_matrices, TINYGLTF_TYPE_MAT4, 0, false);
  model.skins.push_back(std::move(skin));

  tinygltf::Node& mesh_node = model.nodes[kMeshNode];
  mesh_node.name = "humanoid_mesh";
  mesh_node.mesh = 0;
  mesh_node.skin = 0;
  tinygltf::Scene scene;
  scene.name = "humanoid";
  scene.nodes = {kHips, kMeshNode};
  model.scenes.push_back(std::move(scene));
  model.defaultScene = 0;
}

// ---------------------------------------------------------------- animations

struct Quaternion {
  double x = 0, y = 0, z = 0, w = 1;
};

Quaternion AxisAngle(const Vector3d& unit_axis, double angle_rad) {
  const double s = std::sin(0.5 * angle_rad);
  return {s * unit_axis.x(), s * unit_axis.y(), s * unit_axis.z(), std::cos(0.5 * angle_rad)};
}

// d/dt AxisAngle(axis, angle(t)) for an angle changing at rate_rad_per_s.
Quaternion AxisAngleRate(const Vector3d& unit_axis, double angle_rad, double rate_rad_per_s) {
  const double c = 0.5 * rate_rad_per_s * std::cos(0.5 * angle_rad);
  return {c * unit_axis.x(), c * unit_axis.y(), c * unit_axis.z(),
          -0.5 * rate_rad_per_s * std::sin(0.5 * angle_rad)};
}

void Append(const Vector3d& v, std::vector<float>& values) {
  values.insert(values.end(),
                {static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(v.z())});
}
void Append(const Quaternion& q, std::vector<float>& values) {
  values.insert(values.end(), {static_cast<float>(q.x), static_cast<float>(q.y),
                               static_cast<float>(q.z), static_cast<float>(q.w)});
}

// A joint turning about an axis of its (world-aligned) frame by
// amplitude_deg * shape(phase) over a cycle, phase in [0, 1).
struct Swing {
  int joint;
  Vector3d axis;
  double amplitude_deg;
  double (*shape)(double phase);
};

double Sine(double phase) { return std::sin(2 * kPi * phase); }
double Cosine(double phase) { return std::cos(2 * kPi * phase); }
double Bend(double phase) { return 0.5 - 0.5 * std::cos(2 * kPi * phase); }      // 0 -> 1 -> 0
double BendLate(double phase) { return 0.5 + 0.5 * std::cos(2 * kPi * phase); }  // 1 -> 0 -> 1

// "walk": 1 s, 9 LINEAR keys per channel, the last equal to the first.
std::vector<ChannelKeys> WalkChannels(const HumanoidCharacter& reference) {
  constexpr int kIntervals = 8;
  const Vector3d x = Vector3d::UnitX(), y = Vector3d::UnitY();
  const std::vector<Swing> swings = {
      {kHips, y, 5, Sine},           {kSpine, y, -4, Sine},        {kLeftHip, x, -25, Sine},
      {kRightHip, x, 25, Sine},      {kLeftKnee, x, 35, Bend},     {kRightKnee, x, 35, BendLate},
      {kLeftAnkle, x, -10, Cosine},  {kRightAnkle, x, 10, Cosine}, {kLeftShoulder, y, 20, Sine},
      {kRightShoulder, y, 20, Sine},
  };
  std::vector<ChannelKeys> channels;
  ChannelKeys bob{kHips, "translation", "LINEAR", {}, {}};
  const Vector3d hips_rest = RestTranslation(reference, kHips);
  for (int key = 0; key <= kIntervals; ++key) {
    const double phase = static_cast<double>(key % kIntervals) / kIntervals;
    bob.times_s.push_back(static_cast<float>(key) / kIntervals);
    Append(Vector3d(hips_rest + Vector3d(0, -0.02 * Bend(2 * phase), 0)), bob.values);
  }
  channels.push_back(std::move(bob));
  for (const Swing& swing : swings) {
    ChannelKeys keys{swing.joint, "rotation", "LINEAR", {}, {}};
    for (int key = 0; key <= kIntervals; ++key) {
      const double phase = static_cast<double>(key % kIntervals) / kIntervals;
      keys.times_s.push_back(static_cast<float>(key) / kIntervals);
      Append(AxisAngle(swing.axis, swing.amplitude_deg * kRadiansPerDegree * swing.shape(phase)),
             keys.values);
    }
    channels.push_back(std::move(keys));
  }
  return channels;
}

// "dance": 2 s, keys every 0.25 s. The arms rise to 45 +- 20 degrees above the
// T-pose and sway, the hips sway sideways and bounce (CUBICSPLINE, tangents the
// exact derivatives), the spine leans with the sway (LINEAR), the head nods (STEP).
std::vector<ChannelKeys> DanceChannels(const HumanoidCharacter& reference) {
  constexpr int kIntervals = 8;
  constexpr double kDuration_s = 2.0;
  const Vector3d z = Vector3d::UnitZ(), x = Vector3d::UnitX();
  ChannelKeys left_arm{kLeftShoulder, "rotation", "CUBICSPLINE", {}, {}};
  ChannelKeys right_arm{kRightShoulder, "rotation", "CUBICSPLINE", {}, {}};
  ChannelKeys hips{kHips, "translation", "CUBICSPLINE", {}, {}};
  ChannelKeys spine{kSpine, "rotation", "LINEAR", {}, {}};
  ChannelKeys head{kHead, "rotation", "STEP", {}, {}};
  const Vector3d hips_rest = RestTranslation(reference, kHips);
  const std::array<double, kIntervals> nods_deg = {0, 12, 0, -6, 0, 12, 0, -6};
  for (int key = 0; key <= kIntervals; ++key) {
    const double time_s = kDuration_s * key / kIntervals;
    const double phase = 2 * kPi * time_s / kDuration_s;  // one sway per clip
    const double omega = 2 * kPi / kDuration_s;
    for (ChannelKeys* keys : {&left_arm, &right_arm, &hips, &spine, &head}) {
      keys->times_s.push_back(static_cast<float>(time_s));
    }
    // Arms: 45 + 20 sin(2 phase) degrees up, the right arm mirrored.
    const double arm_rad = (45 + 20 * std::sin(2 * phase)) * kRadiansPerDegree;
    const double arm_rate = 40 * omega * std::cos(2 * phase) * kRadiansPerDegree;
    for (int side = 0; side < 2; ++side) {
      const double sign = side == 0 ? 1.0 : -1.0;
      ChannelKeys& arm = side == 0 ? left_arm : right_arm;
      const Quaternion tangent = AxisAngleRate(z, sign * arm_rad, sign * arm_rate);
      Append(tangent, arm.values);
      Append(AxisAngle(z, sign * arm_rad), arm.values);
      Append(tangent, arm.values);
    }
    const Vector3d sway(0.04 * std::sin(phase), -0.015 * Bend(2 * time_s / kDuration_s), 0);
    const Vector3d sway_rate(0.04 * omega * std::cos(phase),
                             -0.015 * 0.5 * 2 * omega * std::sin(2 * phase), 0);
    Append(sway_rate, hips.values);
    Append(Vector3d(hips_rest + sway), hips.values);
    Append(sway_rate, hips.values);
    Append(AxisAngle(z, -8 * kRadiansPerDegree * std::sin(phase)), spine.values);
    Append(AxisAngle(x, nods_deg[key % kIntervals] * kRadiansPerDegree), head.values);
  }
  return {left_arm, right_arm, hips, spine, head};
}

// ------------------------------------------------------------------ text files

Json PointJson(const Vector3d& p) { return Json::array({p.x(), p.y(), p.z()}); }

bool Fail(std::string* error, const std::string& message) {
  if (error != nullptr) *error = message;
  return false;
}

// Writes beside the final path and renames, so the file is complete or absent.
// Moves a finished temporary file over path; on failure removes it.
bool RenameIntoPlace(const std::filesystem::path& temporary, const std::filesystem::path& path,
                     std::string* error) {
  std::error_code code;
  std::filesystem::rename(temporary, path, code);
  if (code) {
    std::filesystem::remove(temporary, code);
    return Fail(error,
                "humanoids: cannot rename '" + temporary.string() + "' to '" + path.string() + "'");
  }
  return true;
}

bool WriteAtomically(const std::filesystem::path& path, const std::string& bytes,
                     std::string* error) {
  const std::filesystem::path temporary = path.string() + ".partial";
  {
    std::ofstream file(temporary, std::ios::binary | std::ios::trunc);
    file.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    file.close();
    if (!file) {
      std::error_code ignored;
      std::filesystem::remove(temporary, ignored);
      return Fail(error, "humanoids: cannot write '" + temporary.string() +
                             "' (check that the folder is writable and has space)");
    }
  }
  return RenameIntoPlace(temporary, path, error);
}

bool WriteGltf(const tinygltf::Model& model, const std::filesystem::path& path,
               std::string* error) {
  const std::filesystem::path temporary = path.string() + ".partial";
  tinygltf::TinyGLTF writer;
  if (!writer.WriteGltfSceneToFile(&model, temporary.string(), /*embedImages=*/true,
                                   /*embedBuffers=*/true, /*prettyPrint=*/true,
                                   /*writeBinary=*/false)) {
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    return Fail(error, "humanoids: cannot write '" + temporary.string() +
                           "' (tinygltf could not open it; check that the folder is writable)");
  }
  return RenameIntoPlace(temporary, path, error);
}

bool CheckCellSize(const char* which, double cell_size_m, std::string* error) {
  if (cell_size_m >= kMinCellSize_m && cell_size_m <= kMaxCellSize_m) return true;
  return Fail(error, std::string("humanoids: the ") + which + " cell size is " +
                         std::to_string(cell_size_m) + " m; use a value from " +
                         std::to_string(kMinCellSize_m) + " to " + std::to_string(kMaxCellSize_m) +
                         " m");
}

}  // namespace

tinygltf::Model MakeHumanoidModel(const HumanoidCharacter& reference) {
  tinygltf::Model model;
  model.asset.version = "2.0";
  model.asset.generator = "rigcook procedural humanoid";
  BufferWriter buffer(model);
  AddNodesAndSkin(reference, buffer, model);
  AddMesh(reference, buffer, model);
  AddAnimation("walk", WalkChannels(reference), 0, buffer, model);
  AddAnimation("dance", DanceChannels(reference), 0, buffer, model);
  return model;
}

// One landmark or loop per line, in the order of SPEC.md's example.
std::string HumanoidLandmarksJson(const HumanoidCharacter& character) {
  std::string text = "{\n  \"landmarks\": [\n";
  for (size_t i = 0; i < character.landmarks.size(); ++i) {
    const Landmark& landmark = character.landmarks[i];
    const Json entry = {{"name", landmark.name}, {"position", PointJson(landmark.position_m)}};
    text += "    " + entry.dump() + (i + 1 < character.landmarks.size() ? ",\n" : "\n");
  }
  text += "  ],\n  \"cuts\": [\n";
  const std::vector<std::vector<std::string>>& cuts = HumanoidCuts();
  for (size_t i = 0; i < cuts.size(); ++i) {
    text += "    " + Json(cuts[i]).dump() + (i + 1 < cuts.size() ? ",\n" : "\n");
  }
  return text + "  ]\n}\n";
}

std::string HumanoidObjText(const HumanoidCharacter& character) {
  const SurfaceMesh& mesh = character.mesh;
  std::string text = "# rigcook procedural humanoid '" + character.map_name +
                     "': metres, Y up, facing +Z, counter-clockwise faces.\n";
  text += "# " + std::to_string(mesh.V.rows()) + " vertices, " + std::to_string(mesh.F.rows()) +
          " triangles; ground truth in the matching .truth.json.\n";
  char line[160];
  for (Eigen::Index v = 0; v < mesh.V.rows(); ++v) {
    std::snprintf(line, sizeof(line), "v %.7f %.7f %.7f\n", mesh.V(v, 0), mesh.V(v, 1),
                  mesh.V(v, 2));
    text += line;
  }
  for (Eigen::Index v = 0; v < mesh.N.rows(); ++v) {
    std::snprintf(line, sizeof(line), "vn %.7f %.7f %.7f\n", mesh.N(v, 0), mesh.N(v, 1),
                  mesh.N(v, 2));
    text += line;
  }
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    const int a = mesh.F(f, 0) + 1, b = mesh.F(f, 1) + 1, c = mesh.F(f, 2) + 1;
    std::snprintf(line, sizeof(line), "f %d//%d %d//%d %d//%d\n", a, a, b, b, c, c);
    text += line;
  }
  return text;
}

std::string HumanoidTruthJson(const HumanoidCharacter& character) {
  Json joints = Json::object();
  for (int joint = 0; joint < kHumanoidJointCount; ++joint) {
    joints[HumanoidJointNames()[static_cast<size_t>(joint)]] =
        PointJson(character.joint_positions_m.row(joint).transpose());
  }
  Json weights = Json::array();
  for (const SkinWeights& influences : character.vertex_weights) {
    Json row = Json::array();
    for (const JointWeight& influence : influences)
      row.push_back({influence.joint, influence.weight});
    weights.push_back(std::move(row));
  }
  const Json file = {{"map", character.map_name},
                     {"height_m", character.height_m},
                     {"cell_size_m", character.meshing.cell_size_m},
                     {"grid_offset_m", PointJson(character.meshing.grid_offset_m)},
                     {"joint_names", HumanoidJointNames()},
                     {"joint_parents", HumanoidJointParents()},
                     {"joints", joints},
                     {"vertex_weights", weights}};
  return file.dump() + "\n";
}

bool WriteHumanoidFiles(const HumanoidFilesOptions& options, const std::string& out_dir,
                        std::string* error) {
  if (!CheckCellSize("reference", options.reference_meshing.cell_size_m, error) ||
      !CheckCellSize("variant", options.variant_meshing.cell_size_m, error)) {
    return false;
  }
  std::vector<BodyWarp> warps;
  for (const std::string& name : options.variants) {
    std::optional<BodyWarp> warp = MakeBodyWarp(name);
    if (!warp) {
      std::string known;
      for (const std::string& preset : BodyWarpNames())
        known += (known.empty() ? "" : ", ") + preset;
      return Fail(error, "humanoids: unknown variant '" + name + "'; the presets are " + known);
    }
    warps.push_back(std::move(*warp));
  }
  const std::filesystem::path folder(out_dir);
  std::error_code code;
  std::filesystem::create_directories(folder, code);
  if (code || !std::filesystem::is_directory(folder)) {
    return Fail(error, "humanoids: cannot create the output folder '" + out_dir + "'");
  }
  if (options.write_reference) {
    const HumanoidCharacter reference = MakeHumanoidReference(options.reference_meshing);
    if (!WriteGltf(MakeHumanoidModel(reference), folder / "reference.gltf", error) ||
        !WriteAtomically(folder / "reference.landmarks.json", HumanoidLandmarksJson(reference),
                         error)) {
      return false;
    }
  }
  for (const BodyWarp& warp : warps) {
    const HumanoidCharacter variant = MakeHumanoidVariant(warp, options.variant_meshing);
    if (!WriteAtomically(folder / (warp.name + ".obj"), HumanoidObjText(variant), error) ||
        !WriteAtomically(folder / (warp.name + ".landmarks.json"), HumanoidLandmarksJson(variant),
                         error) ||
        !WriteAtomically(folder / (warp.name + ".truth.json"), HumanoidTruthJson(variant), error)) {
      return false;
    }
  }
  return true;
}

}  // namespace rigcook::procedural
