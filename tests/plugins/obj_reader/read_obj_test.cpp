// Tests of the OBJ reader's logic (rigcook_obj_reader_core) on small OBJ texts
// written to scratch files: triangulation, indices, attributes, materials,
// warnings, every error, and determinism.
#include "read_obj.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include "rigcook/plugin_abi.h"
#include "rigcook/scene.h"
#include "support/recording_host.h"
#include "support/test_support.h"

namespace rigcook::obj {
namespace {

using testing::RecordingHost;

// Writes text to a scratch file named file_name and reads it.
StatusOr<Scene> ReadText(const std::string& file_name, const std::string& text, plugin::Host& host,
                         const plugin::Options& options = {}) {
  const std::string path = testing::ScratchPath(file_name);
  testing::WriteFileBytes(path, text);
  return ReadObj(path, options, host);
}

StatusOr<Scene> ReadText(const std::string& file_name, const std::string& text) {
  plugin::Host silent(nullptr);
  return ReadText(file_name, text, silent);
}

// The scene's only primitive; fails the test when there is not exactly one.
const Primitive& OnlyPrimitive(const Scene& scene) {
  EXPECT_EQ(scene.meshes.size(), 1u);
  EXPECT_EQ(scene.meshes.at(0).primitives.size(), 1u);
  return scene.meshes.at(0).primitives.at(0);
}

::testing::AssertionResult FailsWith(const Status& status, StatusCode code,
                                     const std::vector<std::string>& fragments) {
  if (status.ok()) return ::testing::AssertionFailure() << "the read succeeded";
  if (status.code() != code) {
    return ::testing::AssertionFailure()
           << "code is " << StatusCodeName(status.code()) << ": " << status.message();
  }
  for (const std::string& fragment : fragments) {
    if (status.message().find(fragment) == std::string::npos) {
      return ::testing::AssertionFailure()
             << "message '" << status.message() << "' lacks '" << fragment << "'";
    }
  }
  return ::testing::AssertionSuccess();
}

bool Contains(const std::string& text, const std::string& fragment) {
  return text.find(fragment) != std::string::npos;
}

float Length(const Float3& v) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

constexpr char kQuad[] =
    "v 0 0 0\n"
    "v 1 0 0\n"
    "v 1 1 0\n"
    "v 0 1 0\n"
    "f 1 2 3 4\n";

TEST(ReadObj, QuadBecomesTwoTrianglesOnFourVertices) {
  const StatusOr<Scene> scene = ReadText("quad.obj", kQuad);
  ASSERT_TRUE(scene.ok()) << scene.status().message();
  const Primitive& quad = OnlyPrimitive(*scene);
  EXPECT_EQ(quad.positions, (std::vector<Float3>{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}}));
  EXPECT_EQ(quad.indices, (std::vector<uint32_t>{0, 1, 2, 0, 2, 3}));
  EXPECT_EQ(quad.normals, (std::vector<Float3>(4, Float3{0, 0, 1})));
  EXPECT_TRUE(quad.texcoords.empty());
  EXPECT_EQ(quad.material, -1);
  EXPECT_TRUE(scene->materials.empty());
}

TEST(ReadObj, SceneIsOneNodeNamedAfterTheFile) {
  const std::string path = testing::ScratchPath("crate.obj");
  testing::WriteFileBytes(path, kQuad);
  plugin::Host silent(nullptr);
  const StatusOr<Scene> scene = ReadObj(path, {}, silent);
  ASSERT_TRUE(scene.ok()) << scene.status().message();
  ASSERT_EQ(scene->nodes.size(), 1u);
  EXPECT_EQ(scene->nodes[0].name, "crate");
  EXPECT_EQ(scene->nodes[0].mesh, 0);
  EXPECT_EQ(scene->nodes[0].parent, -1);
  EXPECT_FALSE(scene->nodes[0].matrix.has_value());
  EXPECT_EQ(scene->roots, (std::vector<int32_t>{0}));
  ASSERT_EQ(scene->meshes.size(), 1u);
  EXPECT_EQ(scene->meshes[0].name, "crate");
  EXPECT_TRUE(scene->skins.empty());
  EXPECT_TRUE(scene->animations.empty());
  EXPECT_EQ(scene->source.path, path);
  EXPECT_EQ(scene->source.format, "OBJ");
  EXPECT_EQ(scene->source.file_bytes, std::string(kQuad).size());
  EXPECT_FALSE(scene->source.draco_compressed);
}

TEST(ReadObj, PolygonIsFanTriangulatedFromItsFirstCorner) {
  const StatusOr<Scene> scene = ReadText("pentagon.obj",
                                         "v 0 0 0\nv 2 0 0\nv 3 1 0\nv 1 2 0\nv -1 1 0\n"
                                         "f 1 2 3 4 5\n");
  ASSERT_TRUE(scene.ok()) << scene.status().message();
  EXPECT_EQ(OnlyPrimitive(*scene).indices, (std::vector<uint32_t>{0, 1, 2, 0, 2, 3, 0, 3, 4}));
}

TEST(ReadObj, NegativeIndicesCountBackFromTheLastVertexRead) {
  const StatusOr<Scene> scene = ReadText("relative.obj",
                                         "v 0 0 0\nv 1 0 0\nv 1 1 0\n"
                                         "f -3 -2 -1\n"
                                         "v 5 0 0\nv 6 0 0\nv 6 1 0\n"
                                         "f -3 -2 -1\n");
  ASSERT_TRUE(scene.ok()) << scene.status().message();
  const Primitive& primitive = OnlyPrimitive(*scene);
  EXPECT_EQ(
      primitive.positions,
      (std::vector<Float3>{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {5, 0, 0}, {6, 0, 0}, {6, 1, 0}}));
  EXPECT_EQ(primitive.indices, (std::vector<uint32_t>{0, 1, 2, 3, 4, 5}));
}

TEST(ReadObj, RelativeTexcoordAndNormalIndicesAreResolvedToo) {
  const StatusOr<Scene> scene = ReadText("relative_attributes.obj",
                                         "v 0 0 0\nv 1 0 0\nv 0 1 0\n"
                                         "vt 0.5 0.5\nvn 0 0 1\n"
                                         "f -3/-1/-1 -2/-1/-1 -1/-1/-1\n");
  ASSERT_TRUE(scene.ok()) << scene.status().message();
  const Primitive& primitive = OnlyPrimitive(*scene);
  EXPECT_EQ(primitive.texcoords, (std::vector<Float2>(3, Float2{0.5f, 0.5f})));
  EXPECT_EQ(primitive.normals, (std::vector<Float3>(3, Float3{0, 0, 1})));
}

TEST(ReadObj, IndicesMayReferToVerticesDefinedLater) {
  const StatusOr<Scene> scene = ReadText("forward.obj", "f 1 2 3\nv 0 0 0\nv 1 0 0\nv 0 1 0\n");
  ASSERT_TRUE(scene.ok()) << scene.status().message();
  EXPECT_EQ(OnlyPrimitive(*scene).vertex_count(), 3u);
}

TEST(ReadObj, TexcoordsAndNormalsAreUsedWithVFlipped) {
  RecordingHost recorder;
  const StatusOr<Scene> scene = ReadText("textured.obj",
                                         "v 0 0 0\nv 1 0 0\nv 0 1 0\n"
                                         "vt 0 0\nvt 1 0.25\nvt 0 1\n"
                                         "vn 0 0 2\n"
                                         "f 1/1/1 2/2/1 3/3/1\n",
                                         recorder.host());
  ASSERT_TRUE(scene.ok()) << scene.status().message();
  const Primitive& primitive = OnlyPrimitive(*scene);
  EXPECT_EQ(primitive.texcoords, (std::vector<Float2>{{0, 1}, {1, 0.75f}, {0, 0}}));
  EXPECT_EQ(primitive.normals, (std::vector<Float3>(3, Float3{0, 0, 1})));
  EXPECT_EQ(recorder.warning_count(), 0u);
}

TEST(ReadObj, TexcoordsAreLeftOutUnlessEveryCornerHasOne) {
  const StatusOr<Scene> scene = ReadText("partly_textured.obj",
                                         "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\n"
                                         "vt 0 0\nvt 1 0\nvt 0 1\n"
                                         "f 1/1 2/2 3/3\nf 2 4 3\n");
  ASSERT_TRUE(scene.ok()) << scene.status().message();
  const Primitive& primitive = OnlyPrimitive(*scene);
  EXPECT_TRUE(primitive.texcoords.empty());
  // Without texcoords, the shared corners 2 and 3 weld into one vertex each.
  EXPECT_EQ(primitive.vertex_count(), 4u);
}

TEST(ReadObj, EachDistinctCornerBecomesOneVertexInOrderOfFirstUse) {
  const StatusOr<Scene> scene = ReadText("seam.obj",
                                         "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\n"
                                         "vt 0 0\nvt 1 0\nvt 0 1\nvt 1 1\nvt 0.5 0.5\n"
                                         "f 1/1 2/2 3/3\n"
                                         "f 2/2 4/4 3/5\n");  // vertex 3 again, other vt: a seam
  ASSERT_TRUE(scene.ok()) << scene.status().message();
  const Primitive& primitive = OnlyPrimitive(*scene);
  EXPECT_EQ(primitive.positions,
            (std::vector<Float3>{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {0, 1, 0}}));
  EXPECT_EQ(primitive.indices, (std::vector<uint32_t>{0, 1, 2, 1, 3, 4}));
  EXPECT_EQ(primitive.texcoords[4], (Float2{0.5f, 0.5f}));
}

// A tetrahedron with counter-clockwise (outward) faces and no vn.
constexpr char kTetrahedron[] =
    "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n"
    "f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";

TEST(ReadObj, MissingNormalsAreComputedPointingOutward) {
  RecordingHost recorder;
  const StatusOr<Scene> scene = ReadText("tetrahedron.obj", kTetrahedron, recorder.host());
  ASSERT_TRUE(scene.ok()) << scene.status().message();
  const Primitive& primitive = OnlyPrimitive(*scene);
  ASSERT_EQ(primitive.normals.size(), 4u);
  const Float3 centroid = {0.25f, 0.25f, 0.25f};
  for (size_t v = 0; v < 4; ++v) {
    const Float3& normal = primitive.normals[v];
    const Float3& position = primitive.positions[v];
    EXPECT_NEAR(Length(normal), 1.0f, 1e-6f) << "vertex " << v;
    float outward = 0;
    for (int axis = 0; axis < 3; ++axis)
      outward += normal[axis] * (position[axis] - centroid[axis]);
    EXPECT_GT(outward, 0.0f) << "vertex " << v;
  }
  // The corner at the origin touches three equal axis-aligned faces.
  const float component = -1.0f / std::sqrt(3.0f);
  for (int axis = 0; axis < 3; ++axis) EXPECT_NEAR(primitive.normals[0][axis], component, 1e-6f);
  const std::vector<std::string> warnings = recorder.WarningsAbout("normals");
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_TRUE(Contains(warnings[0], "computed")) << warnings[0];
}

TEST(ReadObj, ZeroLengthNormalsAreReplacedByComputedOnes) {
  RecordingHost recorder;
  const StatusOr<Scene> scene = ReadText("zero_normal.obj",
                                         "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 0\n"
                                         "f 1//1 2//1 3//1\n",
                                         recorder.host());
  ASSERT_TRUE(scene.ok()) << scene.status().message();
  EXPECT_EQ(OnlyPrimitive(*scene).normals, (std::vector<Float3>(3, Float3{0, 0, 1})));
  EXPECT_EQ(recorder.WarningsAbout("normals").size(), 1u);
}

TEST(ReadObj, EachMaterialBecomesOnePrimitiveAndOneMaterialInOrderOfFirstUse) {
  const StatusOr<Scene> scene = ReadText("two_materials.obj",
                                         "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
                                         "usemtl red\nf 1 2 3\n"
                                         "usemtl blue\nf 1 3 4\n"
                                         "usemtl red\nf 1 3 4\n");
  ASSERT_TRUE(scene.ok()) << scene.status().message();
  ASSERT_EQ(scene->materials.size(), 2u);
  EXPECT_EQ(scene->materials[0].name, "red");
  EXPECT_EQ(scene->materials[0].json, R"({"name":"red"})");
  EXPECT_EQ(scene->materials[1].name, "blue");
  EXPECT_EQ(scene->materials[1].json, R"({"name":"blue"})");
  const std::vector<Primitive>& primitives = scene->meshes.at(0).primitives;
  ASSERT_EQ(primitives.size(), 2u);
  EXPECT_EQ(primitives[0].material, 0);
  EXPECT_EQ(primitives[0].triangle_count(), 2u);
  EXPECT_EQ(primitives[1].material, 1);
  EXPECT_EQ(primitives[1].triangle_count(), 1u);
}

TEST(ReadObj, FacesWithoutAMaterialFormTheirOwnPrimitive) {
  const StatusOr<Scene> scene = ReadText("some_material.obj",
                                         "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
                                         "f 1 2 3\nusemtl skin\nf 1 3 4\n");
  ASSERT_TRUE(scene.ok()) << scene.status().message();
  const std::vector<Primitive>& primitives = scene->meshes.at(0).primitives;
  ASSERT_EQ(primitives.size(), 2u);
  EXPECT_EQ(primitives[0].material, -1);
  EXPECT_EQ(primitives[1].material, 0);
  ASSERT_EQ(scene->materials.size(), 1u);
  EXPECT_EQ(scene->materials[0].name, "skin");
}

TEST(ReadObj, MaterialNamesAreEscapedInTheJson) {
  const StatusOr<Scene> scene = ReadText("escaped.obj",
                                         "v 0 0 0\nv 1 0 0\nv 0 1 0\n"
                                         "usemtl say \"hi\" \\ bye\nf 1 2 3\n");
  ASSERT_TRUE(scene.ok()) << scene.status().message();
  ASSERT_EQ(scene->materials.size(), 1u);
  EXPECT_EQ(scene->materials[0].name, "say \"hi\" \\ bye");
  EXPECT_EQ(scene->materials[0].json, R"({"name":"say \"hi\" \\ bye"})");
}

TEST(ReadObj, MaterialLibrariesAreNeverRead) {
  const std::string library = testing::ScratchPath("palette.mtl");
  testing::WriteFileBytes(library, "newmtl red\nKd 1 0 0\n");
  const StatusOr<Scene> scene = ReadText("with_library.obj",
                                         "mtllib palette.mtl\n"
                                         "v 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl red\nf 1 2 3\n");
  ASSERT_TRUE(scene.ok()) << scene.status().message();
  ASSERT_EQ(scene->materials.size(), 1u);
  EXPECT_EQ(scene->materials[0].json, R"({"name":"red"})");
}

TEST(ReadObj, DegenerateTrianglesAreDroppedWithOneWarning) {
  RecordingHost recorder;
  const StatusOr<Scene> scene = ReadText("degenerate.obj",
                                         std::string(kQuad) +
                                             "v 2 0 0\n"
                                             "f 1 1 2\n"  // a repeated vertex
                                             "f 1 2 5\n"  // collinear: no area
                                             "f 1 2\n",   // fewer than 3 corners
                                         recorder.host());
  ASSERT_TRUE(scene.ok()) << scene.status().message();
  EXPECT_EQ(OnlyPrimitive(*scene).triangle_count(), 2u);
  const std::vector<std::string> warnings = recorder.WarningsAbout("triangles");
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_TRUE(Contains(warnings[0], "dropped 3 degenerate")) << warnings[0];
}

TEST(ReadObj, UnreferencedVerticesAreLeftOutWithOneWarning) {
  RecordingHost recorder;
  const StatusOr<Scene> scene = ReadText("spare_vertices.obj",
                                         "v 0 0 0\nv 9 9 9\nv 1 0 0\nv 0 1 0\nv 8 8 8\n"
                                         "f 1 3 4\n",
                                         recorder.host());
  ASSERT_TRUE(scene.ok()) << scene.status().message();
  EXPECT_EQ(OnlyPrimitive(*scene).positions,
            (std::vector<Float3>{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}));
  const std::vector<std::string> warnings = recorder.WarningsAbout("vertices");
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_TRUE(Contains(warnings[0], "2 vertex")) << warnings[0];
}

TEST(ReadObj, WindowsLineEndingsAreRead) {
  const StatusOr<Scene> scene = ReadText("crlf.obj",
                                         "v 0 0 0\r\nv 1 0 0\r\nv 0 1 0\r\nusemtl red\r\n"
                                         "f 1 2 3\r\n");
  ASSERT_TRUE(scene.ok()) << scene.status().message();
  EXPECT_EQ(OnlyPrimitive(*scene).vertex_count(), 3u);
  ASSERT_EQ(scene->materials.size(), 1u);
  EXPECT_EQ(scene->materials[0].name, "red");
}

// A grid of quads with texcoords, two materials and a few vn, big enough for the
// welding's hash map to matter.
std::string GridText(int cells_per_side) {
  std::string text;
  const int side = cells_per_side + 1;
  for (int y = 0; y < side; ++y) {
    for (int x = 0; x < side; ++x) {
      text += "v " + std::to_string(x) + " " + std::to_string(y) + " " +
              std::to_string((x * y) % 3) + "\n";
      text += "vt " + std::to_string(x / double(cells_per_side)) + " " +
              std::to_string(y / double(cells_per_side)) + "\n";
    }
  }
  text += "vn 0 0 1\n";
  for (int y = 0; y < cells_per_side; ++y) {
    text += y % 2 == 0 ? "usemtl even\n" : "usemtl odd\n";
    for (int x = 0; x < cells_per_side; ++x) {
      const int corner = y * side + x + 1;
      const std::string normal = (x + y) % 5 == 0 ? "/1" : "";
      auto vertex = [&](int index) {
        return std::to_string(index) + "/" + std::to_string(index) + normal;
      };
      text += "f " + vertex(corner) + " " + vertex(corner + 1) + " " + vertex(corner + side + 1) +
              " " + vertex(corner + side) + "\n";
    }
  }
  return text;
}

TEST(ReadObj, ReadingTwiceGivesIdenticalArrays) {
  const std::string text = GridText(24);
  const StatusOr<Scene> first = ReadText("grid.obj", text);
  const StatusOr<Scene> second = ReadText("grid.obj", text);
  ASSERT_TRUE(first.ok()) << first.status().message();
  ASSERT_TRUE(second.ok()) << second.status().message();
  ASSERT_EQ(first->meshes.at(0).primitives.size(), 2u);
  ASSERT_EQ(second->meshes.at(0).primitives.size(), 2u);
  for (size_t p = 0; p < 2; ++p) {
    const Primitive& a = first->meshes[0].primitives[p];
    const Primitive& b = second->meshes[0].primitives[p];
    EXPECT_EQ(a.positions, b.positions);
    EXPECT_EQ(a.normals, b.normals);
    EXPECT_EQ(a.texcoords, b.texcoords);
    EXPECT_EQ(a.indices, b.indices);
    EXPECT_EQ(a.material, b.material);
    EXPECT_EQ(a.texcoords.size(), a.vertex_count());
    EXPECT_EQ(a.triangle_count(), 12u * 24u * 2u);
  }
  ASSERT_EQ(first->materials.size(), 2u);
  EXPECT_EQ(first->materials[0].json, second->materials[0].json);
  EXPECT_EQ(first->materials[1].json, second->materials[1].json);
}

// ---- Errors in the file's content: each names the file and the object. ----

struct BadContent {
  const char* name;  // of the test case and, with ".obj", of the file
  const char* text;
  std::vector<std::string> fragments;  // besides the file name
};

void PrintTo(const BadContent& bad, std::ostream* out) { *out << bad.name; }

class ReadObjBadContent : public ::testing::TestWithParam<BadContent> {};

TEST_P(ReadObjBadContent, IsInvalidInputNamingFileAndObject) {
  const BadContent& bad = GetParam();
  const std::string file_name = std::string(bad.name) + ".obj";
  const StatusOr<Scene> scene = ReadText(file_name, bad.text);
  std::vector<std::string> fragments = bad.fragments;
  fragments.push_back(file_name);
  EXPECT_TRUE(FailsWith(scene.status(), StatusCode::kInvalidInput, fragments));
}

constexpr char kTriangleVertices[] = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";

INSTANTIATE_TEST_SUITE_P(
    ReadObj, ReadObjBadContent,
    ::testing::Values(
        BadContent{"vertex_index_past_end",
                   "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 9\n",
                   {"face 2", "vertex index 9 is out of range", "3 vertices"}},
        BadContent{"relative_index_before_first",
                   "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -1 -2 -4\n",
                   {"face 1", "vertex index -4", "before the first vertex"}},
        BadContent{"texcoord_index_past_end",
                   "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1 2/1 3/2\n",
                   {"face 1", "texture coordinate index 2 is out of range"}},
        BadContent{"normal_index_past_end",
                   "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//2 3//1\n",
                   {"face 1", "normal index 2 is out of range"}},
        BadContent{"relative_normal_before_first",
                   "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1//-1 2//-1 3//-1\n",
                   {"face 1", "normal index -1", "before the first normal"}},
        BadContent{"zero_index",
                   "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n",
                   {"face 1", "vertex index 0 is invalid"}},
        BadContent{"unparsable_index",
                   "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 two 3\n",
                   {"face 1", "vertex index 0 is invalid"}},
        BadContent{"position_not_finite",
                   "v 0 0 0\nv 1e39 0 0\nv 0 1 0\nf 1 2 3\n",
                   {"vertex 2", "position is not finite"}},
        BadContent{"normal_not_finite",
                   "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nvn 0 -1e39 0\nf 1//1 2//2 3//1\n",
                   {"normal 2", "not finite"}},
        BadContent{"texcoord_not_finite",
                   "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 1e39 0\nf 1/1 2/1 3/1\n",
                   {"texture coordinate 1", "not finite"}},
        BadContent{"no_faces", kTriangleVertices, {"has no faces"}},
        BadContent{"empty", "", {"has no faces"}},
        BadContent{
            "lines_and_points_only", "v 0 0 0\nv 1 0 0\nv 0 1 0\nl 1 2\np 3\n", {"has no faces"}},
        BadContent{"all_degenerate",
                   "v 0 0 0\nv 1 1 1\nv 2 2 2\nf 1 2 3\nf 1 1 2\n",
                   {"has no faces", "2 triangle(s) are all degenerate"}},
        BadContent{"garbage",
                   "this is not an OBJ file\n\x01\x02\xff\xfe binary \x7f\n",
                   {"has no faces"}}),
    [](const ::testing::TestParamInfo<BadContent>& case_info) {
      return std::string(case_info.param.name);
    });

// ---- Errors in the file itself and in the options ----

TEST(ReadObj, MissingFileIsNotFoundNamingIt) {
  const std::string path = testing::ScratchPath("absent.obj");
  std::filesystem::remove(path);
  plugin::Host silent(nullptr);
  EXPECT_TRUE(
      FailsWith(ReadObj(path, {}, silent).status(), StatusCode::kNotFound, {path, "no such file"}));
}

TEST(ReadObj, DirectoryIsAnIoErrorNamingIt) {
  const std::string path = testing::ScratchPath("folder.obj");
  std::filesystem::create_directories(path);
  plugin::Host silent(nullptr);
  EXPECT_TRUE(FailsWith(ReadObj(path, {}, silent).status(), StatusCode::kIoError,
                        {path, "not a regular file"}));
}

TEST(ReadObj, FileOverTheSizeLimitIsRefusedNamingItsSize) {
  const std::string text = kQuad;
  plugin::Host silent(nullptr);
  const StatusOr<Scene> refused =
      ReadText("big.obj", text, silent, {{"max_input_bytes", std::to_string(text.size() - 1)}});
  EXPECT_TRUE(FailsWith(refused.status(), StatusCode::kInvalidInput,
                        {"big.obj", std::to_string(text.size()) + " bytes", "max_input_bytes"}));
  const StatusOr<Scene> accepted =
      ReadText("big.obj", text, silent, {{"max_input_bytes", std::to_string(text.size())}});
  EXPECT_TRUE(accepted.ok()) << accepted.status().message();
}

TEST(ReadObj, MalformedSizeLimitIsAnInvalidArgumentNamingTheOption) {
  plugin::Host silent(nullptr);
  for (const char* value : {"", "abc", "-5", "0", "12kB", "99999999999999999999999"}) {
    const StatusOr<Scene> scene = ReadText("quad.obj", kQuad, silent, {{"max_input_bytes", value}});
    EXPECT_TRUE(FailsWith(scene.status(), StatusCode::kInvalidArgument, {"max_input_bytes"}))
        << "value '" << value << "'";
  }
}

}  // namespace
}  // namespace rigcook::obj
