#include "support/humanoid_files.h"

#include <map>

#include <gtest/gtest.h>

#include "support/test_support.h"

namespace rigcook::testing {

const std::string& HumanoidFiles(const std::string& scratch_name, const procedural::HumanoidFilesOptions& options) {
  static std::map<std::string, std::string> written;
  const auto found = written.find(scratch_name);
  if (found != written.end()) return found->second;
  const std::string folder = ScratchPath(scratch_name);
  std::string error;
  const bool ok = procedural::WriteHumanoidFiles(options, folder, &error);
  if (!ok) ADD_FAILURE() << "cannot write the procedural humanoid's files into " << folder << ": " << error;
  return written.emplace(scratch_name, ok ? folder : std::string()).first->second;
}

}  // namespace rigcook::testing
