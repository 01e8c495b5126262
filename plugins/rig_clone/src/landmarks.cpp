#include "landmarks.h"

#include <cmath>
#include <limits>
#include <map>
#include <set>

#include <nlohmann/json.hpp>

#include "rigcook/file_io.h"

namespace rigcook::clone {
namespace {

using Json = nlohmann::json;

constexpr uint64_t kMaxLandmarkFileBytes = 64u << 20;

std::string Quoted(const std::string& name) { return "'" + name + "'"; }

}  // namespace

int LandmarkSet::IndexOf(const std::string& name) const {
  for (size_t i = 0; i < landmarks.size(); ++i) {
    if (landmarks[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

StatusOr<LandmarkSet> ParseLandmarks(const std::string& json_text, const std::string& file) {
  Json json;
  try {
    json = Json::parse(json_text);
  } catch (const Json::exception& error) {
    // nlohmann's message carries the byte position; numbers too large for a
    // double (1e999) land here too.
    return InvalidInput(file, "JSON", std::string("syntax error: ") + error.what());
  }
  if (!json.is_object()) return InvalidInput(file, "JSON", "top level is not an object");
  LandmarkSet set;
  set.file = file;
  const auto list = json.find("landmarks");
  if (list == json.end() || !list->is_array()) {
    return InvalidInput(file, "landmarks", "missing or not an array");
  }
  if (list->size() > kMaxLandmarks) {
    return InvalidInput(file, "landmarks", "more than " + std::to_string(kMaxLandmarks) + " entries");
  }
  std::set<std::string> names;
  for (size_t i = 0; i < list->size(); ++i) {
    const Json& entry = (*list)[i];
    const std::string object = "landmark " + std::to_string(i);
    if (!entry.is_object()) return InvalidInput(file, object, "is not an object");
    const auto name = entry.find("name");
    if (name == entry.end() || !name->is_string() || name->get<std::string>().empty()) {
      return InvalidInput(file, object, "needs a non-empty string \"name\"");
    }
    Landmark landmark;
    landmark.name = name->get<std::string>();
    const std::string named = "landmark " + Quoted(landmark.name);
    const auto position = entry.find("position");
    if (position == entry.end() || !position->is_array() || position->size() != 3) {
      return InvalidInput(file, named, "needs \"position\": [x, y, z]");
    }
    for (int k = 0; k < 3; ++k) {
      const Json& value = (*position)[k];
      if (!value.is_number()) return InvalidInput(file, named, "position has a non-number");
      landmark.position[k] = value.get<double>();
      if (!std::isfinite(landmark.position[k])) {
        return InvalidInput(file, named, "position is not finite");
      }
    }
    if (!names.insert(landmark.name).second) {
      return InvalidInput(file, named, "is listed twice");
    }
    set.landmarks.push_back(std::move(landmark));
  }
  if (const auto cuts = json.find("cuts"); cuts != json.end()) {
    if (!cuts->is_array()) return InvalidInput(file, "cuts", "is not an array");
    for (size_t c = 0; c < cuts->size(); ++c) {
      const Json& loop_json = (*cuts)[c];
      const std::string object = "cut loop " + std::to_string(c);
      if (!loop_json.is_array()) return InvalidInput(file, object, "is not an array of names");
      std::vector<std::string> loop;
      std::set<std::string> seen;
      for (const Json& name : loop_json) {
        if (!name.is_string()) return InvalidInput(file, object, "has a non-string entry");
        const std::string text = name.get<std::string>();
        if (set.IndexOf(text) < 0) {
          return InvalidInput(file, object, "names " + Quoted(text) + ", which is not a landmark");
        }
        if (!seen.insert(text).second) {
          return InvalidInput(file, object, "passes through " + Quoted(text) + " twice");
        }
        loop.push_back(text);
      }
      if (loop.size() < 3) {
        return InvalidInput(file, object, "has " + std::to_string(loop.size()) +
                                              " anchors; a closed loop needs at least 3");
      }
      set.cuts.push_back(std::move(loop));
    }
  }
  return set;
}

StatusOr<LandmarkSet> ReadLandmarks(const std::string& path) {
  RIGCOOK_ASSIGN_OR_RETURN(std::vector<uint8_t> bytes, ReadFileBytes(path, kMaxLandmarkFileBytes));
  return ParseLandmarks(std::string(bytes.begin(), bytes.end()), path);
}

StatusOr<std::vector<std::vector<std::string>>> MatchLandmarks(const LandmarkSet& reference,
                                                               const LandmarkSet& target) {
  for (const Landmark& landmark : reference.landmarks) {
    if (target.IndexOf(landmark.name) < 0) {
      return InvalidInput(target.file, "landmark " + Quoted(landmark.name),
                          "is missing (the reference's " + reference.file + " has it)");
    }
  }
  for (const Landmark& landmark : target.landmarks) {
    if (reference.IndexOf(landmark.name) < 0) {
      return InvalidInput(reference.file, "landmark " + Quoted(landmark.name),
                          "is missing (the target's " + target.file + " has it)");
    }
  }
  if (!reference.cuts.empty() && !target.cuts.empty() && reference.cuts != target.cuts) {
    return InvalidInput(target.file, "cuts", "differ from the reference's cuts in " + reference.file);
  }
  if (!reference.cuts.empty()) return reference.cuts;
  if (!target.cuts.empty()) return target.cuts;
  std::string missing;
  for (const std::string& name : DefaultSilhouetteLoop()) {
    if (reference.IndexOf(name) < 0) missing += (missing.empty() ? "" : ", ") + name;
  }
  if (!missing.empty()) {
    return InvalidInput(reference.file, "cuts",
                        "no cut loops given, and the default silhouette loop needs landmarks that "
                        "are missing: " + missing);
  }
  return std::vector<std::vector<std::string>>{DefaultSilhouetteLoop()};
}

const std::vector<std::string>& DefaultSilhouetteLoop() {
  static const std::vector<std::string> loop = {"head_top", "l_hand_tip", "l_toe",
                                                "crotch",   "r_toe",      "r_hand_tip"};
  return loop;
}

StatusOr<std::vector<int>> SnapLandmarks(const LandmarkSet& landmarks, const Eigen::MatrixXd& V,
                                         double max_distance) {
  std::vector<int> snapped;
  snapped.reserve(landmarks.landmarks.size());
  for (const Landmark& landmark : landmarks.landmarks) {
    double best = std::numeric_limits<double>::max();
    int nearest = -1;
    for (Eigen::Index v = 0; v < V.rows(); ++v) {
      const double distance = (V.row(v).transpose() - landmark.position).squaredNorm();
      if (distance < best) {
        best = distance;
        nearest = static_cast<int>(v);
      }
    }
    if (nearest < 0) return InvalidInput(landmarks.file, "mesh", "has no vertices to snap landmarks to");
    if (std::sqrt(best) > max_distance) {
      return InvalidInput(landmarks.file, "landmark " + Quoted(landmark.name),
                          "is " + std::to_string(std::sqrt(best)) +
                              " from the nearest vertex, farther than " +
                              std::to_string(max_distance) + " (is it in the mesh's space?)");
    }
    snapped.push_back(nearest);
  }
  return snapped;
}

}  // namespace rigcook::clone
