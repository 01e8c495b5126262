// A plugin host for tests that keeps every report as "object: message".
#pragma once

#include <string>
#include <vector>

#include "rigcook/plugin_sdk.h"

namespace rigcook::testing {

class RecordingHost {
 public:
  RecordingHost() : host_(&recorder_) {}
  RecordingHost(const RecordingHost&) = delete;
  RecordingHost& operator=(const RecordingHost&) = delete;

  plugin::Host& host() { return host_; }
  const std::vector<std::string>& lines() const { return lines_; }

 private:
  static void Record(void* context, int32_t, const char*, const char* object, const char* message) {
    static_cast<std::vector<std::string>*>(context)->push_back(std::string(object ? object : "") + ": " +
                                                               (message ? message : ""));
  }

  std::vector<std::string> lines_;
  rc_host recorder_ = {RIGCOOK_PLUGIN_ABI_VERSION, &lines_, Record};
  plugin::Host host_;
};

}  // namespace rigcook::testing
