// A plugin host for tests that keeps every report: as "object: message"
// lines, and as reports to ask about warnings.
#pragma once

#include <cstddef>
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
  // Every report, as "object: message".
  const std::vector<std::string>& lines() const { return lines_; }
  // The warnings' lines.
  std::vector<std::string> warnings() const {
    std::vector<std::string> found;
    for (size_t i = 0; i < lines_.size(); ++i) {
      if (severities_[i] == RC_SEVERITY_WARNING) found.push_back(lines_[i]);
    }
    return found;
  }
  size_t warning_count() const { return warnings().size(); }
  // The messages of the warnings about `object`.
  std::vector<std::string> WarningsAbout(const std::string& object) const {
    std::vector<std::string> found;
    for (size_t i = 0; i < lines_.size(); ++i) {
      if (severities_[i] == RC_SEVERITY_WARNING && objects_[i] == object) found.push_back(messages_[i]);
    }
    return found;
  }
  // Whether some warning's line holds `fragment`.
  bool Warned(const std::string& fragment) const {
    for (const std::string& line : warnings()) {
      if (line.find(fragment) != std::string::npos) return true;
    }
    return false;
  }

 private:
  static void Record(void* context, int32_t severity, const char*, const char* object, const char* message) {
    RecordingHost* self = static_cast<RecordingHost*>(context);
    self->severities_.push_back(severity);
    self->objects_.push_back(object ? object : "");
    self->messages_.push_back(message ? message : "");
    self->lines_.push_back(self->objects_.back() + ": " + self->messages_.back());
  }

  std::vector<int32_t> severities_;
  std::vector<std::string> objects_, messages_, lines_;
  rc_host recorder_ = {RIGCOOK_PLUGIN_ABI_VERSION, this, Record};
  plugin::Host host_;
};

}  // namespace rigcook::testing
