// Manifest cooking: parsing, cache keys, the shared cache, parallel cooking.
#include "rigcook/cook.h"

#include <dlfcn.h>
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <openssl/evp.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <charconv>
#include <cerrno>
#include <cstring>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "rigcook/file_io.h"
#include "rigcook/pipeline.h"

namespace rigcook {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;
using Clock = std::chrono::steady_clock;

// Bumped whenever what a key covers, or how a cook uses it, changes.
constexpr const char* kCookFormat = "rigcook-cook-1";
constexpr uint64_t kMaxManifestBytes = uint64_t{16} << 20;

// ------------------------------------------------------------------ hashing

class Sha256 {
 public:
  Sha256() : context_(EVP_MD_CTX_new()) { EVP_DigestInit_ex(context_, EVP_sha256(), nullptr); }
  ~Sha256() { EVP_MD_CTX_free(context_); }
  Sha256(const Sha256&) = delete;
  Sha256& operator=(const Sha256&) = delete;

  void Add(const void* data, size_t size) { EVP_DigestUpdate(context_, data, size); }
  // A length-prefixed field, so that concatenations cannot collide.
  void AddField(const std::string& text) {
    const uint64_t size = text.size();
    Add(&size, sizeof(size));
    Add(text.data(), text.size());
  }
  std::string Hex() {
    unsigned char digest[EVP_MAX_MD_SIZE];
    unsigned int size = 0;
    EVP_DigestFinal_ex(context_, digest, &size);
    static const char* kDigits = "0123456789abcdef";
    std::string hex;
    for (unsigned int i = 0; i < size; ++i) hex += {kDigits[digest[i] >> 4], kDigits[digest[i] & 15]};
    return hex;
  }

 private:
  EVP_MD_CTX* context_;
};

StatusOr<std::string> HashFile(const std::string& path) {
  RIGCOOK_ASSIGN_OR_RETURN(std::vector<uint8_t> bytes, ReadFileBytes(path));
  Sha256 sha;
  sha.Add(bytes.data(), bytes.size());
  return sha.Hex();
}

// Files an asset (whose bytes are given) reads besides itself: a .gltf's
// buffers and images (relative URIs), an .obj's material libraries. Missing
// ones are left to the reader.
std::vector<std::string> ReferencedFiles(const std::string& asset, const std::vector<uint8_t>& bytes) {
  std::vector<std::string> files;
  const std::string extension = LowercaseExtension(asset);
  const fs::path folder = fs::path(asset).parent_path();
  if (extension == ".gltf") {
    const Json gltf = Json::parse(bytes.begin(), bytes.end(), nullptr, false);
    if (!gltf.is_object()) return files;
    for (const char* array : {"buffers", "images"}) {
      if (!gltf.contains(array) || !gltf[array].is_array()) continue;
      for (const Json& item : gltf[array]) {
        if (!item.is_object() || !item.contains("uri") || !item["uri"].is_string()) continue;
        const std::string uri = item["uri"].get<std::string>();
        if (uri.rfind("data:", 0) == 0) continue;
        files.push_back((folder / uri).string());
      }
    }
  } else if (extension == ".obj") {
    std::istringstream lines(std::string(bytes.begin(), bytes.end()));
    for (std::string line; std::getline(lines, line);) {
      if (line.rfind("mtllib", 0) != 0) continue;
      std::istringstream names(line.substr(6));
      for (std::string name; names >> name;) files.push_back((folder / name).string());
    }
  }
  return files;
}

std::vector<std::string> ReferencedFiles(const std::string& asset) {
  StatusOr<std::vector<uint8_t>> bytes = ReadFileBytes(asset);
  return bytes.ok() ? ReferencedFiles(asset, *bytes) : std::vector<std::string>();
}

// An asset's bytes and those of the files it references (the asset is read once).
StatusOr<std::string> HashAsset(const std::string& asset) {
  RIGCOOK_ASSIGN_OR_RETURN(const std::vector<uint8_t> bytes, ReadFileBytes(asset));
  Sha256 own;
  own.Add(bytes.data(), bytes.size());
  Sha256 sha;
  sha.AddField(own.Hex());
  for (const std::string& file : ReferencedFiles(asset, bytes)) {
    std::error_code error;
    if (!fs::exists(file, error)) continue;
    RIGCOOK_ASSIGN_OR_RETURN(const std::string referenced, HashFile(file));
    sha.AddField(fs::path(file).filename().string());
    sha.AddField(referenced);
  }
  return sha.Hex();
}

// The cooker's own code: the module (executable or shared library) this
// function lives in, and every plugin library with its manifest.
StatusOr<std::string> HashCooker(const PluginRegistry& registry) {
  Sha256 sha;
  sha.AddField(kCookFormat);
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&HashCooker), &info) != 0 && info.dli_fname != nullptr) {
    std::string module = info.dli_fname;
    if (module.find('/') == std::string::npos) module = "/proc/self/exe";
    RIGCOOK_ASSIGN_OR_RETURN(const std::string code, HashFile(module));
    sha.AddField(code);
  }
  std::vector<PluginManifest> plugins = registry.plugins();
  std::sort(plugins.begin(), plugins.end(), [](const PluginManifest& a, const PluginManifest& b) { return a.name < b.name; });
  for (const PluginManifest& plugin : plugins) {
    sha.AddField(plugin.name);
    sha.AddField(plugin.version);
    RIGCOOK_ASSIGN_OR_RETURN(const std::string manifest, HashFile(plugin.manifest_path));
    RIGCOOK_ASSIGN_OR_RETURN(const std::string library, HashFile(plugin.library_path));
    sha.AddField(manifest);
    sha.AddField(library);
  }
  return sha.Hex();
}

// ------------------------------------------------------------------ manifest

bool SafeName(const std::string& name) {
  if (name.empty() || name.size() > 128 || name == "." || name == "..") return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.';
  });
}

std::string Resolve(const fs::path& folder, const std::string& path) {
  return (fs::path(path).is_absolute() ? fs::path(path) : folder / path).lexically_normal().string();
}

void UnknownMembers(const std::string& file, const std::string& object, const Json& value,
                    const std::set<std::string>& known, Reporter& reporter) {
  for (auto it = value.begin(); it != value.end(); ++it) {
    if (!known.count(it.key())) reporter.Report(Severity::kWarning, file, object, "unknown member \"" + it.key() + "\" ignored");
  }
}

StatusOr<std::string> StringMember(const std::string& file, const std::string& object, const Json& value,
                                   const char* member, bool required) {
  if (!value.contains(member)) {
    if (required) return InvalidInput(file, object, std::string("has no \"") + member + "\"");
    return std::string();
  }
  if (!value[member].is_string() || value[member].get<std::string>().empty()) {
    return InvalidInput(file, object + "." + member, "must be a non-empty string");
  }
  return value[member].get<std::string>();
}

// Mutable state shared by the cooking threads.
struct CookState {
  std::mutex mutex;
  size_t done = 0;
};

// Copies a file to destination through a temporary file and a rename.
Status CopyAtomically(const std::string& source, const std::string& destination) {
  RIGCOOK_ASSIGN_OR_RETURN(const std::vector<uint8_t> bytes, ReadFileBytes(source));
  return WriteFileAtomically(destination, bytes.data(), bytes.size());
}

Status WriteTextAtomically(const std::string& path, const std::string& text) {
  return WriteFileAtomically(path, text.data(), text.size());
}

// A landmarks file's part of a key; landmarks placed automatically are keyed
// by the assets and the cooker alone.
StatusOr<std::string> HashLandmarks(const std::string& path) {
  if (path.empty()) return std::string("landmarks placed automatically");
  return HashFile(path);
}

// The hermetic command that cooks one variant: `rigcook clone` with every
// input, output and option spelled out.
std::vector<std::string> CloneCommand(const Manifest& manifest, const ManifestVariant& variant, const std::string& cli_path,
                                      const std::map<std::string, std::string>& reader_options) {
  const std::string output = (fs::path(manifest.output_dir) / (variant.name + ".glb")).string();
  const std::string report = (fs::path(manifest.output_dir) / (variant.name + ".report.json")).string();
  std::vector<std::string> command = {cli_path, "-q"};
  const auto limit = reader_options.find("max_input_bytes");
  if (limit != reader_options.end()) command.insert(command.end(), {"--max-input-bytes", limit->second});
  command.insert(command.end(), {"clone", "--reference", manifest.reference});
  if (!manifest.reference_landmarks.empty()) command.insert(command.end(), {"--reference-landmarks", manifest.reference_landmarks});
  command.insert(command.end(), {"--target", variant.asset});
  if (!variant.landmarks.empty()) command.insert(command.end(), {"--target-landmarks", variant.landmarks});
  command.insert(command.end(), {"--out", output, "--report", report});
  if (!variant.reference_pose.empty()) command.insert(command.end(), {"--reference-pose", variant.reference_pose});
  // Each writer option the manifest sets, as the clone command's flag.
  static const std::map<std::string, std::string> kFlags = {
      {"draco.position_bits", "--position-bits"}, {"draco.normal_bits", "--normal-bits"},
      {"draco.texcoord_bits", "--texcoord-bits"}, {"draco.generic_bits", "--generic-bits"},
      {"draco.decode_speed", "--draco-decode-speed"}, {"clips.max_error", "--clip-error"},
      {"compression", "--compression"}};
  for (const auto& [option, value] : manifest.writer_options) {
    command.push_back(kFlags.at(option));
    command.push_back(value);
  }
  return command;
}

// Runs a command in its own process and waits; on failure the error is the
// last line it wrote to stderr.
Status RunIsolated(const std::vector<std::string>& command, const std::string& scratch) {
  const std::string errors = TemporaryPathBeside(scratch);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, errors.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  std::vector<char*> argv;
  for (const std::string& argument : command) argv.push_back(const_cast<char*>(argument.c_str()));
  argv.push_back(nullptr);
  pid_t child = 0;
  const int spawned = posix_spawn(&child, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) {
    std::remove(errors.c_str());
    return IoError(command[0], "cannot start: " + std::string(std::strerror(spawned)));
  }
  int status = 0;
  while (waitpid(child, &status, 0) < 0 && errno == EINTR) {
  }
  std::string message;
  if (StatusOr<std::vector<uint8_t>> text = ReadFileBytes(errors, 1 << 20); text.ok()) {
    message.assign(text->begin(), text->end());
  }
  std::remove(errors.c_str());
  while (!message.empty() && message.back() == '\n') message.pop_back();
  message = message.substr(message.find_last_of('\n') == std::string::npos ? 0 : message.find_last_of('\n') + 1);
  const std::string prefix = "rigcook: error: ";
  if (message.rfind(prefix, 0) == 0) message = message.substr(prefix.size());
  if (WIFSIGNALED(status)) {
    return Internal("the cook of this variant crashed (signal " + std::to_string(WTERMSIG(status)) + ")" +
                    (message.empty() ? "" : ": " + message));
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    return Status(StatusCode::kInvalidInput, message.empty() ? "the cook of this variant failed" : message);
  }
  return Status::Ok();
}

struct KeyedVariant {
  const ManifestVariant* variant = nullptr;
  std::string key;
  std::string error;  // the key could not be made (an input is unreadable)
};

std::string RecordPath(const Manifest& manifest, const std::string& name) {
  return (fs::path(manifest.output_dir) / ".rigcook" / (name + ".json")).string();
}

// True when the last cook of this variant had this key and its output is
// still the file that cook wrote.
bool UpToDate(const Manifest& manifest, const KeyedVariant& keyed, const std::string& output) {
  StatusOr<std::vector<uint8_t>> record_bytes = ReadFileBytes(RecordPath(manifest, keyed.variant->name), 1 << 20);
  if (!record_bytes.ok()) return false;
  const Json record = Json::parse(record_bytes->begin(), record_bytes->end(), nullptr, false);
  if (!record.is_object() || record.value("key", "") != keyed.key) return false;
  StatusOr<std::string> output_hash = HashFile(output);
  return output_hash.ok() && record.value("output_sha256", "") == *output_hash;
}

Status WriteRecord(const Manifest& manifest, const KeyedVariant& keyed, const std::string& output) {
  RIGCOOK_ASSIGN_OR_RETURN(const std::string output_hash, HashFile(output));
  const Json record = {{"key", keyed.key}, {"output_sha256", output_hash}};
  return WriteTextAtomically(RecordPath(manifest, keyed.variant->name), record.dump(2) + "\n");
}

std::string CacheEntry(const std::string& cache_dir, const std::string& key, const std::string& extension) {
  return (fs::path(cache_dir) / key.substr(0, 2) / (key + extension)).string();
}

std::map<std::string, double> StageSeconds(const std::string& report_path) {
  std::map<std::string, double> stages;
  StatusOr<std::vector<uint8_t>> bytes = ReadFileBytes(report_path, 64 << 20);
  if (!bytes.ok()) return stages;
  const Json report = Json::parse(bytes->begin(), bytes->end(), nullptr, false);
  if (!report.is_object() || !report.contains("seconds") || !report["seconds"].is_object()) return stages;
  for (auto it = report["seconds"].begin(); it != report["seconds"].end(); ++it) {
    if (it.value().is_number()) stages[it.key()] = it.value().get<double>();
  }
  return stages;
}

VariantResult CookVariant(PluginRegistry& registry, const Manifest& manifest, const Scene& reference,
                          const KeyedVariant& keyed, const CookOptions& options) {
  const auto start = Clock::now();
  VariantResult result;
  result.name = keyed.variant->name;
  result.key = keyed.key;
  result.output = (fs::path(manifest.output_dir) / (result.name + ".glb")).string();
  const std::string report = (fs::path(manifest.output_dir) / (result.name + ".report.json")).string();
  auto finish = [&](CookOutcome outcome, std::string error = {}) {
    result.outcome = outcome;
    result.error = std::move(error);
    result.seconds = std::chrono::duration<double>(Clock::now() - start).count();
    return result;
  };
  if (!keyed.error.empty()) return finish(CookOutcome::kFailed, keyed.error);
  if (!options.force && UpToDate(manifest, keyed, result.output)) return finish(CookOutcome::kSkipped);
  const std::string cached_glb = options.cache_dir.empty() ? "" : CacheEntry(options.cache_dir, keyed.key, ".glb");
  const std::string cached_report = options.cache_dir.empty() ? "" : CacheEntry(options.cache_dir, keyed.key, ".report.json");
  std::error_code code;
  if (!options.force && !cached_glb.empty() && fs::exists(cached_glb, code)) {
    Status copied = CopyAtomically(cached_glb, result.output);
    if (copied.ok() && fs::exists(cached_report, code)) copied = CopyAtomically(cached_report, report);
    if (copied.ok()) copied = WriteRecord(manifest, keyed, result.output);
    if (copied.ok()) return finish(CookOutcome::kFromCache);
    // A damaged entry: cook instead.
  }
  Reporter reporter;
  CloneRequest request;
  request.reference = manifest.reference;
  request.reference_landmarks = manifest.reference_landmarks;
  request.target = keyed.variant->asset;
  request.target_landmarks = keyed.variant->landmarks;
  request.reference_pose = keyed.variant->reference_pose;
  request.output = result.output;
  request.report = report;
  request.writer_options = manifest.writer_options;
  request.reader_options = options.reader_options;
  const Status cooked = options.isolate_with.empty()
                            ? CloneWithReference(registry, reference, request, reporter)
                            : RunIsolated(CloneCommand(manifest, *keyed.variant, options.isolate_with, options.reader_options),
                                          result.output);
  if (!cooked.ok()) {
    // The clone wrote nothing (outputs appear only whole); an older output of
    // this variant stays, and its record no longer matches, so the next cook retries.
    return finish(CookOutcome::kFailed, cooked.message());
  }
  result.stage_seconds = StageSeconds(report);
  Status stored = WriteRecord(manifest, keyed, result.output);
  if (stored.ok() && !cached_glb.empty()) {
    // Content-addressed: concurrent writers of one key write the same bytes, and
    // each entry appears whole through its rename.
    fs::create_directories(fs::path(cached_glb).parent_path(), code);
    stored = CopyAtomically(report, cached_report);
    if (stored.ok()) stored = CopyAtomically(result.output, cached_glb);
  }
  if (!stored.ok()) return finish(CookOutcome::kFailed, stored.message());
  return finish(CookOutcome::kCooked);
}

const char* OutcomeName(CookOutcome outcome) {
  switch (outcome) {
    case CookOutcome::kCooked: return "cooked";
    case CookOutcome::kSkipped: return "skipped";
    case CookOutcome::kFromCache: return "from_cache";
    case CookOutcome::kFailed: return "failed";
  }
  return "unknown";
}

struct Prepared {
  Manifest manifest;
  std::string cooker_hash, reference_hash, options_text;
  std::vector<KeyedVariant> keyed;
};

// Reads the manifest and computes every variant's key.
StatusOr<Prepared> Prepare(PluginRegistry& registry, const std::string& manifest_path,
                           const std::map<std::string, std::string>& writer_options, Reporter& reporter) {
  Prepared prepared;
  RIGCOOK_ASSIGN_OR_RETURN(prepared.manifest, ReadManifest(manifest_path, reporter));
  for (const auto& [option, value] : writer_options) prepared.manifest.writer_options[option] = value;
  const Manifest& manifest = prepared.manifest;
  RIGCOOK_ASSIGN_OR_RETURN(prepared.cooker_hash, HashCooker(registry));
  Sha256 reference;
  RIGCOOK_ASSIGN_OR_RETURN(const std::string reference_asset, HashAsset(manifest.reference));
  RIGCOOK_ASSIGN_OR_RETURN(const std::string reference_landmarks, HashLandmarks(manifest.reference_landmarks));
  reference.AddField(reference_asset);
  reference.AddField(reference_landmarks);
  prepared.reference_hash = reference.Hex();
  prepared.options_text = Json(manifest.writer_options).dump();
  for (const ManifestVariant& variant : manifest.variants) {
    KeyedVariant keyed;
    keyed.variant = &variant;
    StatusOr<std::string> asset = HashAsset(variant.asset);
    StatusOr<std::string> landmarks = asset.ok() ? HashLandmarks(variant.landmarks) : StatusOr<std::string>(asset.status());
    if (!landmarks.ok()) {
      keyed.error = landmarks.status().message();
    } else {
      Sha256 key;
      key.AddField(prepared.cooker_hash);
      key.AddField(prepared.reference_hash);
      key.AddField(prepared.options_text);
      key.AddField(*asset);
      key.AddField(*landmarks);
      // Only when given, so that the keys of variants without one stay as they were.
      if (!variant.reference_pose.empty()) key.AddField("reference_pose=" + variant.reference_pose);
      keyed.key = key.Hex();
    }
    prepared.keyed.push_back(std::move(keyed));
  }
  return prepared;
}

}  // namespace

StatusOr<Manifest> ReadManifest(const std::string& path, Reporter& reporter) {
  RIGCOOK_ASSIGN_OR_RETURN(std::vector<uint8_t> bytes, ReadFileBytes(path, kMaxManifestBytes));
  const Json json = Json::parse(bytes.begin(), bytes.end(), nullptr, false);
  if (json.is_discarded()) return InvalidInput(path, "", "is not valid JSON");
  if (!json.is_object()) return InvalidInput(path, "", "must be a JSON object");
  UnknownMembers(path, "manifest", json, {"reference", "variants", "output_dir", "options"}, reporter);
  const fs::path folder = fs::path(path).parent_path();
  Manifest manifest;
  manifest.path = path;
  if (!json.contains("reference")) return InvalidInput(path, "reference", "is missing: a manifest names its reference");
  const Json& reference = json["reference"];
  if (!reference.is_object()) return InvalidInput(path, "reference", "must be an object with \"asset\" and \"landmarks\"");
  UnknownMembers(path, "reference", reference, {"asset", "landmarks"}, reporter);
  RIGCOOK_ASSIGN_OR_RETURN(const std::string reference_asset, StringMember(path, "reference", reference, "asset", true));
  RIGCOOK_ASSIGN_OR_RETURN(const std::string reference_landmarks, StringMember(path, "reference", reference, "landmarks", false));
  manifest.reference = Resolve(folder, reference_asset);
  manifest.reference_landmarks =
      reference_landmarks.empty() ? LandmarksBeside(manifest.reference) : Resolve(folder, reference_landmarks);
  if (!json.contains("variants") || !json["variants"].is_array()) {
    return InvalidInput(path, "variants", "must be an array of {\"name\", \"asset\", \"landmarks\"}");
  }
  std::set<std::string> names;
  for (size_t i = 0; i < json["variants"].size(); ++i) {
    const Json& item = json["variants"][i];
    const std::string object = "variants[" + std::to_string(i) + "]";
    if (!item.is_object()) return InvalidInput(path, object, "must be an object");
    UnknownMembers(path, object, item, {"name", "asset", "landmarks", "reference_pose"}, reporter);
    ManifestVariant variant;
    RIGCOOK_ASSIGN_OR_RETURN(variant.name, StringMember(path, object, item, "name", true));
    if (!SafeName(variant.name)) {
      return InvalidInput(path, object + ".name", "\"" + variant.name + "\" is not a plain file name (letters, digits, _ - .)");
    }
    if (!names.insert(variant.name).second) {
      return InvalidInput(path, object + ".name", "\"" + variant.name + "\" names a variant twice");
    }
    RIGCOOK_ASSIGN_OR_RETURN(const std::string asset, StringMember(path, object, item, "asset", true));
    RIGCOOK_ASSIGN_OR_RETURN(const std::string landmarks, StringMember(path, object, item, "landmarks", false));
    variant.asset = Resolve(folder, asset);
    variant.landmarks = landmarks.empty() ? LandmarksBeside(variant.asset) : Resolve(folder, landmarks);
    RIGCOOK_ASSIGN_OR_RETURN(variant.reference_pose, StringMember(path, object, item, "reference_pose", false));
    if (!variant.reference_pose.empty() && variant.reference_pose.find(':') == std::string::npos) {
      return InvalidInput(path, object + ".reference_pose", "\"" + variant.reference_pose + "\" is not CLIP:SECONDS");
    }
    manifest.variants.push_back(std::move(variant));
  }
  std::string output_dir = "cooked";
  if (json.contains("output_dir")) {
    if (!json["output_dir"].is_string() || json["output_dir"].get<std::string>().empty()) {
      return InvalidInput(path, "output_dir", "must be a non-empty string");
    }
    output_dir = json["output_dir"].get<std::string>();
  }
  manifest.output_dir = Resolve(folder, output_dir);
  if (json.contains("options")) {
    const Json& options = json["options"];
    if (!options.is_object()) return InvalidInput(path, "options", "must be an object");
    UnknownMembers(path, "options", options, {"draco", "clips", "compression"}, reporter);
    if (options.contains("compression")) {
      const Json& value = options["compression"];
      if (!value.is_string() || (value.get<std::string>() != "draco" && value.get<std::string>() != "none")) {
        return InvalidInput(path, "options.compression", "must be \"draco\" or \"none\"");
      }
      manifest.writer_options["compression"] = value.get<std::string>();
    }
    if (options.contains("clips")) {
      const Json& clips = options["clips"];
      if (!clips.is_object()) return InvalidInput(path, "options.clips", "must be an object");
      UnknownMembers(path, "options.clips", clips, {"max_error"}, reporter);
      if (clips.contains("max_error")) {
        const Json& value = clips["max_error"];
        if (!value.is_number() || !(value.get<double>() >= 0.0) || value.get<double>() > 0.1) {
          return InvalidInput(path, "options.clips.max_error",
                              "must be a number from 0 to 0.1 (a fraction of the bounding-box diagonal; 0 keeps every key)");
        }
        char text[32];
        const std::to_chars_result written = std::to_chars(text, text + sizeof(text), value.get<double>());
        manifest.writer_options["clips.max_error"] = std::string(text, written.ptr);
      }
    }
    if (options.contains("draco")) {
      const Json& draco = options["draco"];
      if (!draco.is_object()) return InvalidInput(path, "options.draco", "must be an object");
      const std::set<std::string> bits = {"position_bits", "normal_bits", "texcoord_bits", "generic_bits"};
      UnknownMembers(path, "options.draco", draco,
                     {"position_bits", "normal_bits", "texcoord_bits", "generic_bits", "decode_speed"}, reporter);
      if (draco.contains("decode_speed")) {
        const Json& value = draco["decode_speed"];
        if (!value.is_number_integer() || value.get<int64_t>() < 0 || value.get<int64_t>() > 10) {
          return InvalidInput(path, "options.draco.decode_speed", "must be a whole number from 0 to 10");
        }
        manifest.writer_options["draco.decode_speed"] = std::to_string(value.get<int64_t>());
      }
      for (const std::string& name : bits) {
        if (!draco.contains(name)) continue;
        const Json& value = draco[name];
        const int low = name == "generic_bits" ? 2 : 1;
        if (!value.is_number_integer() || value.get<int64_t>() < low || value.get<int64_t>() > 30) {
          return InvalidInput(path, "options.draco." + name, "must be a whole number of bits from " + std::to_string(low) + " to 30");
        }
        manifest.writer_options["draco." + name] = std::to_string(value.get<int64_t>());
      }
    }
  }
  return manifest;
}

StatusOr<CookSummary> CookManifest(PluginRegistry& registry, const std::string& manifest_path, const CookOptions& options,
                                   Reporter& reporter) {
  const auto start = Clock::now();
  RIGCOOK_ASSIGN_OR_RETURN(Prepared prepared, Prepare(registry, manifest_path, options.writer_options, reporter));
  const Manifest& manifest = prepared.manifest;
  std::error_code code;
  fs::create_directories(fs::path(manifest.output_dir) / ".rigcook", code);
  if (code) return IoError(manifest.output_dir, "cannot create the output folder: " + code.message());
  if (access(manifest.output_dir.c_str(), W_OK) != 0) return IoError(manifest.output_dir, "the output folder is not writable");
  if (!options.cache_dir.empty()) {
    fs::create_directories(options.cache_dir, code);
    if (code) return IoError(options.cache_dir, "cannot create the cache folder: " + code.message());
  }
  // The reference is read once; every plugin the cook needs is loaded before
  // the threads start, so they only read the registry.
  RIGCOOK_ASSIGN_OR_RETURN(const Scene reference, ReadScene(registry, manifest.reference, options.reader_options, reporter));
  RIGCOOK_RETURN_IF_ERROR(registry.Processor("rig_clone").status());
  RIGCOOK_RETURN_IF_ERROR(registry.WriterFor("variant.glb").status());
  // A variant without a reader fails on its own, with the registry's message.
  for (const ManifestVariant& variant : manifest.variants) (void)registry.ReaderFor(variant.asset);

  CookSummary summary;
  summary.variants.resize(manifest.variants.size());
  const unsigned hardware = std::max(1u, std::thread::hardware_concurrency());
  summary.jobs = options.jobs > 0 ? options.jobs : static_cast<int>(hardware);
  summary.jobs = std::max(1, std::min<int>(summary.jobs, static_cast<int>(std::max<size_t>(1, manifest.variants.size()))));
  std::atomic<size_t> next{0};
  CookState state;
  auto work = [&] {
    for (;;) {
      const size_t i = next.fetch_add(1);
      if (i >= manifest.variants.size()) return;
      VariantResult result = CookVariant(registry, manifest, reference, prepared.keyed[i], options);
      std::lock_guard<std::mutex> lock(state.mutex);
      summary.variants[i] = std::move(result);
      ++state.done;
      if (options.on_variant) options.on_variant(summary.variants[i], state.done, manifest.variants.size());
    }
  };
  std::vector<std::thread> threads;
  for (int t = 1; t < summary.jobs; ++t) threads.emplace_back(work);
  work();
  for (std::thread& thread : threads) thread.join();

  Json failed = Json::array();
  for (const VariantResult& result : summary.variants) {
    switch (result.outcome) {
      case CookOutcome::kCooked: summary.cooked.push_back(result.name); break;
      case CookOutcome::kSkipped: summary.skipped.push_back(result.name); break;
      case CookOutcome::kFromCache: summary.from_cache.push_back(result.name); break;
      case CookOutcome::kFailed:
        summary.failed.push_back(result.name);
        failed.push_back({{"name", result.name}, {"error", result.error}});
        break;
    }
    for (const auto& [stage, seconds] : result.stage_seconds) summary.stage_seconds[stage] += seconds;
  }
  summary.wall_seconds = std::chrono::duration<double>(Clock::now() - start).count();
  Json variants = Json::array();
  for (const VariantResult& result : summary.variants) {
    variants.push_back({{"name", result.name}, {"outcome", OutcomeName(result.outcome)}, {"key", result.key},
                        {"output", result.output}, {"seconds", result.seconds}});
  }
  const Json json = {{"manifest", manifest.path},    {"cooked", summary.cooked},   {"skipped", summary.skipped},
                     {"from_cache", summary.from_cache}, {"failed", failed},       {"stage_seconds", summary.stage_seconds},
                     {"wall_seconds", summary.wall_seconds}, {"jobs", summary.jobs}, {"variants", variants}};
  summary.summary_path = (fs::path(manifest.output_dir) / "cook_summary.json").string();
  RIGCOOK_RETURN_IF_ERROR(WriteTextAtomically(summary.summary_path, json.dump(2) + "\n"));
  return summary;
}

StatusOr<std::string> CookPlan(PluginRegistry& registry, const std::string& manifest_path, const std::string& cli_path,
                               Reporter& reporter, const std::map<std::string, std::string>& writer_options) {
  RIGCOOK_ASSIGN_OR_RETURN(Prepared prepared, Prepare(registry, manifest_path, writer_options, reporter));
  const Manifest& manifest = prepared.manifest;
  Json steps = Json::array();
  for (const KeyedVariant& keyed : prepared.keyed) {
    const ManifestVariant& variant = *keyed.variant;
    const std::string output = (fs::path(manifest.output_dir) / (variant.name + ".glb")).string();
    const std::string report = (fs::path(manifest.output_dir) / (variant.name + ".report.json")).string();
    const Json command = CloneCommand(manifest, variant, cli_path, {});
    Json inputs = {manifest.reference};
    if (!manifest.reference_landmarks.empty()) inputs.push_back(manifest.reference_landmarks);
    inputs.push_back(variant.asset);
    if (!variant.landmarks.empty()) inputs.push_back(variant.landmarks);
    for (const std::string& file : ReferencedFiles(manifest.reference)) inputs.push_back(file);
    for (const std::string& file : ReferencedFiles(variant.asset)) inputs.push_back(file);
    steps.push_back({{"name", variant.name}, {"key", keyed.key}, {"command", command}, {"inputs", inputs},
                     {"outputs", {output, report}}, {"error", keyed.error}});
  }
  return Json({{"manifest", manifest.path}, {"steps", steps}}).dump(2) + "\n";
}

}  // namespace rigcook
