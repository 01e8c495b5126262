#include "read_assimp.h"

#include <dlfcn.h>

#include <filesystem>

#include "isolated_import.h"
#include "rigcook/file_io.h"

namespace rigcook::assimp {
namespace {

namespace fs = std::filesystem;

// The helper beside the library this code is in (the plugin), or else the one
// the build made.
std::string HelperPath() {
  Dl_info info;
  if (::dladdr(reinterpret_cast<const void*>(&HelperPath), &info) != 0 && info.dli_fname != nullptr) {
    const std::string beside = (fs::path(info.dli_fname).parent_path() / "rigcook_assimp_import").string();
    std::error_code error;
    if (fs::is_regular_file(beside, error)) return beside;
  }
  return RIGCOOK_ASSIMP_HELPER;
}

}  // namespace

StatusOr<Scene> ReadAssimp(const std::string& path, const plugin::Options& options, plugin::Host& host) {
  RIGCOOK_ASSIGN_OR_RETURN(const double limit, plugin::NumberOption(options, "max_input_bytes",
                                                                    static_cast<double>(kDefaultMaxInputBytes), 1, 9e15));
  const uint64_t max_bytes = static_cast<uint64_t>(limit);
  // The file itself: present, regular and within the limit, before Assimp.
  std::error_code error;
  if (!fs::exists(path, error)) return Status(StatusCode::kNotFound, path + ": no such file");
  if (!fs::is_regular_file(path, error)) return Status(StatusCode::kIoError, path + ": not a regular file");
  const uint64_t size = fs::file_size(path, error);
  if (error || size > max_bytes) {
    return InvalidInput(path, "", "is " + std::to_string(size) + " bytes, over the limit of " + std::to_string(max_bytes));
  }
  RIGCOOK_ASSIGN_OR_RETURN(const int seconds, plugin::IntegerOption(options, "max_seconds", 300, 1, 86400));
  IsolationLimits limits;
  limits.max_seconds = static_cast<unsigned>(seconds);
  const auto helper = options.find("helper");
  const std::string command = helper != options.end() ? helper->second : HelperPath();
  return ImportIsolated(path, limits, {command, path, std::to_string(max_bytes)}, host);
}

}  // namespace rigcook::assimp
