// rigcook/cook.h: cooking a manifest (SPEC.md): every variant of a reference
// character cloned and written as a Draco GLB, in parallel, incrementally.
//
// Each variant has a cache key: the SHA-256 of everything its output depends
// on (the reference's and the variant's bytes with the files they reference,
// both landmarks files, the cook options, and the bytes of the cooker and of
// every plugin library). A variant whose key and output are unchanged since
// its last cook is skipped. With a shared cache folder (`cache_dir`), outputs
// are also stored there by key, content-addressed, so that another output
// folder, checkout or machine with the same inputs copies them instead of
// cooking. Every file is written under a temporary name and renamed, so an
// interrupted cook leaves each output, cache entry and record complete or
// absent. Outputs do not depend on `jobs`.
//
//   rigcook::PluginRegistry registry = rigcook::PluginRegistry::Discover(folders);
//   rigcook::CookOptions options;
//   options.jobs = 4;
//   rigcook::StatusOr<rigcook::CookSummary> summary =
//       rigcook::CookManifest(registry, "characters/crowd.manifest.json", options);
//   if (!summary.ok()) { /* the manifest itself is bad */ }
//   else if (!summary->failed.empty()) { /* some variants failed; the others are cooked */ }
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "rigcook/plugin_host.h"
#include "rigcook/status.h"

namespace rigcook {

struct ManifestVariant {
  std::string name;       // a file name: letters, digits, '_', '-', '.'; unique
  std::string asset;      // resolved against the manifest's folder
  std::string landmarks;  // resolved; default beside the asset; empty: placed automatically
  // Optional CLIP:SECONDS: clone from the reference posed at that time of
  // that clip (as clone --reference-pose), for a variant modelled in that pose.
  std::string reference_pose;
};

struct Manifest {
  std::string path;  // the manifest file
  std::string reference, reference_landmarks;  // reference_landmarks empty: placed automatically
  std::vector<ManifestVariant> variants;
  std::string output_dir;                          // resolved; default "cooked"
  std::map<std::string, std::string> writer_options;  // draco.position_bits...
};

// Parses a manifest file. Errors name the file and the member at fault: no
// reference, a variant named twice or with an unsafe name, wrong types,
// quantization bits out of range, unknown members.
StatusOr<Manifest> ReadManifest(const std::string& path, Reporter& reporter);

// What happened to one variant.
enum class CookOutcome { kCooked, kSkipped, kFromCache, kFailed };

struct VariantResult {
  std::string name;
  CookOutcome outcome = CookOutcome::kFailed;
  std::string key;      // hex SHA-256
  std::string output;   // the .glb
  std::string error;    // when failed
  double seconds = 0;   // wall time of this variant
  std::map<std::string, double> stage_seconds;  // from its report, when cooked
};

struct CookSummary {
  std::vector<VariantResult> variants;  // in manifest order
  std::vector<std::string> cooked, skipped, from_cache, failed;
  std::map<std::string, double> stage_seconds;  // summed over the cooked variants
  double wall_seconds = 0;
  int jobs = 1;
  std::string summary_path;  // output_dir/cook_summary.json
};

struct CookOptions {
  int jobs = 0;           // 0: every core
  bool force = false;     // cook even unchanged variants
  std::string cache_dir;  // shared content-addressed cache; empty: none
  std::map<std::string, std::string> reader_options;  // e.g. max_input_bytes
  // Writer options over the manifest's (e.g. {"compression", "none"}); part of
  // every variant's key.
  std::map<std::string, std::string> writer_options;
  // A rigcook executable: each variant is then cooked by running its hermetic
  // command (CookPlan) in a process of its own, so that even a crash stays
  // with its variant. Empty: in this process's threads, sharing one read of
  // the reference (faster).
  std::string isolate_with;
  // Called from the cooking threads (serialized) after each variant.
  std::function<void(const VariantResult& result, size_t done, size_t total)> on_variant;
};

// Cooks every variant. Fails only when the manifest or the reference cannot be
// used at all; a failing variant is reported in the summary and does not stop
// the others. Writes output_dir/<name>.glb, <name>.report.json and
// cook_summary.json, and records each cooked variant's key under
// output_dir/.rigcook/.
StatusOr<CookSummary> CookManifest(PluginRegistry& registry, const std::string& manifest_path, const CookOptions& options,
                                   Reporter& reporter);

// Each variant's cook as one hermetic command (`rigcook clone ...`) with its
// declared inputs and outputs and its key, as JSON, for a distributed build
// executor to schedule.
StatusOr<std::string> CookPlan(PluginRegistry& registry, const std::string& manifest_path, const std::string& cli_path,
                               Reporter& reporter, const std::map<std::string, std::string>& writer_options = {});

}  // namespace rigcook
