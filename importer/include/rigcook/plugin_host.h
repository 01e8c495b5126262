// rigcook/plugin_host.h: finds, loads and calls plugins. The host knows no file
// format: readers and writers are chosen by the extensions their plugin.json
// declares, processors by name.
//
//   rigcook::Reporter reporter(PrintToStderr);
//   rigcook::PluginRegistry registry =
//       rigcook::PluginRegistry::Discover(rigcook::DefaultPluginFolders({}));
//   rigcook::StatusOr<rigcook::Scene> scene =
//       rigcook::ReadScene(registry, "hero.gltf", {}, reporter);
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "rigcook/plugin_abi.h"
#include "rigcook/scene.h"
#include "rigcook/status.h"

namespace rigcook {

using Options = std::map<std::string, std::string>;

enum class Severity { kInfo, kWarning, kError };

// Receives what plugins and the host report during a call. Errors are also kept
// so that a failed call's Status carries the plugin's own message.
class Reporter {
 public:
  using Sink = std::function<void(Severity, const std::string& file, const std::string& object,
                                  const std::string& message)>;
  explicit Reporter(Sink sink = nullptr) : sink_(std::move(sink)) {}

  void Report(Severity severity, const std::string& file, const std::string& object,
              const std::string& message);
  size_t warning_count() const { return warnings_.size(); }
  // Every warning so far, as "file: object: message".
  const std::vector<std::string>& warnings() const { return warnings_; }
  const std::string& last_error() const { return last_error_; }
  void clear_last_error() { last_error_.clear(); }

 private:
  Sink sink_;
  std::vector<std::string> warnings_;
  std::string last_error_;
};

// What a plugin.json declares; read without loading the library.
struct PluginManifest {
  std::string name;
  std::string version;
  int abi_version = 0;
  std::string library_path;  // absolute or relative to the working directory
  std::string manifest_path;
  uint32_t kinds = 0;        // rc_plugin_kind bits
  std::vector<std::string> extensions;  // lower case, with the dot
  std::string description;
};

// Parses one plugin.json; the library must be a plain file name beside it.
StatusOr<PluginManifest> ReadPluginManifest(const std::string& manifest_path);

// A loaded plugin library, unloaded when destroyed.
class LoadedPlugin {
 public:
  LoadedPlugin(PluginManifest manifest, void* handle, const rc_plugin* plugin);
  ~LoadedPlugin();
  LoadedPlugin(const LoadedPlugin&) = delete;
  LoadedPlugin& operator=(const LoadedPlugin&) = delete;

  const PluginManifest& manifest() const { return manifest_; }
  const rc_plugin& abi() const { return *plugin_; }

 private:
  PluginManifest manifest_;
  void* handle_;
  const rc_plugin* plugin_;
};

// Loads the library a manifest names and checks, in this order: the entry
// symbol exists, the ABI version matches RIGCOOK_PLUGIN_ABI_VERSION (before any
// other field is read), the struct is complete, and name and kinds agree with
// the manifest.
StatusOr<std::unique_ptr<LoadedPlugin>> LoadPlugin(const PluginManifest& manifest);

class PluginRegistry {
 public:
  // Scans each folder in order: a folder holding plugin.json is one plugin; any
  // other folder is searched one level down, subfolders in name order. The first
  // plugin of a name wins. Unreadable manifests are noted in problems(), and so
  // are manifests whose abi_version differs from the host's (never loaded).
  static PluginRegistry Discover(const std::vector<std::string>& folders);

  const std::vector<PluginManifest>& plugins() const { return plugins_; }
  const std::vector<std::string>& problems() const { return problems_; }

  // The loaded reader or writer for a file's extension, or the named processor.
  StatusOr<LoadedPlugin*> ReaderFor(const std::string& path);
  StatusOr<LoadedPlugin*> WriterFor(const std::string& path);
  StatusOr<LoadedPlugin*> Processor(const std::string& name);

 private:
  StatusOr<LoadedPlugin*> Find(uint32_t kind, const std::string& extension,
                               const std::string& name, const std::string& purpose);
  StatusOr<LoadedPlugin*> Load(size_t index);

  std::vector<PluginManifest> plugins_;
  std::vector<std::string> problems_;
  std::vector<std::unique_ptr<LoadedPlugin>> loaded_;  // parallel to plugins_
};

// The search path: extra folders first (e.g. from --plugin-dir), then the
// entries of RIGCOOK_PLUGIN_PATH (colon-separated), then "plugins" beside the
// running executable.
std::vector<std::string> DefaultPluginFolders(const std::vector<std::string>& extra_folders);

// Calls into a loaded plugin, converting scenes at the boundary.
StatusOr<Scene> CallRead(LoadedPlugin& plugin, const std::string& path, const Options& options,
                         Reporter& reporter);
StatusOr<Scene> CallProcess(LoadedPlugin& plugin, const std::vector<const Scene*>& inputs,
                            const Options& options, Reporter& reporter);
Status CallWrite(LoadedPlugin& plugin, const Scene& scene, const std::string& path,
                 const Options& options, Reporter& reporter);

}  // namespace rigcook
