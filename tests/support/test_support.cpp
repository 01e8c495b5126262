#include "support/test_support.h"

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <sys/wait.h>

namespace rigcook::testing {
namespace {

std::string Environment(const char* name, const char* fallback = "") {
  const char* value = std::getenv(name);
  return value ? std::string(value) : std::string(fallback);
}

std::string CurrentTestName() {
  const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
  if (info == nullptr) return "global";
  std::string name = std::string(info->test_suite_name()) + "." + info->name();
  for (char& c : name) {
    if (c == '/') c = '_';
  }
  return name;
}

std::string PathIn(const std::string& folder, const std::string& file_name) {
  std::filesystem::create_directories(folder);
  return (std::filesystem::path(folder) / file_name).string();
}

std::string ReadAll(FILE* file) {
  std::string text;
  std::array<char, 4096> buffer;
  size_t read = 0;
  while ((read = std::fread(buffer.data(), 1, buffer.size(), file)) > 0) text.append(buffer.data(), read);
  return text;
}

}  // namespace

std::optional<std::string> SharedAsset(const std::string& relative_path) {
  std::string shared = Environment("RIGCOOK_SHARED_DIR", RIGCOOK_DEFAULT_SHARED_DIR);
  if (shared.empty()) return std::nullopt;
  std::filesystem::path path = std::filesystem::path(shared) / "assets" / relative_path;
  if (!std::filesystem::exists(path)) return std::nullopt;
  return path.string();
}

std::string OutputPath(const std::string& file_name) {
  std::string root = Environment("RIGCOOK_TEST_OUTPUT_DIR");
  if (root.empty()) root = (std::filesystem::temp_directory_path() / "rigcook-test-output").string();
  return PathIn((std::filesystem::path(root) / CurrentTestName()).string(), file_name);
}

std::string ScratchPath(const std::string& file_name) {
  std::string root = Environment("RIGCOOK_TEST_OUTPUT_DIR");
  if (root.empty()) root = (std::filesystem::temp_directory_path() / "rigcook-test-output").string();
  return PathIn((std::filesystem::path(root) / "scratch" / CurrentTestName()).string(), file_name);
}

std::string PluginDirectory() { return Environment("RIGCOOK_PLUGIN_DIR", RIGCOOK_DEFAULT_PLUGIN_DIR); }
std::string CliPath() { return Environment("RIGCOOK_CLI", RIGCOOK_DEFAULT_CLI); }

std::string ShellQuote(const std::string& text) {
  std::string quoted = "'";
  for (char c : text) {
    if (c == '\'') quoted += "'\\''";
    else quoted += c;
  }
  return quoted + "'";
}

CommandResult RunProgram(const std::string& program, const std::string& arguments) {
  CommandResult result;
  const std::string stderr_path = ScratchPath("command-stderr.txt");
  const std::string command = ShellQuote(program) + " " + arguments + " 2>" + ShellQuote(stderr_path);
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return result;
  result.standard_output = ReadAll(pipe);
  const int status = pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  result.standard_error = ReadFileBytes(stderr_path);
  return result;
}

CommandResult RunCli(const std::string& arguments) { return RunProgram(CliPath(), arguments); }

bool FileExists(const std::string& path) { return std::filesystem::exists(path); }

std::string ReadFileBytes(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  std::ostringstream bytes;
  bytes << file.rdbuf();
  return bytes.str();
}

void WriteFileBytes(const std::string& path, const std::string& bytes) {
  std::ofstream file(path, std::ios::binary | std::ios::trunc);
  file.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

}  // namespace rigcook::testing
