// The rig-cloning processor plugin.
//
// process() takes two scenes, the rigged reference and the static target, and
// these options:
//   reference_landmarks, target_landmarks  paths of the landmarks files (required)
//   report                                 where to write the JSON report (optional;
//                                          the host adds the warnings it saw)
#include <nlohmann/json.hpp>

#include "clone_rig.h"
#include "landmarks.h"
#include "rigcook/file_io.h"

namespace {

using rigcook::Scene;
using rigcook::StatusOr;

StatusOr<Scene> Clone(const std::vector<Scene>& inputs, const rigcook::plugin::Options& options,
                      rigcook::plugin::Host& host) {
  if (inputs.size() != 2) {
    return rigcook::InvalidArgument("rig_clone takes two scenes: the reference, then the target");
  }
  auto option = [&](const char* key) {
    const auto found = options.find(key);
    return found == options.end() ? std::string() : found->second;
  };
  const std::string reference_path = option("reference_landmarks");
  const std::string target_path = option("target_landmarks");
  if (reference_path.empty() || target_path.empty()) {
    return rigcook::InvalidArgument("rig_clone needs the reference_landmarks and target_landmarks options");
  }
  RIGCOOK_ASSIGN_OR_RETURN(rigcook::clone::LandmarkSet reference_landmarks, rigcook::clone::ReadLandmarks(reference_path));
  RIGCOOK_ASSIGN_OR_RETURN(rigcook::clone::LandmarkSet target_landmarks, rigcook::clone::ReadLandmarks(target_path));
  nlohmann::json report;
  StatusOr<Scene> cloned = rigcook::clone::CloneRig(inputs[0], inputs[1], reference_landmarks, target_landmarks,
                                                    rigcook::clone::CloneOptions{}, host, &report);
  if (!cloned.ok()) {
    // The inputs were checked above: an invalid argument from inside the
    // pipeline is a broken invariant of rigcook, not a usage error.
    if (cloned.status().code() == rigcook::StatusCode::kInvalidArgument) {
      return rigcook::Status(rigcook::StatusCode::kInternal,
                             "rig cloning failed inside the pipeline (" + cloned.status().message() +
                                 "); this is a rigcook bug: please report it with the inputs");
    }
    return cloned.status();
  }
  const std::string report_path = option("report");
  if (!report_path.empty()) {
    report["reference"] = inputs[0].source.path;
    report["target"] = inputs[1].source.path;
    const std::string text = report.dump(2) + "\n";
    RIGCOOK_RETURN_IF_ERROR(rigcook::WriteFileBytes(report_path, text.data(), text.size()));
  }
  return cloned;
}

}  // namespace

RIGCOOK_PLUGIN(nullptr, Clone, nullptr)
