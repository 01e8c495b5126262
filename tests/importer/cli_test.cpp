// The rigcook command line on good and bad input: exit status, one clear error
// line, and no output left behind.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>

#include <nlohmann/json.hpp>

#include "support/gltf_builder.h"
#include "support/test_support.h"

namespace rigcook::testing {
namespace {

using nlohmann::json;

std::string WriteGltf(const std::string& name, const json& document) {
  const std::string path = ScratchPath(name);
  WriteFileBytes(path, document.dump());
  return path;
}

// Runs `rigcook convert input <scratch>/out.glb` and expects a clean failure
// whose single error line mentions every fragment.
void ExpectConvertFails(const std::string& input, const std::vector<std::string>& fragments,
                        const std::string& extra_arguments = "") {
  const std::string output = ScratchPath("out.glb");
  const CommandResult result =
      RunCli(extra_arguments + " convert " + ShellQuote(input) + " " + ShellQuote(output));
  EXPECT_EQ(result.exit_code, 1) << result.standard_error;
  EXPECT_FALSE(FileExists(output)) << "a failed convert left " << output;
  const std::string& error = result.standard_error;
  const size_t line = error.find("rigcook: error: ");
  ASSERT_NE(line, std::string::npos) << error;
  const std::string error_line = error.substr(line, error.find('\n', line) - line);
  for (const std::string& fragment : fragments) {
    EXPECT_NE(error_line.find(fragment), std::string::npos)
        << "error line lacks '" << fragment << "': " << error_line;
  }
}

TEST(Cli, ConvertsAValidFileAndInspectsIt) {
  const std::string input = WriteGltf("triangle.gltf", SingleTriangleGltf());
  const std::string output = OutputPath("triangle.glb");
  const CommandResult convert = RunCli("convert " + ShellQuote(input) + " " + ShellQuote(output));
  ASSERT_EQ(convert.exit_code, 0) << convert.standard_error;
  const CommandResult inspect = RunCli("inspect " + ShellQuote(output));
  ASSERT_EQ(inspect.exit_code, 0) << inspect.standard_error;
  EXPECT_NE(inspect.standard_output.find("Draco-compressed"), std::string::npos) << inspect.standard_output;
  EXPECT_NE(inspect.standard_output.find("1 triangles"), std::string::npos) << inspect.standard_output;
}

TEST(Cli, ConvertsWithoutDracoOnRequest) {
  const std::string input = WriteGltf("triangle.gltf", SingleTriangleGltf());
  const std::string output = OutputPath("triangle_uncompressed.glb");
  const CommandResult convert = RunCli("convert --compression none " + ShellQuote(input) + " " + ShellQuote(output));
  ASSERT_EQ(convert.exit_code, 0) << convert.standard_error;
  const CommandResult inspect = RunCli("inspect " + ShellQuote(output));
  ASSERT_EQ(inspect.exit_code, 0) << inspect.standard_error;
  EXPECT_NE(inspect.standard_output.find("not Draco-compressed"), std::string::npos) << inspect.standard_output;
  EXPECT_NE(inspect.standard_output.find("1 triangles"), std::string::npos) << inspect.standard_output;
  const std::string refused = ScratchPath("triangle_zip.glb");
  const CommandResult bad = RunCli("convert --compression zip " + ShellQuote(input) + " " + ShellQuote(refused));
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.standard_error.find("--compression"), std::string::npos) << bad.standard_error;
  EXPECT_FALSE(FileExists(refused));
}

// A host that has loaded Debian's libdraco globally (an engine linking Draco
// or Assimp) exports that library's own tinygltf: the glTF reader plugin must
// still call the tinygltf it was built with.
TEST(Cli, ReadsGltfWhenTheHostHasLoadedAnotherTinygltf) {
  const char* draco = "/usr/lib/x86_64-linux-gnu/libdraco.so.7";
  if (!std::filesystem::exists(draco)) GTEST_SKIP() << draco << " is absent: skipping";
  const std::string input = WriteGltf("preloaded.gltf", SingleTriangleGltf());
  const CommandResult inspect = RunProgram(
      "/usr/bin/env", ShellQuote("LD_PRELOAD=" + std::string(draco)) + " " + ShellQuote(CliPath()) + " inspect " + ShellQuote(input));
  EXPECT_EQ(inspect.exit_code, 0) << inspect.standard_error;
  EXPECT_NE(inspect.standard_output.find("1 triangles"), std::string::npos) << inspect.standard_output;
}

TEST(Cli, VersionHelpAndUsage) {
  EXPECT_NE(RunCli("--version").standard_output.find("rigcook "), std::string::npos);
  const CommandResult help = RunCli("--help");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.standard_output.find("convert"), std::string::npos);
  EXPECT_EQ(RunCli("convert only-one-argument.gltf").exit_code, 2);
  EXPECT_EQ(RunCli("no-such-command").exit_code, 2);
}

TEST(Cli, CloneRefusesMissingInputsAndLandmarks) {
  const std::string output = ScratchPath("clone.glb");
  const std::string reference = WriteGltf("ref.gltf", SingleTriangleGltf());
  // No landmarks files: rigcook would place them, but this reference has no rig.
  const CommandResult no_landmarks =
      RunCli("clone --reference " + ShellQuote(reference) + " --target " + ShellQuote(reference) + " --out " + ShellQuote(output));
  EXPECT_EQ(no_landmarks.exit_code, 1);
  EXPECT_NE(no_landmarks.standard_error.find("ref.gltf"), std::string::npos) << no_landmarks.standard_error;
  EXPECT_NE(no_landmarks.standard_error.find("no skinned mesh"), std::string::npos) << no_landmarks.standard_error;
  EXPECT_FALSE(FileExists(output));
  // A landmarks file named but absent is an error, not a reason to place them.
  const CommandResult absent = RunCli("clone --reference " + ShellQuote(reference) + " --target " + ShellQuote(reference) +
                                      " --reference-landmarks " + ShellQuote(ScratchPath("absent.landmarks.json")) +
                                      " --out " + ShellQuote(output));
  EXPECT_EQ(absent.exit_code, 1);
  EXPECT_NE(absent.standard_error.find("absent.landmarks.json"), std::string::npos) << absent.standard_error;
  EXPECT_FALSE(FileExists(output));
  const CommandResult missing = RunCli("clone --reference absent.glb --target absent.obj --reference-landmarks a.json "
                                       "--target-landmarks b.json --out " + ShellQuote(output));
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_FALSE(FileExists(output));
  EXPECT_EQ(RunCli("clone --target body.obj --out x.glb").exit_code, 2) << "--reference is required";
}

TEST(CliBadInput, MissingFile) {
  ExpectConvertFails(ScratchPath("absent.gltf"), {"absent.gltf", "no such file"});
}

TEST(CliBadInput, TruncatedGlb) {
  const std::string input = WriteGltf("whole.gltf", SingleTriangleGltf());
  const std::string whole = ScratchPath("whole.glb");
  ASSERT_EQ(RunCli("convert " + ShellQuote(input) + " " + ShellQuote(whole)).exit_code, 0);
  const std::string bytes = ReadFileBytes(whole);
  const std::string truncated = ScratchPath("truncated.glb");
  WriteFileBytes(truncated, bytes.substr(0, bytes.size() / 2));
  ExpectConvertFails(truncated, {"truncated.glb", "GLB", "truncated"});
}

TEST(CliBadInput, JsonSyntaxError) {
  const std::string path = ScratchPath("syntax.gltf");
  WriteFileBytes(path, "{\"asset\": {\"version\": \"2.0\"},, }");
  ExpectConvertFails(path, {"syntax.gltf", "JSON", "syntax error"});
}

TEST(CliBadInput, AccessorLargerThanItsBufferView) {
  json document = SingleTriangleGltf();
  document["accessors"][1]["count"] = 1000;
  ExpectConvertFails(WriteGltf("accessor.gltf", document), {"accessor.gltf", "accessor 1", "exceed"});
}

TEST(CliBadInput, AttributeNamesAnAccessorThatDoesNotExist) {
  json document = SingleTriangleGltf();
  document["meshes"][0]["primitives"][0]["attributes"]["NORMAL"] = 42;
  ExpectConvertFails(WriteGltf("missing_accessor.gltf", document), {"missing_accessor.gltf", "42"});
}

TEST(CliBadInput, TenMillionTrianglesDeclaredOverAKilobyte) {
  json document = SingleTriangleGltf();
  document["accessors"][0]["count"] = 30000000;
  ExpectConvertFails(WriteGltf("huge.gltf", document), {"huge.gltf", "accessor 0", "exceed"});
}

TEST(CliBadInput, IndexOutOfRange) {
  ExpectConvertFails(WriteGltf("index.gltf", TriangleGltf({0, 0, 0, 1, 0, 0, 0, 1, 0}, {0, 1, 5})),
                     {"index.gltf", "mesh 0 primitive 0", "out of range"});
}

TEST(CliBadInput, NanPosition) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  json document = TriangleGltf({0, 0, 0, nan, 0, 0, 0, 1, 0}, {0, 1, 2});
  document["accessors"][1]["min"] = {0, 0, 0};
  document["accessors"][1]["max"] = {1, 1, 0};
  ExpectConvertFails(WriteGltf("nan.gltf", document), {"nan.gltf", "vertex 1", "not finite"});
}

TEST(CliBadInput, BufferUriEscapingTheAssetFolder) {
  for (const std::string uri : {"../../etc/passwd", "%2e%2e/%2e%2e/etc/passwd", "sub/../../secret.bin"}) {
    json document = SingleTriangleGltf();
    document["buffers"][0]["uri"] = uri;
    ExpectConvertFails(WriteGltf("escape.gltf", document), {"escape.gltf", "buffer 0", "escapes"});
  }
}

TEST(CliBadInput, AbsoluteBufferUri) {
  json document = SingleTriangleGltf();
  document["buffers"][0]["uri"] = "/etc/passwd";
  ExpectConvertFails(WriteGltf("absolute.gltf", document), {"absolute.gltf", "buffer 0", "absolute"});
  document["buffers"][0]["uri"] = "file:///etc/passwd";
  ExpectConvertFails(WriteGltf("scheme.gltf", document), {"scheme.gltf", "buffer 0", "scheme"});
}

TEST(CliBadInput, UnsupportedRequiredExtension) {
  json document = SingleTriangleGltf();
  document["extensionsUsed"] = {"EXT_meshopt_compression"};
  document["extensionsRequired"] = {"EXT_meshopt_compression"};
  ExpectConvertFails(WriteGltf("meshopt.gltf", document),
                     {"meshopt.gltf", "EXT_meshopt_compression", "not supported"});
}

TEST(CliBadInput, UnknownFileExtension) {
  const std::string path = ScratchPath("model.xyz");
  WriteFileBytes(path, "not a model");
  ExpectConvertFails(path, {"model.xyz", "'.xyz'"});
}

TEST(CliBadInput, PluginWithTheWrongAbiVersion) {
  const std::string path = ScratchPath("model.wrongabi");
  WriteFileBytes(path, "anything");
  ExpectConvertFails(path, {"ABI version 999", "rebuild"},
                     "--plugin-dir " + ShellQuote(RIGCOOK_TEST_PLUGIN_DIR));
}

TEST(CliBadInput, OutputFolderThatDoesNotExist) {
  const std::string input = WriteGltf("good.gltf", SingleTriangleGltf());
  const std::string output = ScratchPath("no/such/folder/out.glb");
  const CommandResult result = RunCli("convert " + ShellQuote(input) + " " + ShellQuote(output));
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_NE(result.standard_error.find("does not exist"), std::string::npos) << result.standard_error;
}

TEST(CliBadInput, AFailedRunLeavesAnExistingOutputUntouched) {
  const std::string output = ScratchPath("existing.glb");
  WriteFileBytes(output, "previous result");
  const std::string input = ScratchPath("broken.gltf");
  WriteFileBytes(input, "{");
  EXPECT_EQ(RunCli("convert " + ShellQuote(input) + " " + ShellQuote(output)).exit_code, 1);
  EXPECT_EQ(ReadFileBytes(output), "previous result");
  EXPECT_EQ(ReadFileBytes(input), "{") << "inputs are never modified";
}

TEST(CliBadInput, AnInputOverTheConfiguredSizeIsRefused) {
  const std::string input = WriteGltf("sized.gltf", SingleTriangleGltf());
  ExpectConvertFails(input, {"sized.gltf", "over the limit of 100 bytes"}, "--max-input-bytes 100");
  const std::string output = ScratchPath("sized.glb");
  EXPECT_EQ(RunCli("--max-input-bytes 100000 convert " + ShellQuote(input) + " " + ShellQuote(output)).exit_code, 0)
      << "under the limit it converts";
}

}  // namespace
}  // namespace rigcook::testing
