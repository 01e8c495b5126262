// A real-like body at scale for the timing benchmarks: arnaud (the artist-
// rigged man in ../shared/assets) with its rig stripped, welded, smoothed and
// refined by three rounds of sqrt(3)-subdivision (OpenMesh) to about 100k
// vertices, with two small eyes as separate parts in front of its face: the
// fingers, ears and toes that fold conformal maps over, and the loose parts
// real characters carry, which the smooth procedural humanoid has neither of.
#pragma once

#include <optional>
#include <string>

#include "landmarks.h"
#include "rigcook/scene.h"

namespace rigcook::bench {

struct RealBody {
  std::string obj_path;        // the body and its eyes, OBJ
  std::string landmarks_path;  // its 27 anatomical landmarks (anatomical_landmarks.h), with SPEC.md's loop
  int vertices = 0;
};

// Writes the body and its landmarks into folder; nullopt (with *error) when
// arnaud is absent or cannot be read.
std::optional<RealBody> WriteRealBody(const std::string& folder, std::string* error);

// CesiumMan's own anatomical landmarks (with the loop), written to path.
bool WriteCesiumLandmarks(const std::string& path, std::string* error);

// A landmarks file (SPEC.md's format), written atomically.
bool WriteLandmarksFile(const clone::LandmarkSet& set, const std::string& path, std::string* error);

}  // namespace rigcook::bench
