// Clones a reference character's rig onto a static target mesh: the whole
// pipeline of Luo, Huang, Chen and Liu, "Cloning Skeleton-driven Animation to
// Other Models", made robust for real assets.
//
//   landmarks -> cut loops -> conformal maps -> fold-over relaxation ->
//   feature alignment -> overlay (correspondence) -> joints -> weights -> clips
//
// The output scene keeps the target's own primitives, materials and UVs (its
// positions baked into its bind-pose scene space), and carries the reference's
// skeleton (names, hierarchy, rest orientations) placed inside the target, one
// skin with fresh inverse bind matrices, the transferred weights and every clip
// of the reference retargeted to the target's proportions.
#pragma once

#include <nlohmann/json.hpp>

#include "correspondence.h"
#include "landmarks.h"
#include "rigcook/plugin_sdk.h"
#include "rigcook/scene.h"

namespace rigcook::clone {

struct CloneOptions {
  CorrespondenceOptions correspondence;
  double max_landmark_distance = 0.05;  // landmark snap limit, fraction of the bounding-box diagonal
  // Each landmark's closest surface point becomes a vertex (the face or edge
  // under it is split), so landmarks between vertices correspond exactly; off,
  // a landmark is its nearest vertex.
  bool exact_landmarks = true;
  // Parameterize the reference as warped onto the target's landmarks (a thin-
  // plate spline), so that its conformal maps see the target's proportions.
  bool warp_reference_metric = true;
  // Smoothing of that warp (a fraction of the target's bounding-box diagonal):
  // 0 interpolates the landmarks exactly; a little lets the warp bend less
  // between landmarks far apart (long arms).
  double warp_stiffness = 0.01;
  // Joint positions may be pulled toward a local affine map fitted to the
  // landmark_frame_count landmarks nearest each joint: 0 keeps the chords' least
  // squares alone, 1 takes the landmark fit; with axis_only only the component
  // along the joint's bone moves (the chords fix the cross-section well, the
  // position along the limb less so). Off by default until the quality
  // benchmark shows a setting that wins on every case.
  double landmark_frame_blend = 0;
  int landmark_frame_count = 8;
  bool landmark_frame_axis_only = false;
};

// What a quality measurement needs beyond the report: where each target input
// vertex landed on the reference surface (its correspondence), in the
// reference's bind space; NaN for vertices off the main body.
struct CloneDiagnostics {
  Eigen::MatrixXd target_vertex_on_reference;  // target input vertices by 3
};

// report gets the JSON report: per-stage timings, patches, fold-over counts,
// landmark residuals, joints found outside the target, warnings are added by
// the caller.
StatusOr<Scene> CloneRig(const Scene& reference, const Scene& target,
                         const LandmarkSet& reference_landmarks, const LandmarkSet& target_landmarks,
                         const CloneOptions& options, plugin::Host& host, nlohmann::json* report,
                         CloneDiagnostics* diagnostics = nullptr);

}  // namespace rigcook::clone
