#include "rigcook/pipeline.h"

#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <filesystem>

#include "rigcook/file_io.h"

namespace rigcook {
namespace {

std::string TemporaryPathFor(const std::string& path) {
  static std::atomic<unsigned> counter{0};
  return path + ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(counter++);
}

}  // namespace

StatusOr<Scene> ReadScene(PluginRegistry& registry, const std::string& path,
                          const Options& options, Reporter& reporter) {
  std::error_code error;
  if (!std::filesystem::exists(path, error)) return NotFound(path, "no such file");
  RIGCOOK_ASSIGN_OR_RETURN(LoadedPlugin * reader, registry.ReaderFor(path));
  RIGCOOK_ASSIGN_OR_RETURN(Scene scene, CallRead(*reader, path, options, reporter));
  RIGCOOK_RETURN_IF_ERROR(scene.Validate());
  return scene;
}

Status CheckOutputPath(const std::string& path, const std::vector<std::string>& inputs) {
  const std::string folder = ParentFolder(path);
  std::error_code error;
  if (!std::filesystem::exists(folder, error)) {
    return NotFound(path, "output folder '" + folder + "' does not exist");
  }
  if (!std::filesystem::is_directory(folder, error)) {
    return IoError(path, "'" + folder + "' is not a folder");
  }
  if (std::filesystem::is_directory(path, error)) return IoError(path, "is a folder");
  for (const std::string& input : inputs) {
    if (std::filesystem::exists(path, error) && std::filesystem::equivalent(path, input, error)) {
      return InvalidArgument(path + ": the output would overwrite an input");
    }
  }
  return Status::Ok();
}

Status WriteSceneAtomically(PluginRegistry& registry, const Scene& scene, const std::string& path,
                            const Options& options, Reporter& reporter) {
  RIGCOOK_RETURN_IF_ERROR(CheckOutputPath(path, {}));
  RIGCOOK_ASSIGN_OR_RETURN(LoadedPlugin * writer, registry.WriterFor(path));
  const std::string temporary = TemporaryPathFor(path);
  Status written = CallWrite(*writer, scene, temporary, options, reporter);
  if (written.ok() && std::rename(temporary.c_str(), path.c_str()) != 0) {
    written = IoError(path, "cannot rename the finished output into place");
  }
  if (!written.ok()) std::remove(temporary.c_str());
  return written;
}

Status Convert(PluginRegistry& registry, const std::string& input, const std::string& output,
               const Options& reader_options, const Options& writer_options, Reporter& reporter) {
  RIGCOOK_RETURN_IF_ERROR(CheckOutputPath(output, {input}));
  RIGCOOK_RETURN_IF_ERROR(registry.WriterFor(output).status());
  RIGCOOK_ASSIGN_OR_RETURN(Scene scene, ReadScene(registry, input, reader_options, reporter));
  return WriteSceneAtomically(registry, scene, output, writer_options, reporter);
}

}  // namespace rigcook
