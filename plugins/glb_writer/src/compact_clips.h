// Compact animation clips for the GLB writer: fewer keys, smaller values, and
// a bound on what that costs, measured where it shows, on the skinned surface.
//
//   ClipOptions options;                 // max_error 1e-4 of the diagonal
//   StatusOr<std::vector<CompactClip>> clips = CompactClips(scene, options);
//
// For every channel of every clip:
// - a track whose keys all hold the node's rest value is dropped (the node
//   then rests, as glTF says), and one whose keys all hold another value keeps
//   a single key;
// - LINEAR tracks lose the keys that interpolation between their neighbours
//   reproduces, and STEP tracks the keys that repeat the one before;
// - LINEAR and STEP rotations are stored as normalized 16-bit integers (core
//   glTF 2.0 allows normalized SHORT rotation outputs);
// - CUBICSPLINE tracks are kept as they are.
//
// The bound: at every original key time of a clip, every skinned vertex of
// every mesh (and every node's origin) lies within max_error x the diagonal of
// the rest pose's bounding box of where the original clip puts it. Each track
// gets a tolerance from how far its node reaches (a turn of one radian at a
// joint moves the farthest vertex it drives by that distance); the whole clip
// is then played both ways at every original key, and the tolerances are
// tightened until the measured error is within the bound (at worst every key is
// kept, as floats). Deterministic: same scene and options, same clips.
#pragma once

#include <string>
#include <vector>

#include "rigcook/scene.h"
#include "rigcook/status.h"

namespace rigcook::glb {

struct ClipOptions {
  // Largest allowed displacement of any skinned vertex at any original key, as
  // a fraction of the rest pose's bounding-box diagonal; 0 keeps every key of
  // every track, as floats (no compaction at all).
  double max_error = 1e-4;
  // Rotations may be stored as normalized shorts where that stays within the
  // bound; false keeps them as floats (for readers that lack normalized
  // animation outputs, as --compression none's tools may).
  bool short_rotations = true;
};

struct CompactTrack {
  int32_t node = -1;
  AnimationPath path = AnimationPath::kTranslation;
  Interpolation interpolation = Interpolation::kLinear;
  std::vector<float> times;
  std::vector<float> values;          // floats, as glTF stores them when !short_values
  std::vector<int16_t> short_values;  // rotations as normalized shorts, x y z w per key
  bool short_rotation() const { return !short_values.empty(); }
};

struct CompactClip {
  std::vector<CompactTrack> tracks;
  size_t keys_before = 0, keys_after = 0;      // over all tracks
  size_t tracks_before = 0;                    // tracks_after is tracks.size()
  double max_error = 0.0;                      // measured, fraction of the diagonal
  double diagonal = 0.0;                       // metres
};

// One CompactClip per scene animation, in order.
StatusOr<std::vector<CompactClip>> CompactClips(const Scene& scene, const ClipOptions& options);

// The clip a reader will decode from the compact one (shorts dequantized and
// normalized), as scene data; for measurement and tests.
Animation DecodedClip(const CompactClip& clip, const std::string& name);

}  // namespace rigcook::glb
