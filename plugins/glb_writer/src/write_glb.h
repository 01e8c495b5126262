// The GLB writer: the scene model as one binary glTF 2.0 file in which every
// primitive is compressed with KHR_draco_mesh_compression (listed as required).
//
// The node hierarchy, skins with their inverse bind matrices, every animation
// (keys stored exactly, as float accessors), and materials, textures, samplers
// and images are written as the scene holds them, so the output plays in the
// same world frame as the input. Output bytes depend only on the scene and the
// options.
//
// Options (all optional): draco.position_bits (default 14), draco.normal_bits
// (10), draco.texcoord_bits (12), draco.generic_bits (12, used for weights),
// draco.decode_speed (0, the smallest data, to 10: faster to decode, larger),
// clips.max_error (1e-4 of the diagonal; see compact_clips.h).
#pragma once

#include <string>
#include <vector>

#include "rigcook/plugin_sdk.h"
#include "rigcook/scene.h"
#include "rigcook/status.h"

namespace rigcook::glb {

// Serializes the scene to GLB bytes.
StatusOr<std::vector<uint8_t>> EncodeGlb(const Scene& scene, const plugin::Options& options,
                                         plugin::Host& host);

// EncodeGlb, then writes the bytes to path.
Status WriteGlb(const Scene& scene, const std::string& path, const plugin::Options& options,
                plugin::Host& host);

}  // namespace rigcook::glb
