// rigcook/plugin_sdk.h: writing a rigcook plugin in C++.
//
// A plugin implements up to three functions on the C++ scene model and hands
// them to RIGCOOK_PLUGIN; the SDK turns them into the C ABI of plugin_abi.h:
// scenes are converted at the boundary, a returned Status becomes an error report
// plus a status code, and no exception escapes (one that would is reported as an
// internal error).
//
//   #include "rigcook/plugin_sdk.h"
//
//   namespace {
//   rigcook::StatusOr<rigcook::Scene> ReadObj(const std::string& path,
//                                             const rigcook::plugin::Options& options,
//                                             rigcook::plugin::Host& host) {
//     rigcook::Scene scene;
//     ...                      // fill it; host.Warn(path, "face 12", "degenerate, dropped")
//     return scene;
//   }
//   }  // namespace
//
//   RIGCOOK_PLUGIN(ReadObj, nullptr, nullptr)
//
// The build (rigcook_add_plugin in cmake/RigcookPlugin.cmake) defines
// RIGCOOK_PLUGIN_NAME and RIGCOOK_VERSION and writes the plugin.json.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "rigcook/plugin_abi.h"
#include "rigcook/scene.h"
#include "rigcook/status.h"

namespace rigcook::plugin {

using Options = std::map<std::string, std::string>;

// The host's reporting callback, for warnings and notes during a call.
class ReportLog;

class Host {
 public:
  explicit Host(const rc_host* host) : host_(host) {}

  void Warn(const std::string& file, const std::string& object, const std::string& message) const;
  void Info(const std::string& file, const std::string& object, const std::string& message) const;
  void Error(const std::string& message) const;

 private:
  friend class ReportLog;  // passes reports on as they came
  void Report(int32_t severity, const std::string& file, const std::string& object,
              const std::string& message) const;
  const rc_host* host_;
};

// A report as a host received it.
struct Report {
  int32_t severity = 0;  // RC_SEVERITY_*
  std::string file, object, message;
};

// A host that keeps its reports, to pass them on later or not: for work whose
// messages count only if its result is kept (a clone pass a later one may
// replace, an import in a helper process).
class ReportLog {
 public:
  ReportLog();
  ReportLog(const ReportLog&) = delete;
  ReportLog& operator=(const ReportLog&) = delete;

  Host& host() { return host_; }
  const std::vector<Report>& reports() const { return reports_; }
  // Each report to host, in order, with its severity.
  void ForwardTo(const Host& host) const;

 private:
  std::vector<Report> reports_;
  rc_host sink_;
  Host host_;
};

using ReadFunction = StatusOr<Scene> (*)(const std::string& path, const Options& options,
                                         Host& host);
using ProcessFunction = StatusOr<Scene> (*)(const std::vector<Scene>& inputs,
                                            const Options& options, Host& host);
using WriteFunction = Status (*)(const Scene& scene, const std::string& path,
                                 const Options& options, Host& host);

struct Functions {
  ReadFunction read = nullptr;
  ProcessFunction process = nullptr;
  WriteFunction write = nullptr;
};

// Builds the rc_plugin for this plugin; call once, from the entry point.
const rc_plugin* Describe(const char* name, const char* version, Functions functions);

// Typed option lookup: the option's value, or fallback when it is absent.
// A present but malformed value is an error naming the key.
StatusOr<int> IntegerOption(const Options& options, const std::string& key, int fallback,
                            int minimum, int maximum);
StatusOr<double> NumberOption(const Options& options, const std::string& key, double fallback,
                              double minimum, double maximum);

}  // namespace rigcook::plugin

#define RIGCOOK_PLUGIN(read_function, process_function, write_function)                  \
  extern "C" RIGCOOK_PLUGIN_EXPORT const rc_plugin* rigcook_plugin_entry(void) {          \
    static const rc_plugin* plugin = ::rigcook::plugin::Describe(                         \
        RIGCOOK_PLUGIN_NAME, RIGCOOK_VERSION,                                             \
        ::rigcook::plugin::Functions{read_function, process_function, write_function});   \
    return plugin;                                                                        \
  }
