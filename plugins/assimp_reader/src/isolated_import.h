// Runs an import in a process of its own, so that a crash, a runaway
// allocation or a hang inside the third-party parser becomes an error for that
// one file rather than the end of the host (an engine's import hook, a cook of
// many variants in threads).
//
// The helper executable (rigcook_assimp_import, installed beside the plugin)
// is started with fork and exec, under a data-size limit (RLIMIT_DATA; not for
// sanitizer builds, whose allocators it would break) and a time limit
// (SIGALRM). It writes the scene or the error, with its reports, to its
// standard output; the parent replays the reports to its own host. The wire
// format is private to this plugin and read with every length checked.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "rigcook/plugin_sdk.h"
#include "rigcook/scene.h"
#include "rigcook/status.h"

namespace rigcook::assimp {

struct IsolationLimits {
  uint64_t max_data_bytes = uint64_t{8} << 30;  // the child's heap and anonymous maps
  unsigned max_seconds = 300;
};

// The helper's environment: the parent's, with glibc's allocator asked to
// back its heap with transparent huge pages (GLIBC_TUNABLES
// glibc.malloc.hugetlb=1, appended to any tunables already set, never
// overriding one the user chose). A text parser's many small allocations
// otherwise spend as long in first-touch page faults as in parsing: a
// 3 MB ASCII FBX imports 2.5x faster. Where huge pages are off, nothing changes.
std::vector<std::string> HelperEnvironment(const char* const* parent);

// Runs command (the helper and its arguments) and reads its result. file
// names the input in errors ("took over 300 s", "crashed (signal 11)").
StatusOr<Scene> ImportIsolated(const std::string& file, const IsolationLimits& limits,
                               const std::vector<std::string>& command, plugin::Host& host);

// The helper's side: runs import with a host that records reports, and writes
// the result to standard output. Returns the helper's exit status.
int RunImportHelper(const std::function<StatusOr<Scene>(plugin::Host& host)>& import);

// The wire format, exposed for tests: a scene (or an error) and reports.
using Report = plugin::Report;
std::vector<uint8_t> EncodeResult(const StatusOr<Scene>& result, const std::vector<Report>& reports);
// Fails on any truncated, oversized or inconsistent input.
Status DecodeResult(const std::vector<uint8_t>& bytes, StatusOr<Scene>* result, std::vector<Report>* reports);

}  // namespace rigcook::assimp
