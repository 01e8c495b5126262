// The C++ side of a plugin: wraps the plugin's functions in the C ABI.
#include "rigcook/plugin_sdk.h"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <memory>

#include "rigcook/scene_abi.h"

namespace rigcook::plugin {
namespace {

Functions g_functions;
rc_plugin g_plugin = {};

Options ToOptions(const rc_options* options) {
  Options result;
  if (options == nullptr || options->items == nullptr) return result;
  for (uint32_t i = 0; i < options->count; ++i) {
    const rc_option& option = options->items[i];
    if (option.key != nullptr) result[option.key] = option.value ? option.value : "";
  }
  return result;
}

int32_t Fail(const Host& host, const Status& status) {
  host.Error(status.message());
  return ToStatusCode(status.code());
}

// Runs body, turning an escaping exception into an internal error report.
template <typename Body>
int32_t Guarded(const Host& host, Body body) {
  try {
    return body();
  } catch (const std::bad_alloc&) {
    return Fail(host, Internal("out of memory"));
  } catch (const std::exception& exception) {
    return Fail(host, Internal(std::string("unexpected exception: ") + exception.what()));
  } catch (...) {
    return Fail(host, Internal("unexpected exception"));
  }
}

int32_t Hand(StatusOr<Scene> result, const Host& host, rc_scene_out* out) {
  if (!result.ok()) return Fail(host, result.status());
  auto owned = std::make_unique<OwnedScene>(std::move(result).value());
  out->scene = owned->view.get();
  out->owner = owned.release();
  return RC_OK;
}

int32_t ReadEntry(const rc_host* host_abi, const char* path, const rc_options* options,
                  rc_scene_out* out) {
  Host host(host_abi);
  if (path == nullptr || out == nullptr) return Fail(host, InvalidArgument("read: NULL argument"));
  *out = {};
  return Guarded(host, [&] {
    return Hand(g_functions.read(path, ToOptions(options), host), host, out);
  });
}

int32_t ProcessEntry(const rc_host* host_abi, const rc_scene* const* inputs, uint32_t input_count,
                     const rc_options* options, rc_scene_out* out) {
  Host host(host_abi);
  if ((inputs == nullptr && input_count != 0) || out == nullptr) {
    return Fail(host, InvalidArgument("process: NULL argument"));
  }
  *out = {};
  return Guarded(host, [&] {
    std::vector<Scene> scenes;
    for (uint32_t i = 0; i < input_count; ++i) {
      if (inputs[i] == nullptr) return Fail(host, InvalidArgument("process: NULL input scene"));
      StatusOr<Scene> scene = SceneFromView(*inputs[i]);
      if (!scene.ok()) return Fail(host, scene.status());
      scenes.push_back(std::move(scene).value());
    }
    return Hand(g_functions.process(scenes, ToOptions(options), host), host, out);
  });
}

int32_t WriteEntry(const rc_host* host_abi, const rc_scene* scene_abi, const char* path,
                   const rc_options* options) {
  Host host(host_abi);
  if (scene_abi == nullptr || path == nullptr) {
    return Fail(host, InvalidArgument("write: NULL argument"));
  }
  return Guarded(host, [&] {
    StatusOr<Scene> scene = SceneFromView(*scene_abi);
    if (!scene.ok()) return Fail(host, scene.status());
    Status status = g_functions.write(*scene, path, ToOptions(options), host);
    return status.ok() ? static_cast<int32_t>(RC_OK) : Fail(host, status);
  });
}

void ReleaseEntry(rc_scene_out* out) {
  if (out == nullptr) return;
  delete static_cast<OwnedScene*>(out->owner);
  out->owner = nullptr;
  out->scene = nullptr;
}

}  // namespace

void Host::Report(int32_t severity, const std::string& file, const std::string& object,
                  const std::string& message) const {
  if (host_ == nullptr || host_->report == nullptr) return;
  host_->report(host_->context, severity, file.c_str(), object.c_str(), message.c_str());
}

ReportLog::ReportLog()
    : sink_{RIGCOOK_PLUGIN_ABI_VERSION, &reports_,
            [](void* context, int32_t severity, const char* file, const char* object, const char* message) {
              static_cast<std::vector<plugin::Report>*>(context)->push_back(
                  {severity, file ? file : "", object ? object : "", message ? message : ""});
            }},
      host_(&sink_) {}

void ReportLog::ForwardTo(const Host& host) const {
  for (const plugin::Report& report : reports_) host.Report(report.severity, report.file, report.object, report.message);
}

void Host::Warn(const std::string& file, const std::string& object,
                const std::string& message) const {
  Report(RC_SEVERITY_WARNING, file, object, message);
}

void Host::Info(const std::string& file, const std::string& object,
                const std::string& message) const {
  Report(RC_SEVERITY_INFO, file, object, message);
}

void Host::Error(const std::string& message) const {
  Report(RC_SEVERITY_ERROR, "", "", message);
}

const rc_plugin* Describe(const char* name, const char* version, Functions functions) {
  g_functions = functions;
  g_plugin.abi_version = RIGCOOK_PLUGIN_ABI_VERSION;
  g_plugin.struct_size = sizeof(rc_plugin);
  g_plugin.name = name;
  g_plugin.version = version;
  uint32_t kinds = 0;
  if (functions.read) kinds |= RC_KIND_READER;
  if (functions.process) kinds |= RC_KIND_PROCESSOR;
  if (functions.write) kinds |= RC_KIND_WRITER;
  g_plugin.kinds = kinds;
  g_plugin.read = functions.read ? ReadEntry : nullptr;
  g_plugin.process = functions.process ? ProcessEntry : nullptr;
  g_plugin.write = functions.write ? WriteEntry : nullptr;
  g_plugin.release = ReleaseEntry;
  return &g_plugin;
}

StatusOr<int> IntegerOption(const Options& options, const std::string& key, int fallback,
                            int minimum, int maximum) {
  auto it = options.find(key);
  if (it == options.end()) return fallback;
  const std::string& text = it->second;
  char* end = nullptr;
  errno = 0;
  const long value = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || errno != 0 || value < minimum || value > maximum) {
    return InvalidArgument("option " + key + " = '" + text + "': expected a whole number from " +
                           std::to_string(minimum) + " to " + std::to_string(maximum));
  }
  return static_cast<int>(value);
}

namespace {

std::string ShortestNumber(double value) {
  char text[32];
  const std::to_chars_result written = std::to_chars(text, text + sizeof(text), value);
  return std::string(text, written.ptr);
}

}  // namespace

StatusOr<double> NumberOption(const Options& options, const std::string& key, double fallback,
                              double minimum, double maximum) {
  auto it = options.find(key);
  if (it == options.end()) return fallback;
  const std::string& text = it->second;
  double value = 0.0;
  const std::from_chars_result parsed = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || parsed.ec != std::errc() || parsed.ptr != text.data() + text.size() || !std::isfinite(value) ||
      value < minimum || value > maximum) {
    return InvalidArgument("option " + key + " = '" + text + "': expected a number from " + ShortestNumber(minimum) +
                           " to " + ShortestNumber(maximum));
  }
  return value;
}

}  // namespace rigcook::plugin
