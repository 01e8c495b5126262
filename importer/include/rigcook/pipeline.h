// rigcook/pipeline.h: translate, process, write. Each step picks its plugin
// from the registry; outputs are written beside their destination under a
// temporary name and renamed into place, so an output is complete or absent.
#pragma once

#include <string>

#include "rigcook/plugin_host.h"
#include "rigcook/scene.h"
#include "rigcook/status.h"

namespace rigcook {

// Reads any supported file with the reader its extension selects, and validates
// the result.
StatusOr<Scene> ReadScene(PluginRegistry& registry, const std::string& path,
                          const Options& options, Reporter& reporter);

// Checks that path can be written: its folder exists and is a folder, and it
// is not one of the inputs.
Status CheckOutputPath(const std::string& path, const std::vector<std::string>& inputs);

// Writes with the writer the output's extension selects, through a temporary
// file in the same folder that is renamed over path only on success.
Status WriteSceneAtomically(PluginRegistry& registry, const Scene& scene, const std::string& path,
                            const Options& options, Reporter& reporter);

// convert: read input, write output.
Status Convert(PluginRegistry& registry, const std::string& input, const std::string& output,
               const Options& reader_options, const Options& writer_options, Reporter& reporter);

// clone: rig the target with the reference's skeleton, weights and clips.
struct CloneRequest {
  std::string reference, target;
  // Default: the asset's path with its extension replaced by .landmarks.json
  // when that file exists; else the clone places them itself.
  std::string reference_landmarks, target_landmarks;
  std::string output;
  std::string report;  // optional JSON report
  // Optional CLIP:SECONDS: clone from the reference posed at that time of
  // that clip (a clip name or index) instead of its bind pose.
  std::string reference_pose;
  Options writer_options;
  Options reader_options;  // e.g. max_input_bytes, for both inputs
};

// The landmarks file that goes with an asset when none is named.
std::string DefaultLandmarksPath(const std::string& asset);
// That file when it exists; empty (landmarks placed automatically) when not.
std::string LandmarksBeside(const std::string& asset);

Status Clone(PluginRegistry& registry, const CloneRequest& request, Reporter& reporter);

// The same with the reference already read (a cook reads it once for all its
// variants); request.reference still names its file, for messages and checks.
Status CloneWithReference(PluginRegistry& registry, const Scene& reference, const CloneRequest& request,
                          Reporter& reporter);
// And with both read (the landmark editor's preview); request.target still
// names the target's file.
Status CloneScenes(PluginRegistry& registry, const Scene& reference, const Scene& target, const CloneRequest& request,
                   Reporter& reporter);

// The asset a landmarks file goes with (hero.landmarks.json -> hero.glb, or
// any extension a reader plugin declares: .glb, .gltf, .obj, .fbx, .dae, .x,
// .blend first, then the others in the registry's order); empty when there
// is none.
std::string AssetBesideLandmarks(PluginRegistry& registry, const std::string& landmarks);

// `rigcook landmarks MESH --out FILE [--like OTHER]`: the landmarks rigcook
// places on MESH, written atomically. OTHER is a landmarks file (its names are
// placed; carried over from the asset beside it when they are not all
// standard ones) or a rigged asset (it lends its proportions, and the names of
// the landmarks file beside it when there is one).
struct LandmarksRequest {
  std::string mesh, like, output;
  Options reader_options;
};
Status PlaceLandmarks(PluginRegistry& registry, const LandmarksRequest& request, Reporter& reporter);

// What `--like OTHER` names: the asset to read (empty for a landmarks file
// with none beside it) and the landmarks file whose names to place (empty for
// an asset with none beside it). Fails when OTHER does not exist.
struct LikeInputs {
  std::string asset, landmarks;
};
StatusOr<LikeInputs> ResolveLike(PluginRegistry& registry, const std::string& like);

// PlaceLandmarks on scenes already read: like is the other character (or
// nullptr, when like_landmarks must name standard landmarks only).
Status PlaceLandmarksOn(PluginRegistry& registry, const Scene& scene, const Scene* like, const std::string& like_landmarks,
                        const std::string& output, Reporter& reporter);

}  // namespace rigcook
