// Messy but valid targets cook, each with a warning naming what was repaired;
// broken ones are refused with a clear error and leave no output.
#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "rigcook/procedural/humanoid.h"
#include "support/humanoid_files.h"
#include "support/test_support.h"

namespace rigcook::clone {
namespace {

const std::string& Assets() {
  procedural::HumanoidFilesOptions files;
  files.reference_meshing.cell_size_m = 0.04;
  files.variant_meshing.cell_size_m = 0.035;
  files.variants = {"heavy"};
  return testing::HumanoidFiles("messy_assets", files);
}

// The heavy variant's OBJ with lines appended; new vertices get indices after
// the existing ones (1-based), each with an up normal.
struct ObjEditor {
  std::string text;
  int vertices = 0, normals = 0;

  ObjEditor() : text(testing::ReadFileBytes(Assets() + "/heavy.obj")) {
    std::istringstream lines(text);
    for (std::string line; std::getline(lines, line);) {
      if (line.rfind("v ", 0) == 0) ++vertices;
      if (line.rfind("vn ", 0) == 0) ++normals;
    }
  }
  int AddVertex(double x, double y, double z) {
    text += "v " + std::to_string(x) + " " + std::to_string(y) + " " + std::to_string(z) + "\nvn 0 1 0\n";
    ++normals;
    return ++vertices;
  }
  void AddFace(int a, int b, int c) {
    // Normals of old vertices have their own indices; new ones pair with theirs.
    text += "f " + std::to_string(a) + " " + std::to_string(b) + " " + std::to_string(c) + "\n";
  }
  std::string FirstFace() const {
    const size_t at = text.find("\nf ");
    return text.substr(at + 1, text.find('\n', at + 1) - at);
  }
};

testing::CommandResult Clone(const std::string& target, const std::string& output) {
  return testing::RunCli("clone --reference " + testing::ShellQuote(Assets() + "/reference.gltf") + " --target " +
                         testing::ShellQuote(target) + " --target-landmarks " +
                         testing::ShellQuote(Assets() + "/heavy.landmarks.json") + " --out " + testing::ShellQuote(output));
}

struct Messy {
  const char* name;
  void (*edit)(ObjEditor&);
  const char* warning;
};

const Messy kMessy[] = {
    {"unreferenced_vertices",
     [](ObjEditor& obj) {
       obj.AddVertex(3, 3, 3);
       obj.AddVertex(-3, 3, 3);
     },
     "used by no triangle"},
    {"degenerate_triangles",
     [](ObjEditor& obj) {
       const int a = obj.AddVertex(2, 0, 0), b = obj.AddVertex(2.1, 0, 0), c = obj.AddVertex(2.2, 0, 0);
       obj.AddFace(a, b, c);  // collinear: no area
       obj.AddFace(1, 1, 2);  // a repeated corner
     },
     "degenerate"},
    {"duplicate_faces", [](ObjEditor& obj) { obj.text += obj.FirstFace(); }, "duplicate"},
    {"several_parts",
     [](ObjEditor& obj) {
       // A small closed tetrahedron floating by the head: an eye.
       const int a = obj.AddVertex(0.02, 1.62, 0.2), b = obj.AddVertex(0.04, 1.62, 0.2);
       const int c = obj.AddVertex(0.03, 1.64, 0.2), d = obj.AddVertex(0.03, 1.63, 0.22);
       obj.AddFace(a, c, b);
       obj.AddFace(a, b, d);
       obj.AddFace(b, c, d);
       obj.AddFace(c, a, d);
     },
     "separate parts"},
    {"non_manifold_edge",
     [](ObjEditor& obj) {
       // A fin: a third face on the first face's first edge.
       std::istringstream face(obj.FirstFace().substr(2));
       std::string first, second;
       face >> first >> second;
       const int a = std::stoi(first.substr(0, first.find('/'))), b = std::stoi(second.substr(0, second.find('/')));
       obj.AddFace(a, b, obj.AddVertex(0.5, 0.9, 0.6));
     },
     "non-manifold"},
    {"pinched_vertex",
     [](ObjEditor& obj) {
       // Two faces around one vertex that share no edge taken out: the two
       // holes meet at that vertex, whose boundary passes through it twice.
       std::vector<std::pair<size_t, std::vector<int>>> faces;  // line start, corners
       for (size_t at = obj.text.find("\nf "); at != std::string::npos; at = obj.text.find("\nf ", at + 1)) {
         std::istringstream line(obj.text.substr(at + 3, obj.text.find('\n', at + 1) - at - 3));
         std::vector<int> corners;
         for (std::string corner; line >> corner;) corners.push_back(std::stoi(corner.substr(0, corner.find('/'))));
         faces.emplace_back(at + 1, corners);
       }
       const int pinch = faces.front().second.front();
       std::vector<size_t> around;
       for (size_t f = 0; f < faces.size(); ++f) {
         if (std::count(faces[f].second.begin(), faces[f].second.end(), pinch) > 0) around.push_back(f);
       }
       size_t second = 0;
       for (size_t k = 1; k < around.size() && second == 0; ++k) {
         int shared = 0;
         for (int c : faces[around[k]].second) shared += std::count(faces[around[0]].second.begin(), faces[around[0]].second.end(), c) > 0;
         if (shared == 1) second = around[k];
       }
       ASSERT_GT(second, 0u) << "no face around the vertex shares it alone";
       for (const size_t f : {second, around[0]}) {  // the later line first
         const size_t at = faces[f].first;
         obj.text.erase(at, obj.text.find('\n', at) - at + 1);
       }
     },
     "pinched"},
};

void PrintTo(const Messy& messy, std::ostream* out) { *out << messy.name; }

class MessyTarget : public ::testing::TestWithParam<Messy> {};

TEST_P(MessyTarget, CooksWithAWarning) {
  ObjEditor obj;
  GetParam().edit(obj);
  const std::string target = testing::ScratchPath(std::string(GetParam().name) + ".obj");
  testing::WriteFileBytes(target, obj.text);
  const std::string output = testing::OutputPath(std::string("messy_") + GetParam().name + ".glb");
  const testing::CommandResult result = Clone(target, output);
  ASSERT_EQ(result.exit_code, 0) << result.standard_error;
  EXPECT_TRUE(testing::FileExists(output));
  EXPECT_NE(result.standard_error.find(GetParam().warning), std::string::npos)
      << "expected a warning with '" << GetParam().warning << "': " << result.standard_error;
}

INSTANTIATE_TEST_SUITE_P(Corpus, MessyTarget, ::testing::ValuesIn(kMessy),
                         [](const ::testing::TestParamInfo<Messy>& param) { return std::string(param.param.name); });

TEST(BrokenTarget, ATargetWithNoFacesIsRefused) {
  const std::string target = testing::ScratchPath("no_faces.obj");
  testing::WriteFileBytes(target, "v 0 0 0\nv 1 0 0\nv 0 1 0\n");
  const std::string output = testing::ScratchPath("no_faces.glb");
  const testing::CommandResult result = Clone(target, output);
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_NE(result.standard_error.find("no_faces.obj"), std::string::npos) << result.standard_error;
  EXPECT_NE(result.standard_error.find("no faces"), std::string::npos) << result.standard_error;
  EXPECT_FALSE(testing::FileExists(output));
}

TEST(BrokenTarget, AnOutputFolderThatCannotBeWrittenIsAClearError) {
  // /proc takes no new files, not even from root (CI runs as root, for whom
  // permission bits would not stop the write).
  const testing::CommandResult result = Clone(Assets() + "/heavy.obj", "/proc/rigcook-output.glb");
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_NE(result.standard_error.find("/proc/rigcook-output.glb"), std::string::npos) << result.standard_error;
  EXPECT_FALSE(testing::FileExists("/proc/rigcook-output.glb"));
}

TEST(BrokenTarget, ACutLoopWhoseAnchorsCoincideIsAClearError) {
  // r_toe moved onto l_toe: the silhouette loop cannot separate front from back.
  std::string landmarks = testing::ReadFileBytes(Assets() + "/heavy.landmarks.json");
  const auto set = nlohmann::json::parse(landmarks);
  nlohmann::json edited = set;
  nlohmann::json l_toe;
  for (const auto& landmark : set["landmarks"]) {
    if (landmark["name"] == "l_toe") l_toe = landmark["position"];
  }
  for (auto& landmark : edited["landmarks"]) {
    if (landmark["name"] == "r_toe") landmark["position"] = l_toe;
  }
  const std::string path = testing::ScratchPath("coincident.landmarks.json");
  testing::WriteFileBytes(path, edited.dump());
  const std::string output = testing::ScratchPath("coincident.glb");
  const testing::CommandResult result = testing::RunCli(
      "clone --reference " + testing::ShellQuote(Assets() + "/reference.gltf") + " --target " +
      testing::ShellQuote(Assets() + "/heavy.obj") + " --target-landmarks " + testing::ShellQuote(path) + " --out " +
      testing::ShellQuote(output));
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_NE(result.standard_error.find("patch"), std::string::npos) << result.standard_error;
  EXPECT_NE(result.standard_error.find("disk"), std::string::npos) << result.standard_error;
  EXPECT_FALSE(testing::FileExists(output));
}

}  // namespace
}  // namespace rigcook::clone
