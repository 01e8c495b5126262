// rigcook: the command line. See `rigcook --help` and SPEC.md.
//
// Exit status: 0 success, 1 a failure (one line on stderr names the file, the
// object and what is wrong), 2 a usage error.
#include <charconv>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <unistd.h>

#include <algorithm>

#include <filesystem>

#include <nlohmann/json.hpp>

#include "inspect.h"
#include "landmark_editor.h"
#include "preview.h"
#include "rigcook/cook.h"
#include "rigcook/file_io.h"
#include "rigcook/pipeline.h"
#include "rigcook/plugin_host.h"

namespace {

constexpr int kExitFailure = 1;
constexpr int kExitUsage = 2;

struct GlobalOptions {
  std::vector<std::string> plugin_folders;
  bool quiet = false;
  uint64_t max_input_bytes = uint64_t{2} << 30;

  // What every reader is told.
  rigcook::Options ReaderOptions() const { return {{"max_input_bytes", std::to_string(max_input_bytes)}}; }
};

int Fail(const rigcook::Status& status) {
  std::fprintf(stderr, "rigcook: error: %s\n", status.message().c_str());
  return status.code() == rigcook::StatusCode::kInvalidArgument ? kExitUsage : kExitFailure;
}

rigcook::Reporter MakeReporter(const GlobalOptions& global) {
  return rigcook::Reporter([quiet = global.quiet](rigcook::Severity severity, const std::string& file,
                                                  const std::string& object,
                                                  const std::string& message) {
    if (quiet) return;
    std::fprintf(stderr, "rigcook: %s%s\n", severity == rigcook::Severity::kInfo ? "" : "warning: ",
                 rigcook::FormatMessage(file, object, message).c_str());
  });
}

rigcook::PluginRegistry Discover(const GlobalOptions& global) {
  rigcook::PluginRegistry registry =
      rigcook::PluginRegistry::Discover(rigcook::DefaultPluginFolders(global.plugin_folders));
  if (!global.quiet) {
    for (const std::string& problem : registry.problems()) {
      std::fprintf(stderr, "rigcook: warning: %s\n", problem.c_str());
    }
  }
  return registry;
}

// The shortest text that reads back as the same double.
std::string ShortestNumber(double value) {
  char text[32];
  const std::to_chars_result written = std::to_chars(text, text + sizeof(text), value);
  return std::string(text, written.ptr);
}

// Draco quantization in bits, as convert and clone take it.
struct QuantizationOptions {
  int position_bits = 14, normal_bits = 10, texcoord_bits = 12, generic_bits = 12;
  int decode_speed = 0;
  double clip_error = 1e-4;
  std::string compression = "draco";

  void AddTo(CLI::App* command) {
    command->add_option("--position-bits", position_bits, "Draco position quantization")
        ->check(CLI::Range(1, 30))->capture_default_str();
    command->add_option("--normal-bits", normal_bits, "Draco normal quantization")
        ->check(CLI::Range(1, 30))->capture_default_str();
    command->add_option("--texcoord-bits", texcoord_bits, "Draco texcoord quantization")
        ->check(CLI::Range(1, 30))->capture_default_str();
    command->add_option("--generic-bits", generic_bits, "Draco quantization of skin weights")
        ->check(CLI::Range(2, 30))->capture_default_str();
    command->add_option("--draco-decode-speed", decode_speed,
                        "Draco decoding speed: 0 gives the smallest files, higher values decode faster and are larger")
        ->check(CLI::Range(0, 10))->capture_default_str();
    command->add_option("--clip-error", clip_error,
                        "Largest displacement of a skinned vertex that compacting the clips may cause, as a fraction "
                        "of the bounding-box diagonal (0: every key kept, as floats)")
        ->check(CLI::Range(0.0, 0.1))->capture_default_str();
    command->add_option("--compression", compression,
                        "draco: Draco-compressed meshes; none: plain accessors, for tools without a Draco decoder")
        ->check(CLI::IsMember({"draco", "none"}))->capture_default_str();
  }
  rigcook::Options WriterOptions() const {
    return {{"draco.position_bits", std::to_string(position_bits)},
            {"draco.normal_bits", std::to_string(normal_bits)},
            {"draco.texcoord_bits", std::to_string(texcoord_bits)},
            {"draco.generic_bits", std::to_string(generic_bits)},
            {"draco.decode_speed", std::to_string(decode_speed)},
            {"clips.max_error", ShortestNumber(clip_error)},
            {"compression", compression}};
  }
};

struct ConvertOptions {
  std::string input, output;
  QuantizationOptions quantization;
};

int RunConvert(const GlobalOptions& global, const ConvertOptions& options) {
  rigcook::PluginRegistry registry = Discover(global);
  rigcook::Reporter reporter = MakeReporter(global);
  const rigcook::Options writer_options = options.quantization.WriterOptions();
  const rigcook::Status status =
      rigcook::Convert(registry, options.input, options.output, global.ReaderOptions(), writer_options, reporter);
  if (!status.ok()) return Fail(status);
  return EXIT_SUCCESS;
}

int RunInspect(const GlobalOptions& global, const std::string& path) {
  rigcook::PluginRegistry registry = Discover(global);
  rigcook::Reporter reporter = MakeReporter(global);
  rigcook::StatusOr<rigcook::Scene> scene = rigcook::ReadScene(registry, path, global.ReaderOptions(), reporter);
  if (!scene.ok()) return Fail(scene.status());
  std::fputs(rigcook::cli::DescribeScene(*scene).c_str(), stdout);
  return EXIT_SUCCESS;
}

int RunPlugins(const GlobalOptions& global) {
  rigcook::PluginRegistry registry = Discover(global);
  if (registry.plugins().empty()) {
    std::printf("no plugins found; searched:\n");
    for (const std::string& folder : rigcook::DefaultPluginFolders(global.plugin_folders)) {
      std::printf("  %s\n", folder.c_str());
    }
    return EXIT_SUCCESS;
  }
  for (const rigcook::PluginManifest& plugin : registry.plugins()) {
    std::string kinds;
    if (plugin.kinds & RC_KIND_READER) kinds += "reader ";
    if (plugin.kinds & RC_KIND_PROCESSOR) kinds += "processor ";
    if (plugin.kinds & RC_KIND_WRITER) kinds += "writer ";
    std::string extensions;
    for (const std::string& extension : plugin.extensions) extensions += extension + " ";
    std::printf("%-18s %-8s %-20s %-12s %s\n", plugin.name.c_str(), plugin.version.c_str(),
                kinds.c_str(), extensions.c_str(), plugin.manifest_path.c_str());
  }
  return EXIT_SUCCESS;
}

struct CloneOptions {
  std::string reference, target, reference_landmarks, target_landmarks, out, report, reference_pose;
  QuantizationOptions quantization;
};

int RunClone(const GlobalOptions& global, const CloneOptions& options) {
  rigcook::PluginRegistry registry = Discover(global);
  rigcook::Reporter reporter = MakeReporter(global);
  rigcook::CloneRequest request;
  request.reference = options.reference;
  request.target = options.target;
  request.reference_landmarks = options.reference_landmarks;
  request.target_landmarks = options.target_landmarks;
  request.output = options.out;
  request.report = options.report;
  request.reference_pose = options.reference_pose;
  request.writer_options = options.quantization.WriterOptions();
  request.reader_options = global.ReaderOptions();
  const rigcook::Status status = rigcook::Clone(registry, request, reporter);
  if (!status.ok()) return Fail(status);
  return EXIT_SUCCESS;
}

int RunLandmarks(const GlobalOptions& global, const rigcook::LandmarksRequest& options) {
  rigcook::PluginRegistry registry = Discover(global);
  rigcook::Reporter reporter = MakeReporter(global);
  rigcook::LandmarksRequest request = options;
  request.reader_options = global.ReaderOptions();
  const rigcook::Status status = rigcook::PlaceLandmarks(registry, request, reporter);
  if (!status.ok()) return Fail(status);
  if (!global.quiet) std::printf("landmarks: wrote %s\n", request.output.c_str());
  return EXIT_SUCCESS;
}

struct CookCommandOptions {
  std::string manifest;
  int jobs = 0;
  bool force = false;
  std::string cache;
  std::string plan;
  bool previews = false;
  bool isolate = false;
  std::string compression;  // empty: as the manifest says
  std::map<std::string, std::string> WriterOptions() const {
    if (compression.empty()) return {};
    return {{"compression", compression}};
  }
};

int RunPreview(const std::string& glb, const std::string& png, const rigcook::cli::PreviewOptions& options) {
  const std::string error = rigcook::cli::RenderPreview(glb, png, options);
  if (!error.empty()) return Fail(rigcook::InvalidInput(glb, "preview", error));
  return EXIT_SUCCESS;
}

// Renders a preview beside each cooked (or unchanged) variant whose preview is
// missing or older than its .glb, and links them from the cook summary.
rigcook::Status AddPreviews(const rigcook::CookSummary& summary, bool quiet) {
  namespace fs = std::filesystem;
  RIGCOOK_ASSIGN_OR_RETURN(std::vector<uint8_t> bytes, rigcook::ReadFileBytes(summary.summary_path));
  nlohmann::json json = nlohmann::json::parse(bytes.begin(), bytes.end(), nullptr, false);
  if (!json.is_object() || !json.contains("variants")) return rigcook::Internal(summary.summary_path + ": unreadable summary");
  nlohmann::json previews = nlohmann::json::array();
  int rendered = 0;
  for (size_t i = 0; i < summary.variants.size(); ++i) {
    const rigcook::VariantResult& result = summary.variants[i];
    if (result.outcome == rigcook::CookOutcome::kFailed) continue;
    const std::string preview = (fs::path(result.output).parent_path() / (result.name + ".preview.png")).string();
    std::error_code code;
    const bool fresh = fs::exists(preview, code) && fs::last_write_time(preview, code) >= fs::last_write_time(result.output, code);
    if (!fresh) {
      const std::string error = rigcook::cli::RenderPreview(result.output, preview, {});
      if (!error.empty()) return rigcook::InvalidInput(result.output, "preview", error);
      ++rendered;
    }
    json["variants"][i]["preview"] = preview;
    previews.push_back(preview);
  }
  json["previews"] = previews;
  const std::string text = json.dump(2) + "\n";
  RIGCOOK_RETURN_IF_ERROR(rigcook::WriteFileAtomically(summary.summary_path, text.data(), text.size()));
  if (!quiet) std::printf("cook: %d previews rendered, %zu linked from %s\n", rendered, previews.size(), summary.summary_path.c_str());
  return rigcook::Status::Ok();
}

// Progress: a bar redrawn in place on a terminal, one line per variant otherwise.
void ReportProgress(const rigcook::VariantResult& result, size_t done, size_t total, bool terminal) {
  static const char* kOutcome[] = {"cooked", "skipped", "from cache", "FAILED"};
  const char* outcome = kOutcome[static_cast<int>(result.outcome)];
  if (terminal) {
    const int width = 30;
    const int filled = static_cast<int>(width * done / std::max<size_t>(1, total));
    std::fprintf(stderr, "\rcook [%.*s%*s] %zu/%zu %-24.24s %-10s", filled, "==============================",
                 width - filled, "", done, total, result.name.c_str(), outcome);
    if (done == total) std::fprintf(stderr, "\n");
  } else {
    std::fprintf(stderr, "cook: %zu/%zu %s %s (%.2f s)\n", done, total, result.name.c_str(), outcome, result.seconds);
  }
  std::fflush(stderr);
}

// This executable's path, for commands that run it again.
std::string SelfPath() {
  char self[4096] = {0};
  const ssize_t length = readlink("/proc/self/exe", self, sizeof(self) - 1);
  return length > 0 ? std::string(self, static_cast<size_t>(length)) : std::string("rigcook");
}

int RunCook(const GlobalOptions& global, const CookCommandOptions& options) {
  rigcook::PluginRegistry registry = Discover(global);
  rigcook::Reporter reporter = MakeReporter(global);
  if (!options.plan.empty()) {
    rigcook::StatusOr<std::string> plan = rigcook::CookPlan(registry, options.manifest, SelfPath(), reporter, options.WriterOptions());
    if (!plan.ok()) return Fail(plan.status());
    const rigcook::Status written = rigcook::WriteFileAtomically(options.plan, plan->data(), plan->size());
    if (!written.ok()) return Fail(written);
    return EXIT_SUCCESS;
  }
  rigcook::CookOptions cook;
  cook.jobs = options.jobs;
  cook.force = options.force;
  cook.cache_dir = options.cache;
  cook.reader_options = global.ReaderOptions();
  cook.writer_options = options.WriterOptions();
  if (options.isolate) cook.isolate_with = SelfPath();
  const bool terminal = isatty(STDERR_FILENO) != 0;
  if (!global.quiet) {
    cook.on_variant = [terminal](const rigcook::VariantResult& result, size_t done, size_t total) {
      ReportProgress(result, done, total, terminal);
    };
  }
  rigcook::StatusOr<rigcook::CookSummary> summary = rigcook::CookManifest(registry, options.manifest, cook, reporter);
  if (!summary.ok()) return Fail(summary.status());
  for (const rigcook::VariantResult& result : summary->variants) {
    if (result.outcome == rigcook::CookOutcome::kFailed) {
      std::fprintf(stderr, "rigcook: error: variant %s: %s\n", result.name.c_str(), result.error.c_str());
    }
  }
  if (options.previews) {
    const rigcook::Status previewed = AddPreviews(*summary, global.quiet);
    if (!previewed.ok()) return Fail(previewed);
  }
  if (!global.quiet) {
    std::printf("cook: %zu variants: %zu cooked, %zu unchanged, %zu from the cache, %zu failed in %.2f s (%d jobs); summary %s\n",
                summary->variants.size(), summary->cooked.size(), summary->skipped.size(), summary->from_cache.size(),
                summary->failed.size(), summary->wall_seconds, summary->jobs, summary->summary_path.c_str());
  }
  return summary->failed.empty() ? EXIT_SUCCESS : kExitFailure;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"rigcook: clones a reference character's rig (skeleton, skin weights and every "
               "animation clip) onto static meshes and cooks Draco-compressed skinned glTF."};
  app.set_version_flag("--version", std::string("rigcook ") + RIGCOOK_VERSION);
  app.require_subcommand(1);
  GlobalOptions global;
  app.add_option("--plugin-dir", global.plugin_folders,
                 "Also search this folder for plugins (repeatable; searched before "
                 "RIGCOOK_PLUGIN_PATH and the folder beside the executable)");
  app.add_flag("-q,--quiet", global.quiet, "Print errors only");
  app.add_option("--max-input-bytes", global.max_input_bytes,
                 "Refuse any input file (and any buffer or image it names) larger than this")
      ->check(CLI::Range(uint64_t{1}, uint64_t{1} << 40))->capture_default_str();

  ConvertOptions convert;
  CLI::App* convert_command = app.add_subcommand("convert", "Re-encode any supported input as Draco GLB");
  convert_command->add_option("IN", convert.input, "Input file (glTF, GLB, OBJ, or any format the Assimp reader opens: FBX, Collada, X, ...)")->required();
  convert_command->add_option("OUT", convert.output, "Output .glb")->required();
  convert.quantization.AddTo(convert_command);

  std::string preview_input, preview_png;
  rigcook::cli::PreviewOptions preview;
  CLI::App* preview_command = app.add_subcommand(
      "preview", "Render a cooked .glb headless: bind pose and skeleton, strongest-joint heat map, frames of the first clip");
  preview_command->add_option("GLB", preview_input, "Cooked .glb")->required();
  preview_command->add_option("--png", preview_png, "Output PNG")->required();
  preview_command->add_option("--frames", preview.frames, "Frames of the first clip")->check(CLI::Range(0, 64))->capture_default_str();
  preview_command->add_option("--panel-width", preview.panel_width, "Pixels per panel")->check(CLI::Range(32, 4096))->capture_default_str();
  preview_command->add_option("--panel-height", preview.panel_height, "Pixels per panel")->check(CLI::Range(32, 4096))->capture_default_str();

  std::string inspect_path;
  CLI::App* inspect_command = app.add_subcommand("inspect", "One-screen summary of a file");
  inspect_command->add_option("FILE", inspect_path, "File to inspect")->required();

  CLI::App* plugins_command = app.add_subcommand("plugins", "List the plugins found on the search path");

  CloneOptions clone;
  CLI::App* clone_command = app.add_subcommand("clone", "Clone the reference's rig onto a static target mesh");
  clone_command->add_option("--reference", clone.reference, "Rigged, animated reference (.glb/.gltf)")->required();
  clone_command->add_option("--target", clone.target, "Static target mesh (.obj/.glb/.gltf)")->required();
  clone_command->add_option("--reference-landmarks", clone.reference_landmarks, "Reference landmarks JSON");
  clone_command->add_option("--target-landmarks", clone.target_landmarks, "Target landmarks JSON");
  clone_command->add_option("--out", clone.out, "Output .glb")->required();
  clone_command->add_option("--report", clone.report, "Write a JSON report here");
  clone_command->add_option("--reference-pose", clone.reference_pose,
                            "Clone from the reference posed at this time of this clip (CLIP:SECONDS; CLIP a name or index)");
  clone.quantization.AddTo(clone_command);

  CookCommandOptions cook;
  CLI::App* cook_command = app.add_subcommand("cook", "Cook every variant of a manifest (unchanged ones are skipped)");
  cook_command->add_option("MANIFEST", cook.manifest, "Cook manifest JSON")->required();
  cook_command->add_option("--jobs", cook.jobs, "Parallel jobs (default: all cores)")->check(CLI::Range(1, 1024));
  cook_command->add_flag("--force", cook.force, "Cook even unchanged variants");
  cook_command->add_option("--cache", cook.cache,
                           "Shared content-addressed cache folder: outputs are taken from it and stored in it by key");
  cook_command->add_flag("--isolate", cook.isolate,
                         "Cook each variant in a process of its own (its hermetic rigcook clone command), so a crash "
                         "stays with its variant");
  cook_command->add_flag("--previews", cook.previews,
                         "Render NAME.preview.png beside each cooked variant (headless EGL) and link it from the summary");
  cook_command->add_option("--plan", cook.plan,
                           "Write each variant's hermetic rigcook clone command, inputs, outputs and key as JSON, and cook nothing");
  cook_command->add_option("--compression", cook.compression,
                           "draco or none (plain accessors); overrides the manifest's options.compression")
      ->check(CLI::IsMember({"draco", "none"}));

  rigcook::LandmarksRequest landmarks;
  CLI::App* landmarks_command = app.add_subcommand(
      "landmarks", "Place rigcook's standard humanoid landmarks on a mesh, for a person to check or edit");
  landmarks_command->add_option("MESH", landmarks.mesh, "Character mesh (rigged or static)");
  landmarks_command->add_option("--out", landmarks.output, "Output .landmarks.json");
  landmarks_command->add_option("--like", landmarks.like,
                                "A landmarks file (the names to place) or a rigged asset (its proportions)");
  rigcook::cli::EditorOptions editor;
  bool no_open = false;
  CLI::App* edit_command = landmarks_command->add_subcommand(
      "edit", "Serve the landmark editor (a web page on 127.0.0.1) for MESH; saves MESH.landmarks.json");
  edit_command->add_option("MESH", editor.mesh, "Character mesh (rigged or static)")->required();
  edit_command->add_option("--like", editor.like, "Another character (or its landmarks file) to show beside it");
  edit_command->add_option("--port", editor.port, "Port on 127.0.0.1 (0: any free one)")->check(CLI::Range(0, 65535));
  edit_command->add_flag("--no-open", no_open, "Do not start a browser; open the printed URL yourself");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    const int code = app.exit(error);
    return code == 0 ? EXIT_SUCCESS : kExitUsage;
  }
  if (*convert_command) return RunConvert(global, convert);
  if (*inspect_command) return RunInspect(global, inspect_path);
  if (*plugins_command) return RunPlugins(global);
  if (*clone_command) return RunClone(global, clone);
  if (*cook_command) return RunCook(global, cook);
  if (*edit_command) {
    rigcook::PluginRegistry registry = Discover(global);
    rigcook::Reporter reporter = MakeReporter(global);
    editor.open = !no_open;
    editor.three_dir = (std::filesystem::path(SelfPath()).parent_path() / "editor" / "three").string();
    editor.reader_options = global.ReaderOptions();
    return rigcook::cli::RunLandmarkEditor(registry, editor, reporter);
  }
  if (*landmarks_command) {
    if (landmarks.mesh.empty() || landmarks.output.empty()) {
      std::fprintf(stderr, "rigcook landmarks: MESH and --out are required (or: rigcook landmarks edit MESH)\n");
      return kExitUsage;
    }
    return RunLandmarks(global, landmarks);
  }
  if (*preview_command) return RunPreview(preview_input, preview_png, preview);
  return kExitUsage;
}
