// The rig-cloning processor plugin.
//
// process() takes two scenes, the rigged reference and the static target, and
// these options:
//   reference_landmarks, target_landmarks  paths of the landmarks files (required)
//   report                                 where to write the JSON report (optional;
//                                          the host adds the warnings it saw)
//   reference_pose                         CLIP:SECONDS (optional): clone from the
//                                          reference posed at that time of that clip
//                                          (a clip name, or its index)
#include <cmath>
#include <cstdlib>
#include <utility>

#include <nlohmann/json.hpp>

#include "clone_rig.h"
#include "landmarks.h"
#include "rigcook/file_io.h"

namespace {

using rigcook::Scene;
using rigcook::StatusOr;

// "CLIP:SECONDS" against the reference's clips: the clip's index (by name,
// else as an index) and the time, finite and not negative.
StatusOr<std::pair<int, float>> ParseReferencePose(const Scene& reference, const std::string& text) {
  const size_t colon = text.rfind(':');
  const std::string file = reference.source.path;
  if (colon == std::string::npos || colon == 0 || colon + 1 == text.size()) {
    return rigcook::InvalidInput(file, "--reference-pose", "'" + text + "' is not CLIP:SECONDS");
  }
  const std::string clip = text.substr(0, colon), seconds_text = text.substr(colon + 1);
  char* end = nullptr;
  const double seconds = std::strtod(seconds_text.c_str(), &end);
  if (end == seconds_text.c_str() || *end != '\0' || !std::isfinite(seconds) || seconds < 0 || seconds > 1e6) {
    return rigcook::InvalidInput(file, "--reference-pose", "'" + seconds_text + "' is not a time in seconds (0 or more)");
  }
  for (size_t a = 0; a < reference.animations.size(); ++a) {
    if (reference.animations[a].name == clip) return std::make_pair(static_cast<int>(a), static_cast<float>(seconds));
  }
  const bool digits = clip.find_first_not_of("0123456789") == std::string::npos && clip.size() < 9;
  if (digits && std::stoul(clip) < reference.animations.size()) {
    return std::make_pair(static_cast<int>(std::stoul(clip)), static_cast<float>(seconds));
  }
  return rigcook::InvalidInput(file, "--reference-pose", "the reference has no clip '" + clip + "' (" +
                                                             std::to_string(reference.animations.size()) + " clips)");
}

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
  rigcook::clone::CloneOptions clone_options;
  const std::string pose = option("reference_pose");
  if (!pose.empty()) {
    RIGCOOK_ASSIGN_OR_RETURN(const auto chosen, ParseReferencePose(inputs[0], pose));
    clone_options.reference_pose_clip = chosen.first;
    clone_options.reference_pose_seconds = chosen.second;
  }
  nlohmann::json report;
  StatusOr<Scene> cloned = rigcook::clone::CloneRig(inputs[0], inputs[1], reference_landmarks, target_landmarks,
                                                    clone_options, host, &report);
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
