// The glTF 2.0 reader: .gltf (embedded or external buffers) and .glb, with or
// without KHR_draco_mesh_compression, into the scene model.
//
// Real exports are messy; the reader repairs what it safely can and says so
// through host warnings: weights that do not sum to 1 are normalized, more than
// four influences (JOINTS_1/WEIGHTS_1) are cut to the four largest, missing or
// zero normals are computed, triangle strips and fans become lists. Everything
// else that is wrong is an error naming the file and the object: truncated
// containers, JSON syntax, accessors out of range, non-finite values, URIs that
// leave the asset's folder, required extensions it cannot honour.
//
// Options: "max_input_bytes" (default 2 GiB) bounds the file and every external
// buffer or image it names.
#pragma once

#include <string>

#include "rigcook/plugin_sdk.h"
#include "rigcook/scene.h"
#include "rigcook/status.h"

namespace rigcook::gltf {

StatusOr<Scene> ReadGltf(const std::string& path, const plugin::Options& options,
                         plugin::Host& host);

}  // namespace rigcook::gltf
