// The Assimp side of the Assimp reader (see read_assimp.h), which runs in the
// helper process rigcook_assimp_import: Assimp's import of one file, brought
// to the scene model. The plugin itself never loads Assimp.
#pragma once

#include <cstdint>
#include <string>

#include "rigcook/plugin_sdk.h"
#include "rigcook/scene.h"
#include "rigcook/status.h"

namespace rigcook::assimp {

// Reads path with Assimp (files opened inside its folder only, each and all
// within max_bytes) and builds the scene; warnings go to host.
StatusOr<Scene> ImportWithAssimp(const std::string& path, uint64_t max_bytes, plugin::Host& host);

// The helper's main: FILE MAX_INPUT_BYTES; writes the result to standard output.
int ImportHelperMain(int argc, char** argv);

}  // namespace rigcook::assimp
