// Shared helpers for the test suites: where the third-party assets are, where
// to write outputs, and how to run the CLI.
#pragma once

#include <optional>
#include <string>

namespace rigcook::testing {

// Path of a file under ../shared/assets, or nullopt when ../shared is absent.
std::optional<std::string> SharedAsset(const std::string& relative_path);

// A fresh path under RIGCOOK_TEST_OUTPUT_DIR (created on demand). Files named
// *.glb here are checked by gltf-validator in scripts/test.sh, so only write
// files there that must validate; use ScratchPath for deliberately bad files.
std::string OutputPath(const std::string& file_name);
// A path in a per-test scratch folder that is not validated.
std::string ScratchPath(const std::string& file_name);

std::string PluginDirectory();
std::string CliPath();

struct CommandResult {
  int exit_code = -1;
  std::string standard_output;
  std::string standard_error;
};
// Runs the rigcook CLI with the given arguments (each shell-quoted here).
CommandResult RunCli(const std::string& arguments);
// Runs any program the same way (arguments already quoted).
CommandResult RunProgram(const std::string& program, const std::string& arguments);
std::string ShellQuote(const std::string& text);

bool FileExists(const std::string& path);
std::string ReadFileBytes(const std::string& path);
void WriteFileBytes(const std::string& path, const std::string& bytes);

}  // namespace rigcook::testing

// Skips the current test with a clear message when a ../shared asset is absent.
#define RIGCOOK_REQUIRE_SHARED_ASSET(variable, relative_path)                              \
  std::string variable;                                                                    \
  do {                                                                                     \
    auto rigcook_asset_ = ::rigcook::testing::SharedAsset(relative_path);                  \
    if (!rigcook_asset_) {                                                                 \
      GTEST_SKIP() << "../shared/assets/" << (relative_path)                               \
                   << " is absent (no ../shared beside the repository): skipping";         \
    }                                                                                      \
    variable = *rigcook_asset_;                                                            \
  } while (false)
