// The rig-cloning processor plugin.
//
// process() takes two scenes, the rigged reference and the static target, and
// these options:
//   reference_landmarks, target_landmarks  paths of the landmarks files; either
//                                          or both may be left out, and those
//                                          are placed automatically
//                                          (humanoid_landmarks.h)
//   report                                 where to write the JSON report (optional;
//                                          the host adds the warnings it saw)
//   reference_pose                         CLIP:SECONDS (optional): clone from the
//                                          reference posed at that time of that clip
//                                          (a clip name, or its index)
//   refine_landmarks                       "0": a target placed automatically is
//                                          cloned once, from its shape's landmarks
//                                          (by default they are placed again on
//                                          the first clone's skeleton, and the
//                                          target cloned again)
//
// With operation=place_landmarks it takes one scene (a rigged or a static
// character), or two (the character, then a character `like` it), and writes
// the landmarks it places to the file named by landmarks_out:
//   like_landmarks   a landmarks file: with a second scene, a file on it whose
//                    names (a user's own layout) are placed, carried over by the
//                    standard ones; with none, a file of standard names, of
//                    which those are placed, with its loops
// The second scene, when rigged, also lends its proportions to a static one.
// It returns the first scene unchanged.
//
// With operation=export_surface it takes one scene and writes, for the
// landmark editor, the surface landmarks are placed on (a rigged character's
// skinned mesh in its bind space, a static one with its node transforms):
//   surface_out       float32 positions (V x 3), then uint32 triangles (T x 3)
//   surface_info_out  JSON: vertex_count, triangle_count, height, the body's
//                     frame (up, forward, left), rigged, the standard
//                     landmark names, and why the shape analysis failed
//                     (analysis_error) when it did
//   landmarks_out     (optional) the landmarks place_landmarks would write,
//                     from the same analysis, with its second scene and
//                     like_landmarks; why they could not be placed is the
//                     info's landmarks_error (the surface is written anyway)
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <utility>

#include <nlohmann/json.hpp>

#include "character_surface.h"
#include "clone_rig.h"
#include "humanoid_landmarks.h"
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

// The skin of a rigged character (-1 for a static one).
int SkinOf(const Scene& scene) {
  const StatusOr<int> skin = rigcook::clone::ChooseSkin(scene);
  return skin.ok() ? *skin : -1;
}

// The landmarks of both characters: the files', or placed automatically.
// A character placed automatically beside a file of another layout gets that
// layout, carried over by the standard one.
struct CloneLandmarks {
  rigcook::clone::LandmarkSet reference, target;
  // When the target's were placed automatically: the reference's standard
  // landmarks, to place the target's again on its clone.
  std::optional<rigcook::clone::LandmarkSet> reference_standard;
};

StatusOr<CloneLandmarks> ResolveLandmarks(const Scene& reference, const Scene& target, const std::string& reference_path,
                                          const std::string& target_path) {
  namespace clone = rigcook::clone;
  CloneLandmarks result;
  if (!reference_path.empty()) {
    RIGCOOK_ASSIGN_OR_RETURN(result.reference, clone::ReadLandmarks(reference_path));
  }
  if (!target_path.empty()) {
    RIGCOOK_ASSIGN_OR_RETURN(result.target, clone::ReadLandmarks(target_path));
  }
  if (!reference_path.empty() && !target_path.empty()) return result;
  RIGCOOK_ASSIGN_OR_RETURN(const int skin, clone::ChooseSkin(reference));
  auto needs = [](const rigcook::Status& status, const char* flag) {
    return rigcook::Status(status.code(), status.message() + " (or pass " + flag + ")");
  };
  StatusOr<clone::PlacedLandmarks> placed_reference = clone::PlaceLandmarks(reference, skin, nullptr);
  if (!placed_reference.ok()) return needs(placed_reference.status(), "--reference-landmarks");
  StatusOr<clone::PlacedLandmarks> placed_target = clone::PlaceLandmarks(target, -1, &placed_reference->proportions);
  if (!placed_target.ok()) return needs(placed_target.status(), "--target-landmarks");
  // A side without a file takes the standard layout, or the other side's
  // layout carried over when the other side has a file.
  if (reference_path.empty() && target_path.empty()) {
    result.reference = std::move(placed_reference->landmarks);
    result.target = std::move(placed_target->landmarks);
  } else if (reference_path.empty()) {
    RIGCOOK_ASSIGN_OR_RETURN(result.reference, clone::TransferLandmarks(result.target, placed_target->landmarks,
                                                                        *placed_reference, reference.source.path));
  } else {
    RIGCOOK_ASSIGN_OR_RETURN(result.target, clone::TransferLandmarks(result.reference, placed_reference->landmarks,
                                                                     *placed_target, target.source.path));
  }
  const std::string placed = " (landmarks placed automatically)";
  if (reference_path.empty()) result.reference.file = reference.source.path + placed;
  if (target_path.empty()) {
    result.target.file = target.source.path + placed;
    result.reference_standard = std::move(placed_reference->landmarks);
  }
  return result;
}

nlohmann::json LandmarksReport(const rigcook::clone::LandmarkSet& set, bool placed) {
  nlohmann::json list = nlohmann::json::array();
  for (const rigcook::clone::Landmark& landmark : set.landmarks) {
    list.push_back({{"name", landmark.name}, {"position", {landmark.position.x(), landmark.position.y(), landmark.position.z()}}});
  }
  return {{"placed_automatically", placed}, {"landmarks", list}, {"cuts", set.cuts}};
}

std::string OptionOf(const rigcook::plugin::Options& options, const char* key) {
  const auto found = options.find(key);
  return found == options.end() ? std::string() : found->second;
}

// The landmarks place_landmarks writes for inputs[0] (see the file comment);
// placed gets its placement (frame, height, surface).
StatusOr<rigcook::clone::LandmarkSet> LandmarksLike(const std::vector<Scene>& inputs, const std::string& like_path,
                                                   rigcook::clone::PlacedLandmarks* placed) {
  namespace clone = rigcook::clone;
  const Scene& scene = inputs[0];
  std::optional<clone::LandmarkSet> like;
  if (!like_path.empty()) {
    RIGCOOK_ASSIGN_OR_RETURN(like, clone::ReadLandmarks(like_path));
  }
  // The second scene is placed when it lends its proportions (rigged) or its
  // standard layout (to carry like's over).
  std::optional<clone::PlacedLandmarks> other;
  const int other_skin = inputs.size() == 2 ? SkinOf(inputs[1]) : -1;
  if (inputs.size() == 2 && (other_skin >= 0 || like)) {
    RIGCOOK_ASSIGN_OR_RETURN(other, clone::PlaceLandmarks(inputs[1], other_skin, nullptr));
  }
  const clone::HumanoidProportions* proportions = other && other_skin >= 0 ? &other->proportions : nullptr;
  RIGCOOK_ASSIGN_OR_RETURN(*placed, clone::PlaceLandmarks(scene, SkinOf(scene), proportions));
  if (!like) return placed->landmarks;
  if (inputs.size() == 2) return clone::TransferLandmarks(*like, other->landmarks, *placed, scene.source.path);
  // A layout of standard names: those of them, and the file's loops.
  clone::LandmarkSet result;
  result.file = placed->landmarks.file;
  for (const clone::Landmark& landmark : like->landmarks) {
    const int i = placed->landmarks.IndexOf(landmark.name);
    if (i < 0) return rigcook::InvalidInput(like_path, "landmark " + landmark.name, "is not a standard landmark");
    result.landmarks.push_back(placed->landmarks.landmarks[i]);
  }
  result.cuts = like->cuts;
  return result;
}

rigcook::Status WriteLandmarks(const rigcook::clone::LandmarkSet& landmarks, const std::string& path) {
  const std::string text = rigcook::clone::LandmarksJson(landmarks);
  return rigcook::WriteFileBytes(path, text.data(), text.size());
}

// operation=place_landmarks (see the file comment).
StatusOr<Scene> PlaceLandmarksOperation(const std::vector<Scene>& inputs, const rigcook::plugin::Options& options) {
  const std::string out = OptionOf(options, "landmarks_out");
  if (inputs.empty() || inputs.size() > 2 || out.empty()) {
    return rigcook::InvalidArgument("rig_clone place_landmarks takes one or two scenes and landmarks_out");
  }
  rigcook::clone::PlacedLandmarks placed;
  RIGCOOK_ASSIGN_OR_RETURN(const rigcook::clone::LandmarkSet result,
                           LandmarksLike(inputs, OptionOf(options, "like_landmarks"), &placed));
  RIGCOOK_RETURN_IF_ERROR(WriteLandmarks(result, out));
  return inputs[0];
}

// operation=export_surface (see the file comment).
StatusOr<Scene> ExportSurfaceOperation(const std::vector<Scene>& inputs, const rigcook::plugin::Options& options) {
  namespace clone = rigcook::clone;
  const auto surface_out = options.find("surface_out"), info_out = options.find("surface_info_out");
  const std::string landmarks_out = OptionOf(options, "landmarks_out");
  if (inputs.empty() || inputs.size() > (landmarks_out.empty() ? 1u : 2u) || surface_out == options.end() ||
      info_out == options.end()) {
    return rigcook::InvalidArgument(
        "rig_clone export_surface takes one scene (two with landmarks_out), surface_out and surface_info_out");
  }
  const Scene& scene = inputs[0];
  const int skin = SkinOf(scene);
  RIGCOOK_ASSIGN_OR_RETURN(const clone::WeldedSurface surface, clone::WeldedCharacter(scene, skin));
  const Eigen::MatrixXd& V = surface.V;
  const Eigen::MatrixXi& F = surface.F;
  std::vector<uint8_t> bytes(static_cast<size_t>(V.rows() * 12 + F.rows() * 12));
  uint8_t* out = bytes.data();
  for (Eigen::Index v = 0; v < V.rows(); ++v) {
    for (int k = 0; k < 3; ++k, out += 4) {
      const float x = static_cast<float>(V(v, k));
      std::memcpy(out, &x, 4);
    }
  }
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    for (int k = 0; k < 3; ++k, out += 4) {
      const uint32_t i = static_cast<uint32_t>(F(f, k));
      std::memcpy(out, &i, 4);
    }
  }
  RIGCOOK_RETURN_IF_ERROR(rigcook::WriteFileBytes(surface_out->second, bytes.data(), bytes.size()));
  nlohmann::json info = {{"vertex_count", V.rows()}, {"triangle_count", F.rows()}, {"rigged", skin >= 0},
                         {"standard_names", clone::StandardLandmarkNames()}};
  auto array = [](const Eigen::Vector3d& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); };
  clone::BodyFrame frame;
  double height = V.rows() > 0 ? (V.colwise().maxCoeff() - V.colwise().minCoeff())(1) : 1.0;
  // The landmarks, when asked for, from the same analysis as the frame.
  bool analysed = false;
  if (!landmarks_out.empty()) {
    clone::PlacedLandmarks placed;
    StatusOr<clone::LandmarkSet> landmarks = LandmarksLike(inputs, OptionOf(options, "like_landmarks"), &placed);
    if (landmarks.ok()) {
      RIGCOOK_RETURN_IF_ERROR(WriteLandmarks(*landmarks, landmarks_out));
      frame = placed.frame;
      height = placed.height;
      analysed = true;
    } else {
      info["landmarks_error"] = landmarks.status().message();
    }
  }
  if (!analysed) {
    StatusOr<clone::HumanoidShape> shape = clone::AnalyzeHumanoid(V, F, scene.source.path);
    if (shape.ok()) {
      frame = shape->frame;
      height = shape->height;
    } else {
      info["analysis_error"] = shape.status().message();
    }
  }
  info["height"] = height > 0 ? height : 1.0;
  info["frame"] = {{"up", array(frame.up)}, {"forward", array(frame.forward)}, {"left", array(frame.left)}};
  const std::string text = info.dump(2) + "\n";
  RIGCOOK_RETURN_IF_ERROR(rigcook::WriteFileBytes(info_out->second, text.data(), text.size()));
  return scene;
}

StatusOr<Scene> Clone(const std::vector<Scene>& inputs, const rigcook::plugin::Options& options,
                      rigcook::plugin::Host& host) {
  {
    const auto operation = options.find("operation");
    if (operation != options.end() && operation->second == "place_landmarks") {
      return PlaceLandmarksOperation(inputs, options);
    }
    if (operation != options.end() && operation->second == "export_surface") return ExportSurfaceOperation(inputs, options);
    if (operation != options.end() && operation->second != "clone") {
      return rigcook::InvalidArgument("rig_clone: unknown operation '" + operation->second + "'");
    }
  }
  if (inputs.size() != 2) {
    return rigcook::InvalidArgument("rig_clone takes two scenes: the reference, then the target");
  }
  auto option = [&](const char* key) { return OptionOf(options, key); };
  RIGCOOK_ASSIGN_OR_RETURN(CloneLandmarks landmarks, ResolveLandmarks(inputs[0], inputs[1], option("reference_landmarks"),
                                                                       option("target_landmarks")));
  rigcook::clone::LandmarkSet& reference_landmarks = landmarks.reference;
  rigcook::clone::LandmarkSet& target_landmarks = landmarks.target;
  rigcook::clone::CloneOptions clone_options;
  const std::string pose = option("reference_pose");
  if (!pose.empty()) {
    RIGCOOK_ASSIGN_OR_RETURN(const auto chosen, ParseReferencePose(inputs[0], pose));
    clone_options.reference_pose_clip = chosen.first;
    clone_options.reference_pose_seconds = chosen.second;
  }
  nlohmann::json report;
  // A target placed automatically is cloned twice (CloneTwice).
  const bool refine = landmarks.reference_standard.has_value() && option("refine_landmarks") != "0";
  rigcook::clone::PlacedAgain placed_again;
  StatusOr<Scene> cloned =
      refine ? rigcook::clone::CloneTwice(inputs[0], inputs[1], reference_landmarks, !option("reference_landmarks").empty(),
                                          *landmarks.reference_standard, clone_options, host, &target_landmarks, &report,
                                          nullptr, &placed_again)
             : rigcook::clone::CloneRig(inputs[0], inputs[1], reference_landmarks, target_landmarks, clone_options, host,
                                        &report);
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
    report["landmarks"] = {{"reference", LandmarksReport(reference_landmarks, option("reference_landmarks").empty())},
                           {"target", LandmarksReport(target_landmarks, option("target_landmarks").empty())}};
    if (refine) {
      // Distances in the target's units.
      report["landmarks"]["target"]["refined"] =
          placed_again.placed_on_clone
              ? nlohmann::json{{"placed_on_clone", true},
                               {"moved_mean_distance", placed_again.moved_mean_distance},
                               {"moved_max_distance", placed_again.moved_max_distance}}
              : nlohmann::json{{"placed_on_clone", false}, {"why", placed_again.why}};
    }
    const std::string text = report.dump(2) + "\n";
    RIGCOOK_RETURN_IF_ERROR(rigcook::WriteFileBytes(report_path, text.data(), text.size()));
  }
  return cloned;
}

}  // namespace

RIGCOOK_PLUGIN(nullptr, Clone, nullptr)
