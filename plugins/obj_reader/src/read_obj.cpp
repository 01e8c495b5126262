// The OBJ reader: file bytes -> tinyobjloader's callback parser -> checked,
// triangulated, welded primitives. read_obj.h states the contract.
//
// tinyobjloader's LoadObj tells usemtl groups apart only by the material ids of a
// loaded .mtl file: without one every face gets material -1 and the groups merge.
// Its callback parser passes on each usemtl name instead, along with every v, vt,
// vn and f line in file order, and opens no file when given no material reader.
// So the file is parsed with that, and the index resolution (OBJ counts from 1,
// negative indices count back), the checks, the triangulation and the welding are
// done here. Cost: one pass over the bytes, then O(corners) time and memory.
#include "read_obj.h"

#include <tiny_obj_loader.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <istream>
#include <map>
#include <nlohmann/json.hpp>
#include <streambuf>
#include <unordered_map>
#include <utility>
#include <vector>

#include "rigcook/file_io.h"
#include "rigcook/mesh_repair.h"

namespace rigcook::obj {
namespace {

constexpr const char* kMaxInputBytesOption = "max_input_bytes";
constexpr int64_t kAbsent = -1;  // the index of a corner's missing vt or vn
// A triangle whose corner angle at its first vertex has a sine below this has no
// usable area: its positions are collinear to within float precision.
constexpr double kMinimumCornerSine = 1e-6;

using Double3 = std::array<double, 3>;

// ---- Options and file bytes ----

StatusOr<uint64_t> MaxInputBytes(const plugin::Options& options) {
  const auto it = options.find(kMaxInputBytesOption);
  if (it == options.end()) return kDefaultMaxInputBytes;
  const std::string& text = it->second;
  char* end = nullptr;
  errno = 0;
  const unsigned long long value = std::strtoull(text.c_str(), &end, 10);
  const bool starts_with_digit = !text.empty() && text[0] >= '0' && text[0] <= '9';
  if (!starts_with_digit || *end != '\0' || errno != 0 || value == 0) {
    return InvalidArgument(std::string("option ") + kMaxInputBytesOption + " = '" + text +
                           "': expected a whole number of bytes, at least 1");
  }
  return static_cast<uint64_t>(value);
}

// The file's bytes; one over the limit is refused before anything is allocated.
StatusOr<std::vector<uint8_t>> ReadBytes(const std::string& path, uint64_t max_bytes) {
  StatusOr<std::vector<uint8_t>> bytes = ReadFileBytes(path, max_bytes);
  // ReadFileBytes gives InvalidInput for exactly one reason: the size limit.
  if (bytes.status().code() == StatusCode::kInvalidInput) {
    return Status(StatusCode::kInvalidInput, bytes.status().message() + "; raise option " +
                                                 kMaxInputBytesOption + " to read it");
  }
  return bytes;
}

// An input stream over bytes that the caller keeps alive, so that a large file is
// parsed where it lies rather than copied into a string stream.
class MemoryBuffer : public std::streambuf {
 public:
  explicit MemoryBuffer(std::vector<uint8_t>& bytes) {
    char* begin = reinterpret_cast<char*>(bytes.data());
    setg(begin, begin, begin + bytes.size());
  }
};

// ---- Parsing ----

// One face corner: 0-based indices into the file's v, vt and vn lists. A positive
// OBJ index may still point past the end of the file; that is checked once the
// whole file is read.
struct Corner {
  int64_t position = 0;
  int64_t texcoord = kAbsent;
  int64_t normal = kAbsent;

  bool operator==(const Corner& other) const {
    return position == other.position && texcoord == other.texcoord && normal == other.normal;
  }
};

// Everything the parser passes on, in file order.
struct ObjContent {
  std::vector<Float3> positions;        // P
  std::vector<Float3> normals;          // N, as stored
  std::vector<Float2> texcoords;        // C, as stored (u, v)
  std::vector<Corner> corners;          // the corners of every face, face after face
  std::vector<size_t> face_ends;        // F; face f owns corners [face_ends[f - 1], face_ends[f])
  std::vector<int32_t> face_materials;  // F; into material_names, -1 for none
  std::vector<std::string> material_names;  // usemtl names, in order of first appearance
};

// The parser's state between callbacks. A callback cannot stop the parse, so the
// first problem is kept and everything after it is ignored.
struct ParseState {
  explicit ParseState(const std::string& file) : path(file) {}

  const std::string& path;
  ObjContent content;
  std::map<std::string, int32_t> material_ids;  // name -> index into material_names
  int32_t current_material = -1;
  Status error;
};

ParseState& StateOf(void* user_data) { return *static_cast<ParseState*>(user_data); }

// "vertex 3" for index 2: OBJ numbers its elements from 1.
std::string Numbered(const char* kind, size_t index) {
  return std::string(kind) + " " + std::to_string(index + 1);
}

void Fail(ParseState& state, const std::string& object, const std::string& what) {
  if (state.error.ok()) state.error = InvalidInput(state.path, object, what);
}

template <size_t N>
bool AllFinite(const std::array<float, N>& values) {
  return std::all_of(values.begin(), values.end(),
                     [](float value) { return std::isfinite(value); });
}

void OnVertex(void* user_data, tinyobj::real_t x, tinyobj::real_t y, tinyobj::real_t z,
              tinyobj::real_t /*w*/) {
  ParseState& state = StateOf(user_data);
  if (!state.error.ok()) return;
  const Float3 position = {x, y, z};
  if (!AllFinite(position)) {
    Fail(state, Numbered("vertex", state.content.positions.size()), "position is not finite");
    return;
  }
  state.content.positions.push_back(position);
}

void OnNormal(void* user_data, tinyobj::real_t x, tinyobj::real_t y, tinyobj::real_t z) {
  ParseState& state = StateOf(user_data);
  if (!state.error.ok()) return;
  const Float3 normal = {x, y, z};
  if (!AllFinite(normal)) {
    Fail(state, Numbered("normal", state.content.normals.size()), "is not finite");
    return;
  }
  state.content.normals.push_back(normal);
}

void OnTexcoord(void* user_data, tinyobj::real_t u, tinyobj::real_t v, tinyobj::real_t /*w*/) {
  ParseState& state = StateOf(user_data);
  if (!state.error.ok()) return;
  const Float2 texcoord = {u, v};
  if (!AllFinite(texcoord)) {
    Fail(state, Numbered("texture coordinate", state.content.texcoords.size()), "is not finite");
    return;
  }
  state.content.texcoords.push_back(texcoord);
}

// OBJ indices count from 1; negative ones count back from the last element read
// so far. Returns the 0-based index: negative when it reaches before the first.
int64_t Resolve(int index, size_t count_so_far) {
  return index > 0 ? int64_t{index} - 1 : static_cast<int64_t>(count_so_far) + index;
}

void OnFace(void* user_data, tinyobj::index_t* indices, int count) {
  ParseState& state = StateOf(user_data);
  if (!state.error.ok()) return;
  ObjContent& content = state.content;
  const size_t face = content.face_materials.size();
  // Resolves one index of a corner; false (with the error kept) when it reaches
  // before the first element. The parser passes 0 for a missing vt or vn.
  auto resolve = [&](int index, size_t count_so_far, const char* kind, int64_t& resolved) {
    if (index == 0) return true;
    resolved = Resolve(index, count_so_far);
    if (resolved >= 0) return true;
    Fail(state, Numbered("face", face),
         std::string(kind) + " index " + std::to_string(index) + " reaches before the first " +
             kind + " (" + std::to_string(count_so_far) + " precede it)");
    return false;
  };
  for (int i = 0; i < count; ++i) {
    const tinyobj::index_t& index = indices[i];
    if (index.vertex_index == 0) {
      Fail(state, Numbered("face", face), "vertex index 0 is invalid (OBJ counts from 1)");
      return;
    }
    Corner corner;
    if (!resolve(index.vertex_index, content.positions.size(), "vertex", corner.position) ||
        !resolve(index.texcoord_index, content.texcoords.size(), "texture coordinate",
                 corner.texcoord) ||
        !resolve(index.normal_index, content.normals.size(), "normal", corner.normal)) {
      return;
    }
    content.corners.push_back(corner);
  }
  content.face_ends.push_back(content.corners.size());
  content.face_materials.push_back(state.current_material);
}

// A usemtl line without a name returns to "no material".
void OnUseMaterial(void* user_data, const char* name, int /*material_id*/) {
  ParseState& state = StateOf(user_data);
  std::string trimmed = name;
  trimmed.erase(0, trimmed.find_first_not_of(" \t"));
  trimmed.erase(trimmed.find_last_not_of(" \t") + 1);
  if (trimmed.empty()) {
    state.current_material = -1;
    return;
  }
  const auto [it, inserted] = state.material_ids.try_emplace(
      trimmed, static_cast<int32_t>(state.content.material_names.size()));
  if (inserted) state.content.material_names.push_back(trimmed);
  state.current_material = it->second;
}

// Positive indices past the end of the file, which only the whole file can tell.
Status CheckIndexRanges(const std::string& path, const ObjContent& content) {
  size_t face = 0;
  for (size_t c = 0; c < content.corners.size(); ++c) {
    while (c >= content.face_ends[face]) ++face;
    const Corner& corner = content.corners[c];
    auto check = [&](int64_t index, size_t count, const char* kind, const char* plural) {
      if (index < static_cast<int64_t>(count)) return Status::Ok();
      return InvalidInput(path, Numbered("face", face),
                          std::string(kind) + " index " + std::to_string(index + 1) +
                              " is out of range (the file has " + std::to_string(count) + " " +
                              (count == 1 ? kind : plural) + ")");
    };
    RIGCOOK_RETURN_IF_ERROR(check(corner.position, content.positions.size(), "vertex", "vertices"));
    RIGCOOK_RETURN_IF_ERROR(check(corner.texcoord, content.texcoords.size(), "texture coordinate",
                                  "texture coordinates"));
    RIGCOOK_RETURN_IF_ERROR(check(corner.normal, content.normals.size(), "normal", "normals"));
  }
  return Status::Ok();
}

// Replaces line breaks in a parser message so that it fits on one line.
std::string OneLine(std::string text) {
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
  std::replace(text.begin(), text.end(), '\n', ' ');
  std::replace(text.begin(), text.end(), '\r', ' ');
  return text;
}

// bytes is only read; it is not const because std::streambuf takes char*.
StatusOr<ObjContent> Parse(const std::string& path, std::vector<uint8_t>& bytes) {
  ParseState state(path);
  tinyobj::callback_t callbacks;
  callbacks.vertex_cb = OnVertex;
  callbacks.normal_cb = OnNormal;
  callbacks.texcoord_cb = OnTexcoord;
  callbacks.index_cb = OnFace;
  callbacks.usemtl_cb = OnUseMaterial;
  MemoryBuffer buffer(bytes);
  std::istream stream(&buffer);
  std::string parser_error;
  // No material reader: mtllib lines are skipped, so no other file is opened.
  const bool parsed =
      tinyobj::LoadObjWithCallback(stream, callbacks, &state, nullptr, nullptr, &parser_error);
  if (!parsed || !parser_error.empty()) {
    return InvalidInput(
        path, "",
        "tinyobjloader: " + (parser_error.empty() ? "cannot parse" : OneLine(parser_error)));
  }
  RIGCOOK_RETURN_IF_ERROR(state.error);
  RIGCOOK_RETURN_IF_ERROR(CheckIndexRanges(path, state.content));
  return std::move(state.content);
}

// ---- Building the primitives ----

Double3 Difference(const Float3& a, const Float3& b) {
  return {double{a[0]} - b[0], double{a[1]} - b[1], double{a[2]} - b[2]};
}
Double3 Cross(const Double3& a, const Double3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double Length(const Double3& a) { return std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]); }
Float3 ToUnitFloat3(const Double3& a, double length) {
  return {static_cast<float>(a[0] / length), static_cast<float>(a[1] / length),
          static_cast<float>(a[2] / length)};
}

// Twice the area of triangle (a, b, c), along its counter-clockwise normal.
Double3 AreaVector(const Float3& a, const Float3& b, const Float3& c) {
  return Cross(Difference(b, a), Difference(c, a));
}

bool IsDegenerate(const ObjContent& content, const Corner& a, const Corner& b, const Corner& c) {
  if (a.position == b.position || b.position == c.position || a.position == c.position) return true;
  const Float3& pa = content.positions[a.position];
  const Float3& pb = content.positions[b.position];
  const Float3& pc = content.positions[c.position];
  const double edge_product = Length(Difference(pb, pa)) * Length(Difference(pc, pa));
  return !(Length(AreaVector(pa, pb, pc)) > kMinimumCornerSine * edge_product);
}

// The faces of each material, in order of first use; faces without a material
// form a group of their own. material indexes ObjContent::material_names.
struct FaceGroup {
  int32_t material = -1;
  std::vector<size_t> faces;
};

std::vector<FaceGroup> GroupFacesByMaterial(const ObjContent& content) {
  std::vector<FaceGroup> groups;
  std::map<int32_t, size_t> group_of_material;
  for (size_t face = 0; face < content.face_materials.size(); ++face) {
    const int32_t material = content.face_materials[face];
    const auto [it, inserted] = group_of_material.try_emplace(material, groups.size());
    if (inserted) groups.push_back(FaceGroup{material, {}});
    groups[it->second].faces.push_back(face);
  }
  return groups;
}

// Fan-triangulates faces from their first corner. corners: 3T, triangle after
// triangle. Degenerate triangles, and faces of fewer than 3 corners, are left out
// and counted in dropped_count.
void Triangulate(const ObjContent& content, const std::vector<size_t>& faces,
                 std::vector<Corner>& corners, size_t& dropped_count) {
  for (size_t face : faces) {
    const size_t begin = face == 0 ? 0 : content.face_ends[face - 1];
    const size_t end = content.face_ends[face];
    if (end - begin < 3) ++dropped_count;
    for (size_t c = begin + 1; c + 1 < end; ++c) {
      const Corner& first = content.corners[begin];
      const Corner& second = content.corners[c];
      const Corner& third = content.corners[c + 1];
      if (IsDegenerate(content, first, second, third)) {
        ++dropped_count;
        continue;
      }
      corners.insert(corners.end(), {first, second, third});
    }
  }
}

struct CornerHash {
  size_t operator()(const Corner& corner) const {
    constexpr uint64_t kMultiplier = 0x9E3779B97F4A7C15ull;
    uint64_t hash = static_cast<uint64_t>(corner.position);
    hash = (hash * kMultiplier) ^ static_cast<uint64_t>(corner.texcoord);
    hash = (hash * kMultiplier) ^ static_cast<uint64_t>(corner.normal);
    return static_cast<size_t>(hash ^ (hash >> 29));
  }
};

bool HasUsableNormal(const ObjContent& content, const Corner& corner) {
  if (corner.normal == kAbsent) return false;
  const Float3& normal = content.normals[corner.normal];
  return Length({normal[0], normal[1], normal[2]}) > 0.0;
}

// Welds corners (3T) into a primitive: one vertex per distinct corner, in order of
// first occurrence. TEXCOORD_0 and NORMAL are filled when every corner has a vt
// (or a non-zero vn); otherwise that index is left out of the corner, and a
// missing NORMAL is for the caller to compute. Needs corners.size() < 2^32.
Primitive Weld(const ObjContent& content, const std::vector<Corner>& corners, int32_t material) {
  const bool keep_texcoords = std::all_of(corners.begin(), corners.end(), [](const Corner& corner) {
    return corner.texcoord != kAbsent;
  });
  const bool keep_normals = std::all_of(corners.begin(), corners.end(), [&](const Corner& corner) {
    return HasUsableNormal(content, corner);
  });
  Primitive primitive;
  primitive.material = material;
  primitive.indices.reserve(corners.size());
  std::unordered_map<Corner, uint32_t, CornerHash> vertex_of_corner;
  for (Corner corner : corners) {
    if (!keep_texcoords) corner.texcoord = kAbsent;
    if (!keep_normals) corner.normal = kAbsent;
    const auto [it, inserted] =
        vertex_of_corner.try_emplace(corner, static_cast<uint32_t>(primitive.positions.size()));
    if (inserted) {
      primitive.positions.push_back(content.positions[corner.position]);
      if (keep_texcoords) {
        const Float2& uv = content.texcoords[corner.texcoord];
        primitive.texcoords.push_back({uv[0], 1.0f - uv[1]});
      }
      if (keep_normals) {
        const Float3& normal = content.normals[corner.normal];
        const Double3 direction = {normal[0], normal[1], normal[2]};
        primitive.normals.push_back(ToUnitFloat3(direction, Length(direction)));
      }
    }
    primitive.indices.push_back(it->second);
  }
  return primitive;
}

Material MaterialNamed(const std::string& name) {
  const nlohmann::json object = {{"name", name}};
  // Replacing invalid UTF-8 keeps a hostile name from making dump() throw.
  return Material{name, object.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace)};
}

// What building the mesh left out or made up, for the warnings.
struct BuildCounts {
  size_t dropped_triangles = 0;
  size_t unreferenced_vertices = 0;
  size_t primitives_with_computed_normals = 0;
};

// Fills mesh.primitives and scene.materials, one of each per material in use.
Status BuildMesh(const std::string& path, const ObjContent& content, Mesh& mesh, Scene& scene,
                 BuildCounts& counts) {
  std::vector<bool> referenced(content.positions.size(), false);
  for (const FaceGroup& group : GroupFacesByMaterial(content)) {
    std::vector<Corner> corners;
    Triangulate(content, group.faces, corners, counts.dropped_triangles);
    if (corners.empty()) continue;
    const std::string material_name =
        group.material == -1 ? "" : content.material_names[group.material];
    if (corners.size() > UINT32_MAX) {
      return InvalidInput(path,
                          group.material == -1 ? "faces without usemtl" : "usemtl " + material_name,
                          "has 2^32 or more triangle corners, more than a primitive can index");
    }
    int32_t material = -1;
    if (group.material != -1) {
      material = static_cast<int32_t>(scene.materials.size());
      scene.materials.push_back(MaterialNamed(material_name));
    }
    Primitive primitive = Weld(content, corners, material);
    if (primitive.normals.empty()) {
      primitive.normals = ComputeVertexNormals(primitive.positions, primitive.indices);
      ++counts.primitives_with_computed_normals;
    }
    for (const Corner& corner : corners) referenced[corner.position] = true;
    mesh.primitives.push_back(std::move(primitive));
  }
  counts.unreferenced_vertices =
      static_cast<size_t>(std::count(referenced.begin(), referenced.end(), false));
  if (mesh.primitives.empty()) {
    return InvalidInput(path, "",
                        counts.dropped_triangles == 0
                            ? "has no faces"
                            : "has no faces: its " + std::to_string(counts.dropped_triangles) +
                                  " triangle(s) are all degenerate");
  }
  return Status::Ok();
}

void WarnAbout(const BuildCounts& counts, const std::string& path, plugin::Host& host) {
  if (counts.dropped_triangles > 0) {
    host.Warn(path, "triangles",
              "dropped " + std::to_string(counts.dropped_triangles) +
                  " degenerate triangle(s): a repeated vertex, no area, or a face of fewer than "
                  "3 corners");
  }
  if (counts.unreferenced_vertices > 0) {
    host.Warn(path, "vertices",
              std::to_string(counts.unreferenced_vertices) +
                  " vertex(es) used by no triangle were left out");
  }
  if (counts.primitives_with_computed_normals > 0) {
    host.Warn(path, "normals",
              "computed area-weighted vertex normals for " +
                  std::to_string(counts.primitives_with_computed_normals) +
                  " primitive(s): not every face corner has a non-zero vn");
  }
}

}  // namespace

StatusOr<Scene> ReadObj(const std::string& path, const plugin::Options& options,
                        plugin::Host& host) {
  RIGCOOK_ASSIGN_OR_RETURN(const uint64_t max_bytes, MaxInputBytes(options));
  RIGCOOK_ASSIGN_OR_RETURN(std::vector<uint8_t> bytes, ReadBytes(path, max_bytes));
  RIGCOOK_ASSIGN_OR_RETURN(const ObjContent content, Parse(path, bytes));

  const std::string name = std::filesystem::path(path).stem().string();
  Scene scene;
  Mesh mesh;
  mesh.name = name;
  BuildCounts counts;
  RIGCOOK_RETURN_IF_ERROR(BuildMesh(path, content, mesh, scene, counts));
  WarnAbout(counts, path, host);

  Node node;
  node.name = name;
  node.mesh = 0;
  scene.nodes.push_back(std::move(node));
  scene.roots = {0};
  scene.meshes.push_back(std::move(mesh));
  scene.source.path = path;
  scene.source.format = "OBJ";
  scene.source.file_bytes = bytes.size();
  scene.source.draco_compressed = false;
  RIGCOOK_RETURN_IF_ERROR(scene.Validate());
  return scene;
}

}  // namespace rigcook::obj
