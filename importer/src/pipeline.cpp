#include "rigcook/pipeline.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <optional>

#include "rigcook/file_io.h"

#include <nlohmann/json.hpp>

namespace rigcook {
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
  const std::string temporary = TemporaryPathBeside(path);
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

std::string DefaultLandmarksPath(const std::string& asset) {
  return (std::filesystem::path(asset).replace_extension(".landmarks.json")).string();
}

std::string LandmarksBeside(const std::string& asset) {
  const std::string path = DefaultLandmarksPath(asset);
  std::error_code error;
  return std::filesystem::exists(path, error) ? path : std::string();
}

namespace {

// Fills in the default landmarks files beside the assets; where there is
// none, the landmark stays empty and the clone places them automatically.
StatusOr<CloneRequest> ResolveLandmarks(const CloneRequest& request) {
  CloneRequest resolved = request;
  for (auto [landmarks, asset] : {std::pair{&resolved.reference_landmarks, &request.reference},
                                  std::pair{&resolved.target_landmarks, &request.target}}) {
    if (!landmarks->empty()) {
      std::error_code error;
      if (!std::filesystem::exists(*landmarks, error)) return NotFound(*landmarks, "no such landmarks file");
      continue;
    }
    *landmarks = LandmarksBeside(*asset);
  }
  return resolved;
}

Status CheckCloneOutputs(PluginRegistry& registry, const CloneRequest& resolved) {
  std::vector<std::string> inputs = {resolved.reference, resolved.target};
  for (const std::string* landmarks : {&resolved.reference_landmarks, &resolved.target_landmarks}) {
    if (!landmarks->empty()) inputs.push_back(*landmarks);
  }
  RIGCOOK_RETURN_IF_ERROR(CheckOutputPath(resolved.output, inputs));
  if (!resolved.report.empty()) RIGCOOK_RETURN_IF_ERROR(CheckOutputPath(resolved.report, inputs));
  RIGCOOK_RETURN_IF_ERROR(registry.WriterFor(resolved.output).status());
  return registry.Processor("rig_clone").status();
}

// The clone of a request, with the reference and the target read unless
// given.
Status CloneGiven(PluginRegistry& registry, const CloneRequest& request, const Scene* given_reference,
                  const Scene* given_target, Reporter& reporter) {
  RIGCOOK_ASSIGN_OR_RETURN(const CloneRequest resolved, ResolveLandmarks(request));
  RIGCOOK_RETURN_IF_ERROR(CheckCloneOutputs(registry, resolved));
  RIGCOOK_ASSIGN_OR_RETURN(LoadedPlugin * processor, registry.Processor("rig_clone"));
  std::optional<Scene> read_reference, read_target;
  if (given_reference == nullptr) {
    RIGCOOK_ASSIGN_OR_RETURN(read_reference, ReadScene(registry, resolved.reference, resolved.reader_options, reporter));
  }
  if (given_target == nullptr) {
    RIGCOOK_ASSIGN_OR_RETURN(read_target, ReadScene(registry, resolved.target, resolved.reader_options, reporter));
  }
  const Scene& reference = given_reference != nullptr ? *given_reference : *read_reference;
  const Scene& target = given_target != nullptr ? *given_target : *read_target;

  Options options;
  if (!resolved.reference_landmarks.empty()) options["reference_landmarks"] = resolved.reference_landmarks;
  if (!resolved.target_landmarks.empty()) options["target_landmarks"] = resolved.target_landmarks;
  const std::string report_draft = resolved.report.empty() ? std::string() : TemporaryPathBeside(resolved.report);
  if (!report_draft.empty()) options["report"] = report_draft;
  if (!resolved.reference_pose.empty()) options["reference_pose"] = resolved.reference_pose;
  StatusOr<Scene> cloned = CallProcess(*processor, {&reference, &target}, options, reporter);
  Status status = cloned.status();
  if (status.ok()) status = cloned->Validate();
  if (status.ok()) status = WriteSceneAtomically(registry, *cloned, resolved.output, resolved.writer_options, reporter);
  if (status.ok() && !report_draft.empty()) {
    // The plugin wrote its findings; add every warning of the whole run.
    StatusOr<std::vector<uint8_t>> bytes = ReadFileBytes(report_draft);
    status = bytes.status();
    if (status.ok()) {
      nlohmann::json report = nlohmann::json::parse(bytes->begin(), bytes->end(), nullptr, false);
      if (!report.is_object()) report = nlohmann::json::object();
      report["warnings"] = reporter.warnings();
      report["output"] = resolved.output;
      const std::string text = report.dump(2) + "\n";
      status = WriteFileAtomically(resolved.report, text.data(), text.size());
    }
  }
  if (!report_draft.empty()) std::remove(report_draft.c_str());
  return status;
}

}  // namespace

Status Clone(PluginRegistry& registry, const CloneRequest& request, Reporter& reporter) {
  return CloneGiven(registry, request, nullptr, nullptr, reporter);
}

Status CloneWithReference(PluginRegistry& registry, const Scene& reference, const CloneRequest& request,
                          Reporter& reporter) {
  return CloneGiven(registry, request, &reference, nullptr, reporter);
}

Status CloneScenes(PluginRegistry& registry, const Scene& reference, const Scene& target, const CloneRequest& request,
                   Reporter& reporter) {
  return CloneGiven(registry, request, &reference, &target, reporter);
}

namespace {

bool EndsWith(const std::string& text, const std::string& suffix) {
  return text.size() >= suffix.size() && text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

std::string AssetBesideLandmarks(PluginRegistry& registry, const std::string& landmarks) {
  const std::string suffix = ".landmarks.json";
  if (landmarks.size() <= suffix.size() || !EndsWith(landmarks, suffix)) return std::string();
  const std::string stem = landmarks.substr(0, landmarks.size() - suffix.size());
  // Every extension a reader plugin declares: the common ones first, in this
  // order (a hero.glb beside a hero.fbx is the one meant), then the others in
  // the registry's order.
  std::vector<std::string> extensions = {".glb", ".gltf", ".obj", ".fbx", ".dae", ".x", ".blend"};
  std::vector<std::string> declared;
  for (const PluginManifest& plugin : registry.plugins()) {
    if ((plugin.kinds & RC_KIND_READER) != 0) declared.insert(declared.end(), plugin.extensions.begin(), plugin.extensions.end());
  }
  for (const std::string& extension : declared) {
    if (std::find(extensions.begin(), extensions.end(), extension) == extensions.end()) extensions.push_back(extension);
  }
  for (const std::string& extension : extensions) {
    std::error_code error;
    if (std::find(declared.begin(), declared.end(), extension) != declared.end() &&
        std::filesystem::exists(stem + extension, error)) {
      return stem + extension;
    }
  }
  return std::string();
}

StatusOr<LikeInputs> ResolveLike(PluginRegistry& registry, const std::string& like) {
  LikeInputs inputs;
  if (like.empty()) return inputs;
  std::error_code error;
  if (!std::filesystem::exists(like, error)) return NotFound(like, "--like: no such file");
  if (EndsWith(like, ".json")) {
    inputs.landmarks = like;
    inputs.asset = AssetBesideLandmarks(registry, like);
  } else {
    inputs.asset = like;
    inputs.landmarks = LandmarksBeside(like);
  }
  return inputs;
}

Status PlaceLandmarksOn(PluginRegistry& registry, const Scene& scene, const Scene* like, const std::string& like_landmarks,
                        const std::string& output, Reporter& reporter) {
  RIGCOOK_ASSIGN_OR_RETURN(LoadedPlugin * processor, registry.Processor("rig_clone"));
  const std::string draft = TemporaryPathBeside(output);
  Options options = {{"operation", "place_landmarks"}, {"landmarks_out", draft}};
  if (!like_landmarks.empty()) options["like_landmarks"] = like_landmarks;
  std::vector<const Scene*> scenes = {&scene};
  if (like != nullptr) scenes.push_back(like);
  Status status = CallProcess(*processor, scenes, options, reporter).status();
  if (status.ok() && std::rename(draft.c_str(), output.c_str()) != 0) {
    status = IoError(output, "cannot rename the finished landmarks into place");
  }
  std::remove(draft.c_str());
  return status;
}

Status PlaceLandmarks(PluginRegistry& registry, const LandmarksRequest& request, Reporter& reporter) {
  std::vector<std::string> inputs = {request.mesh};
  if (!request.like.empty()) inputs.push_back(request.like);
  RIGCOOK_RETURN_IF_ERROR(CheckOutputPath(request.output, inputs));
  RIGCOOK_RETURN_IF_ERROR(registry.Processor("rig_clone").status());
  RIGCOOK_ASSIGN_OR_RETURN(const LikeInputs like, ResolveLike(registry, request.like));
  RIGCOOK_ASSIGN_OR_RETURN(const Scene scene, ReadScene(registry, request.mesh, request.reader_options, reporter));
  std::optional<Scene> like_scene;
  if (!like.asset.empty()) {
    RIGCOOK_ASSIGN_OR_RETURN(like_scene, ReadScene(registry, like.asset, request.reader_options, reporter));
  }
  return PlaceLandmarksOn(registry, scene, like_scene ? &*like_scene : nullptr, like.landmarks, request.output, reporter);
}

}  // namespace rigcook
