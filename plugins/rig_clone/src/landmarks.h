// Landmarks files (SPEC.md): named features on a mesh and optional cut loops.
//
//   {"landmarks": [{"name": "head_top", "position": [0.0, 1.71, 0.02]}, ...],
//    "cuts": [["head_top", "l_hand_tip", "l_toe", "crotch", "r_toe", "r_hand_tip"]]}
//
// Parsing is defensive: the file is untrusted. Every error names the file and
// the landmark or loop at fault.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "rigcook/status.h"

namespace rigcook::clone {

struct Landmark {
  std::string name;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // bind-pose scene space
};

struct LandmarkSet {
  std::string file;  // for messages
  std::vector<Landmark> landmarks;
  std::vector<std::vector<std::string>> cuts;  // closed loops of landmark names

  int IndexOf(const std::string& name) const;  // -1 when absent
};

inline constexpr size_t kMaxLandmarks = 10000;

StatusOr<LandmarkSet> ParseLandmarks(const std::string& json_text, const std::string& file);
StatusOr<LandmarkSet> ReadLandmarks(const std::string& path);

// The names must match one to one. Loops come from whichever file gives them;
// when both do they must be the same. Returns the loops to cut along.
StatusOr<std::vector<std::vector<std::string>>> MatchLandmarks(const LandmarkSet& reference,
                                                               const LandmarkSet& target);

// The default loop when no file gives cuts: the silhouette loop through the
// landmarks SPEC.md's example names, splitting a closed body into front and back.
const std::vector<std::string>& DefaultSilhouetteLoop();

// Snaps each landmark to its nearest vertex of V (V by 3). A landmark farther
// than max_distance from every vertex is an error naming it and the distance.
StatusOr<std::vector<int>> SnapLandmarks(const LandmarkSet& landmarks, const Eigen::MatrixXd& V,
                                         double max_distance);

}  // namespace rigcook::clone
