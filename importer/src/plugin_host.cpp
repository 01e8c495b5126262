#include "rigcook/plugin_host.h"

#include <dlfcn.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <set>

#include <nlohmann/json.hpp>

#include "rigcook/file_io.h"
#include "rigcook/sanitizers.h"
#include "rigcook/scene_abi.h"

namespace rigcook {
namespace {

using Json = nlohmann::json;

constexpr uint64_t kMaxManifestBytes = 1 << 20;

uint32_t KindBit(const std::string& kind) {
  if (kind == "reader") return RC_KIND_READER;
  if (kind == "processor") return RC_KIND_PROCESSOR;
  if (kind == "writer") return RC_KIND_WRITER;
  return 0;
}

const char* KindName(uint32_t kind) {
  switch (kind) {
    case RC_KIND_READER: return "reader";
    case RC_KIND_PROCESSOR: return "processor";
    case RC_KIND_WRITER: return "writer";
    default: return "plugin";
  }
}

std::string Lowercase(std::string text) {
  for (char& c : text) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return text;
}

// The rc_host handed to plugins: forwards reports to a Reporter.
void ReportThunk(void* context, int32_t severity, const char* file, const char* object,
                 const char* message) {
  auto* reporter = static_cast<Reporter*>(context);
  const Severity level = severity == RC_SEVERITY_ERROR     ? Severity::kError
                         : severity == RC_SEVERITY_WARNING ? Severity::kWarning
                                                           : Severity::kInfo;
  reporter->Report(level, file ? file : "", object ? object : "", message ? message : "");
}

rc_host MakeHost(Reporter& reporter) {
  rc_host host = {};
  host.abi_version = RIGCOOK_PLUGIN_ABI_VERSION;
  host.context = &reporter;
  host.report = ReportThunk;
  return host;
}

// Keeps option strings alive as rc_option pairs for the duration of a call.
class OptionsView {
 public:
  explicit OptionsView(const Options& options) {
    for (const auto& [key, value] : options) items_.push_back({key.c_str(), value.c_str()});
    view_.items = items_.empty() ? nullptr : items_.data();
    view_.count = static_cast<uint32_t>(items_.size());
  }
  const rc_options* get() const { return &view_; }

 private:
  std::vector<rc_option> items_;
  rc_options view_ = {};
};

Status CallFailed(const LoadedPlugin& plugin, int32_t code, Reporter& reporter) {
  std::string message = reporter.last_error();
  reporter.clear_last_error();
  if (message.empty()) {
    message = "plugin " + plugin.manifest().name + " failed with code " + std::to_string(code) +
              " and gave no reason";
  }
  StatusCode status = FromStatusCode(code);
  if (status == StatusCode::kOk) status = StatusCode::kInternal;
  return Status(status, message);
}

StatusOr<Scene> TakeScene(LoadedPlugin& plugin, rc_scene_out* out) {
  if (out->scene == nullptr) {
    return Internal("plugin " + plugin.manifest().name + " returned success but no scene");
  }
  StatusOr<Scene> scene = SceneFromView(*out->scene);
  plugin.abi().release(out);
  return scene;
}

}  // namespace

void Reporter::Report(Severity severity, const std::string& file, const std::string& object,
                      const std::string& message) {
  if (severity == Severity::kError) {
    last_error_ = FormatMessage(file, object, message);
    return;
  }
  if (severity == Severity::kWarning) warnings_.push_back(FormatMessage(file, object, message));
  if (sink_) sink_(severity, file, object, message);
}

StatusOr<PluginManifest> ReadPluginManifest(const std::string& manifest_path) {
  RIGCOOK_ASSIGN_OR_RETURN(std::vector<uint8_t> bytes, ReadFileBytes(manifest_path, kMaxManifestBytes));
  Json json = Json::parse(bytes.begin(), bytes.end(), nullptr, false);
  if (json.is_discarded() || !json.is_object()) {
    return InvalidInput(manifest_path, "", "is not a JSON object");
  }
  auto text = [&](const char* key, bool required, std::string* out) -> Status {
    const auto it = json.find(key);
    if (it == json.end()) {
      return required ? InvalidInput(manifest_path, key, "is missing") : Status::Ok();
    }
    if (!it->is_string()) return InvalidInput(manifest_path, key, "is not a string");
    *out = it->get<std::string>();
    return Status::Ok();
  };
  PluginManifest manifest;
  manifest.manifest_path = manifest_path;
  RIGCOOK_RETURN_IF_ERROR(text("name", true, &manifest.name));
  RIGCOOK_RETURN_IF_ERROR(text("version", false, &manifest.version));
  RIGCOOK_RETURN_IF_ERROR(text("description", false, &manifest.description));
  std::string library;
  RIGCOOK_RETURN_IF_ERROR(text("library", true, &library));
  if (library.empty() || library.find('/') != std::string::npos || library == "." || library == "..") {
    return InvalidInput(manifest_path, "library", "must be a file name beside plugin.json");
  }
  manifest.library_path = (std::filesystem::path(manifest_path).parent_path() / library).string();
  const auto abi = json.find("abi_version");
  if (abi == json.end() || !abi->is_number_integer()) {
    return InvalidInput(manifest_path, "abi_version", "is missing or not an integer");
  }
  manifest.abi_version = abi->get<int>();
  const auto kinds = json.find("kinds");
  if (kinds == json.end() || !kinds->is_array() || kinds->empty()) {
    return InvalidInput(manifest_path, "kinds", "must be a non-empty array");
  }
  for (const Json& kind : *kinds) {
    const uint32_t bit = kind.is_string() ? KindBit(kind.get<std::string>()) : 0;
    if (bit == 0) return InvalidInput(manifest_path, "kinds", "entries must be reader, processor or writer");
    manifest.kinds |= bit;
  }
  if (const auto extensions = json.find("extensions"); extensions != json.end()) {
    if (!extensions->is_array()) return InvalidInput(manifest_path, "extensions", "is not an array");
    for (const Json& extension : *extensions) {
      if (!extension.is_string() || extension.get<std::string>().size() < 2 ||
          extension.get<std::string>()[0] != '.') {
        return InvalidInput(manifest_path, "extensions", "entries must look like \".glb\"");
      }
      manifest.extensions.push_back(Lowercase(extension.get<std::string>()));
    }
  }
  return manifest;
}

LoadedPlugin::LoadedPlugin(PluginManifest manifest, void* handle, const rc_plugin* plugin)
    : manifest_(std::move(manifest)), handle_(handle), plugin_(plugin) {}

LoadedPlugin::~LoadedPlugin() {
  if (handle_ != nullptr) dlclose(handle_);
}

#ifdef RIGCOOK_SANITIZED
constexpr int kDeepBind = 0;
#else
constexpr int kDeepBind = RTLD_DEEPBIND;
#endif

StatusOr<std::unique_ptr<LoadedPlugin>> LoadPlugin(const PluginManifest& manifest) {
  const std::string& path = manifest.library_path;
  if (manifest.abi_version != RIGCOOK_PLUGIN_ABI_VERSION) {
    return Unsupported(manifest.manifest_path, "abi_version",
                       "plugin " + manifest.name + " declares ABI version " +
                           std::to_string(manifest.abi_version) + ", this rigcook needs " +
                           std::to_string(RIGCOOK_PLUGIN_ABI_VERSION) + "; rebuild the plugin");
  }
  // RTLD_NODELETE: a plugin may start worker threads (Embree's TBB pool does)
  // that outlive the call; unmapping its code under them would crash at exit.
  // RTLD_DEEPBIND: a plugin calls the libraries it was linked with even when
  // the host has loaded another library defining the same symbols (Debian's
  // libdraco exports its own tinygltf, which the glTF reader must not call).
  // The sanitizers' runtimes refuse it; their builds do without.
  void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL | RTLD_NODELETE | kDeepBind);
  if (handle == nullptr) {
    const char* reason = dlerror();
    return IoError(path, std::string("cannot load plugin library: ") + (reason ? reason : "unknown"));
  }
  auto entry = reinterpret_cast<rc_plugin_entry_function>(dlsym(handle, RIGCOOK_PLUGIN_ENTRY_SYMBOL));
  auto refuse = [&](Status status) {
    dlclose(handle);
    return status;
  };
  if (entry == nullptr) {
    return refuse(InvalidInput(path, RIGCOOK_PLUGIN_ENTRY_SYMBOL, "entry symbol not found"));
  }
  const rc_plugin* plugin = entry();
  if (plugin == nullptr) return refuse(InvalidInput(path, RIGCOOK_PLUGIN_ENTRY_SYMBOL, "returned NULL"));
  if (plugin->abi_version != RIGCOOK_PLUGIN_ABI_VERSION) {
    return refuse(Unsupported(path, "ABI", "plugin " + manifest.name + " was built for ABI version " +
                                               std::to_string(plugin->abi_version) +
                                               ", this rigcook needs " +
                                               std::to_string(RIGCOOK_PLUGIN_ABI_VERSION) +
                                               "; rebuild the plugin"));
  }
  if (plugin->struct_size < sizeof(rc_plugin) || plugin->release == nullptr) {
    return refuse(InvalidInput(path, "ABI", "plugin descriptor is incomplete"));
  }
  if (plugin->name == nullptr || manifest.name != plugin->name) {
    return refuse(InvalidInput(path, "name", "plugin calls itself '" +
                                                 std::string(plugin->name ? plugin->name : "") +
                                                 "' but plugin.json says '" + manifest.name + "'"));
  }
  const bool kinds_match = ((manifest.kinds & RC_KIND_READER) == 0 || plugin->read) &&
                           ((manifest.kinds & RC_KIND_PROCESSOR) == 0 || plugin->process) &&
                           ((manifest.kinds & RC_KIND_WRITER) == 0 || plugin->write);
  if (!kinds_match) {
    return refuse(InvalidInput(path, "kinds", "plugin does not implement every kind its plugin.json declares"));
  }
  return std::make_unique<LoadedPlugin>(manifest, handle, plugin);
}

PluginRegistry PluginRegistry::Discover(const std::vector<std::string>& folders) {
  PluginRegistry registry;
  std::set<std::string> names;
  auto consider = [&](const std::filesystem::path& manifest_path) {
    StatusOr<PluginManifest> manifest = ReadPluginManifest(manifest_path.string());
    if (!manifest.ok()) {
      registry.problems_.push_back(manifest.status().message());
      return;
    }
    if (manifest->abi_version != RIGCOOK_PLUGIN_ABI_VERSION) {
      registry.problems_.push_back(manifest_path.string() + ": plugin " + manifest->name +
                                   " declares ABI version " + std::to_string(manifest->abi_version) +
                                   ", this rigcook needs " +
                                   std::to_string(RIGCOOK_PLUGIN_ABI_VERSION) + "; skipped");
      return;
    }
    if (!names.insert(manifest->name).second) return;  // an earlier folder wins
    registry.plugins_.push_back(std::move(manifest).value());
  };
  for (const std::string& folder : folders) {
    std::error_code error;
    if (!std::filesystem::is_directory(folder, error)) continue;
    const std::filesystem::path own = std::filesystem::path(folder) / "plugin.json";
    if (std::filesystem::is_regular_file(own, error)) {
      consider(own);
      continue;
    }
    std::vector<std::filesystem::path> candidates;
    for (const auto& entry : std::filesystem::directory_iterator(folder, error)) {
      const std::filesystem::path manifest = entry.path() / "plugin.json";
      if (entry.is_directory(error) && std::filesystem::is_regular_file(manifest, error)) {
        candidates.push_back(manifest);
      }
    }
    std::sort(candidates.begin(), candidates.end());
    for (const auto& manifest : candidates) consider(manifest);
  }
  registry.loaded_.resize(registry.plugins_.size());
  return registry;
}

StatusOr<LoadedPlugin*> PluginRegistry::Load(size_t index) {
  if (!loaded_[index]) {
    RIGCOOK_ASSIGN_OR_RETURN(loaded_[index], LoadPlugin(plugins_[index]));
  }
  return loaded_[index].get();
}

StatusOr<LoadedPlugin*> PluginRegistry::Find(uint32_t kind, const std::string& extension,
                                             const std::string& name, const std::string& purpose) {
  for (size_t i = 0; i < plugins_.size(); ++i) {
    const PluginManifest& plugin = plugins_[i];
    if ((plugin.kinds & kind) == 0) continue;
    const bool match = name.empty() ? std::find(plugin.extensions.begin(), plugin.extensions.end(),
                                                extension) != plugin.extensions.end()
                                    : plugin.name == name;
    if (match) return Load(i);
  }
  std::string known;
  for (const PluginManifest& plugin : plugins_) {
    if ((plugin.kinds & kind) == 0) continue;
    for (const std::string& e : plugin.extensions) known += (known.empty() ? "" : ", ") + e;
  }
  const std::string what = name.empty()
                               ? "no " + std::string(KindName(kind)) + " plugin handles '" +
                                     (extension.empty() ? std::string("(no extension)") : extension) +
                                     "' files" + (known.empty() ? "" : " (known: " + known + ")")
                               : "no " + std::string(KindName(kind)) + " plugin named '" + name + "'";
  return Status(StatusCode::kUnsupported,
                FormatMessage(purpose, "", what + (plugins_.empty() ? "; no plugins were found on the "
                                                                      "search path (see --plugin-dir)"
                                                                    : "")));
}

StatusOr<LoadedPlugin*> PluginRegistry::ReaderFor(const std::string& path) {
  return Find(RC_KIND_READER, LowercaseExtension(path), "", path);
}

StatusOr<LoadedPlugin*> PluginRegistry::WriterFor(const std::string& path) {
  return Find(RC_KIND_WRITER, LowercaseExtension(path), "", path);
}

StatusOr<LoadedPlugin*> PluginRegistry::Processor(const std::string& name) {
  return Find(RC_KIND_PROCESSOR, "", name, "processor");
}

std::vector<std::string> DefaultPluginFolders(const std::vector<std::string>& extra_folders) {
  std::vector<std::string> folders = extra_folders;
  if (const char* path = std::getenv("RIGCOOK_PLUGIN_PATH"); path != nullptr) {
    std::string list = path;
    size_t start = 0;
    while (start <= list.size()) {
      const size_t end = std::min(list.find(':', start), list.size());
      if (end > start) folders.push_back(list.substr(start, end - start));
      start = end + 1;
    }
  }
  std::error_code error;
  const std::filesystem::path executable = std::filesystem::read_symlink("/proc/self/exe", error);
  if (!error) folders.push_back((executable.parent_path() / "plugins").string());
  return folders;
}

StatusOr<Scene> CallRead(LoadedPlugin& plugin, const std::string& path, const Options& options,
                         Reporter& reporter) {
  const rc_host host = MakeHost(reporter);
  const OptionsView view(options);
  rc_scene_out out = {};
  const int32_t code = plugin.abi().read(&host, path.c_str(), view.get(), &out);
  if (code != RC_OK) return CallFailed(plugin, code, reporter);
  return TakeScene(plugin, &out);
}

StatusOr<Scene> CallProcess(LoadedPlugin& plugin, const std::vector<const Scene*>& inputs,
                            const Options& options, Reporter& reporter) {
  std::vector<std::unique_ptr<SceneView>> views;
  std::vector<const rc_scene*> scenes;
  for (const Scene* scene : inputs) {
    views.push_back(std::make_unique<SceneView>(*scene));
    scenes.push_back(views.back()->get());
  }
  const rc_host host = MakeHost(reporter);
  const OptionsView view(options);
  rc_scene_out out = {};
  const int32_t code = plugin.abi().process(&host, scenes.data(), static_cast<uint32_t>(scenes.size()),
                                            view.get(), &out);
  if (code != RC_OK) return CallFailed(plugin, code, reporter);
  return TakeScene(plugin, &out);
}

Status CallWrite(LoadedPlugin& plugin, const Scene& scene, const std::string& path,
                 const Options& options, Reporter& reporter) {
  const SceneView scene_view(scene);
  const rc_host host = MakeHost(reporter);
  const OptionsView view(options);
  const int32_t code = plugin.abi().write(&host, scene_view.get(), path.c_str(), view.get());
  if (code != RC_OK) return CallFailed(plugin, code, reporter);
  return Status::Ok();
}

}  // namespace rigcook
