// The C API of rigcook.h over the pipeline and the cook. Nothing C++ crosses
// it: statuses become codes, messages are kept in the context as C strings,
// and every exception is caught here.
#include "rigcook/rigcook.h"

#include <dlfcn.h>

#include <filesystem>
#include <string>
#include <vector>

#include "rigcook/cook.h"
#include "rigcook/pipeline.h"
#include "rigcook/plugin_host.h"

struct rigcook_context {
  rigcook::PluginRegistry registry;
  rigcook_context_desc desc{};
  std::string cache_dir;
  std::vector<std::string> messages;
  std::string last_error;
  std::string summary_path;
};

namespace {

rigcook_status ToStatus(const rigcook::Status& status) {
  switch (status.code()) {
    case rigcook::StatusCode::kOk: return RIGCOOK_OK;
    case rigcook::StatusCode::kInvalidArgument: return RIGCOOK_ERROR_INVALID_ARGUMENT;
    case rigcook::StatusCode::kInvalidInput:
    case rigcook::StatusCode::kNotFound: return RIGCOOK_ERROR_INPUT;
    case rigcook::StatusCode::kIoError: return RIGCOOK_ERROR_IO;
    case rigcook::StatusCode::kUnsupported: return RIGCOOK_ERROR_UNSUPPORTED;
    case rigcook::StatusCode::kInternal: return RIGCOOK_ERROR_INTERNAL;
  }
  return RIGCOOK_ERROR_INTERNAL;
}

// The folder holding this library (librigcook.so or the executable it is linked into).
std::string ModuleFolder() {
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&rigcook_api_version), &info) == 0 || info.dli_fname == nullptr) return {};
  std::error_code error;
  const std::filesystem::path module = std::filesystem::canonical(info.dli_fname, error);
  return error ? std::string() : module.parent_path().string();
}

// Starts a call: clears the last call's messages.
void Begin(rigcook_context* context) {
  context->messages.clear();
  context->last_error.clear();
}

void Message(rigcook_context* context, rigcook_severity severity, const std::string& text) {
  context->messages.push_back(text);
  if (context->desc.on_message) context->desc.on_message(context->desc.user, severity, context->messages.back().c_str());
}

rigcook_status Finish(rigcook_context* context, const rigcook::Status& status) {
  if (!status.ok()) {
    context->last_error = status.message();
    Message(context, RIGCOOK_SEVERITY_ERROR, context->last_error);
  }
  return ToStatus(status);
}

rigcook::Reporter MakeReporter(rigcook_context* context) {
  return rigcook::Reporter([context](rigcook::Severity severity, const std::string& file, const std::string& object,
                                     const std::string& message) {
    Message(context, severity == rigcook::Severity::kInfo ? RIGCOOK_SEVERITY_INFO : RIGCOOK_SEVERITY_WARNING,
            rigcook::FormatMessage(file, object, message));
  });
}

std::string Text(const char* text) { return text ? std::string(text) : std::string(); }

}  // namespace

extern "C" {

uint32_t rigcook_api_version(void) { return RIGCOOK_API_VERSION; }

const char* rigcook_version_string(void) { return RIGCOOK_VERSION; }

rigcook_status rigcook_context_create(const rigcook_context_desc* desc, rigcook_context** context) {
  if (context == nullptr) return RIGCOOK_ERROR_INVALID_ARGUMENT;
  *context = nullptr;
  if (desc == nullptr || desc->struct_size < sizeof(rigcook_context_desc) ||
      (desc->plugin_folder_count > 0 && desc->plugin_folders == nullptr) || desc->jobs < 0) {
    return RIGCOOK_ERROR_INVALID_ARGUMENT;
  }
  try {
    std::vector<std::string> folders;
    for (size_t i = 0; i < desc->plugin_folder_count; ++i) {
      if (desc->plugin_folders[i] == nullptr) return RIGCOOK_ERROR_INVALID_ARGUMENT;
      folders.emplace_back(desc->plugin_folders[i]);
    }
    folders = rigcook::DefaultPluginFolders(folders);
    const std::string own = ModuleFolder();
    if (!own.empty()) folders.push_back(own + "/plugins");
    auto created = new rigcook_context{rigcook::PluginRegistry::Discover(folders), *desc, Text(desc->cache_dir), {}, {}, {}};
    created->desc.cache_dir = nullptr;  // kept as a string
    for (const std::string& problem : created->registry.problems()) Message(created, RIGCOOK_SEVERITY_WARNING, problem);
    *context = created;
    return RIGCOOK_OK;
  } catch (...) {
    return RIGCOOK_ERROR_INTERNAL;
  }
}

void rigcook_context_destroy(rigcook_context* context) { delete context; }

rigcook_status rigcook_clone(rigcook_context* context, const rigcook_clone_desc* desc) {
  if (context == nullptr) return RIGCOOK_ERROR_INVALID_ARGUMENT;
  Begin(context);
  if (desc == nullptr || desc->struct_size < sizeof(rigcook_clone_desc) || desc->reference == nullptr ||
      desc->target == nullptr || desc->output == nullptr) {
    return Finish(context, rigcook::InvalidArgument("rigcook_clone: reference, target and output are required"));
  }
  try {
    rigcook::Reporter reporter = MakeReporter(context);
    rigcook::CloneRequest request;
    request.reference = desc->reference;
    request.reference_landmarks = Text(desc->reference_landmarks);
    request.target = desc->target;
    request.target_landmarks = Text(desc->target_landmarks);
    request.output = desc->output;
    request.report = Text(desc->report);
    return Finish(context, rigcook::Clone(context->registry, request, reporter));
  } catch (const std::exception& error) {
    return Finish(context, rigcook::Internal(std::string("rigcook_clone: ") + error.what()));
  }
}

rigcook_status rigcook_cook_manifest(rigcook_context* context, const char* manifest_path, rigcook_cook_result* result) {
  if (context == nullptr) return RIGCOOK_ERROR_INVALID_ARGUMENT;
  Begin(context);
  if (manifest_path == nullptr || (result != nullptr && result->struct_size < sizeof(rigcook_cook_result))) {
    return Finish(context, rigcook::InvalidArgument("rigcook_cook_manifest: a manifest path is required"));
  }
  try {
    rigcook::Reporter reporter = MakeReporter(context);
    rigcook::CookOptions options;
    options.jobs = context->desc.jobs;
    options.force = context->desc.force != 0;
    options.cache_dir = context->cache_dir;
    rigcook::StatusOr<rigcook::CookSummary> summary =
        rigcook::CookManifest(context->registry, manifest_path, options, reporter);
    if (!summary.ok()) return Finish(context, summary.status());
    context->summary_path = summary->summary_path;
    for (const rigcook::VariantResult& variant : summary->variants) {
      if (variant.outcome == rigcook::CookOutcome::kFailed) {
        Message(context, RIGCOOK_SEVERITY_ERROR, "variant " + variant.name + ": " + variant.error);
      }
    }
    if (result != nullptr) {
      result->variants = static_cast<uint32_t>(summary->variants.size());
      result->cooked = static_cast<uint32_t>(summary->cooked.size());
      result->skipped = static_cast<uint32_t>(summary->skipped.size());
      result->from_cache = static_cast<uint32_t>(summary->from_cache.size());
      result->failed = static_cast<uint32_t>(summary->failed.size());
      result->wall_seconds = summary->wall_seconds;
      result->summary_path = context->summary_path.c_str();
    }
    if (!summary->failed.empty()) {
      context->last_error = std::to_string(summary->failed.size()) + " of " + std::to_string(summary->variants.size()) +
                            " variants failed; see " + context->summary_path;
      return RIGCOOK_ERROR_PARTIAL;
    }
    return RIGCOOK_OK;
  } catch (const std::exception& error) {
    return Finish(context, rigcook::Internal(std::string("rigcook_cook_manifest: ") + error.what()));
  }
}

size_t rigcook_message_count(const rigcook_context* context) { return context ? context->messages.size() : 0; }

const char* rigcook_message(const rigcook_context* context, size_t index) {
  if (context == nullptr || index >= context->messages.size()) return "";
  return context->messages[index].c_str();
}

const char* rigcook_last_error(const rigcook_context* context) { return context ? context->last_error.c_str() : ""; }

}  // extern "C"
